// The World's state for checkpoints: one list of columns per table, walked by both saveState
// and loadState, so that what is saved is what is loaded, in one order.
#include "ice_ridge_dem/engine/world_state.h"

#include <string>

#include "ice_ridge_dem/engine/state_io.h"
#include "ice_ridge_dem/engine/world.h"

namespace ice_ridge_dem
{
namespace
{
// The lists. Store is the table or its const, F is called on every column in order (the
// particles' own, forEachParticleColumn, is in particles.h, the contacts' in contact_table.h:
// reordering walks them too).

template <typename Report, typename F>
void forEachEnergyTerm(Report& e, F&& f)
{
  f(e.kinetic_j);
  f(e.potential_j);
  f(e.elastic_j);
  f(e.bond_elastic_j);
  f(e.bond_dissipated_j);
  f(e.damping_dissipated_j);
  f(e.friction_dissipated_j);
  f(e.rolling_dissipated_j);
  f(e.drag_dissipated_j);
  f(e.boundary_work_j);
}

template <typename Store, typename F>
void forEachBondParam(Store& b, F&& f)
{
  f(b.normal_stiffness_npm3);
  f(b.shear_factor);
  f(b.strength_pa);
  f(b.geometry_strength_factor);
  f(b.disk_scale);
  f(b.dissipation_distance_m);
}

template <typename Each>
std::uint32_t countOf(Each each)
{
  std::uint32_t n = 0;
  each([&](const auto&) { ++n; });
  return n;
}

std::uint32_t particleColumnCount()
{
  ParticleStore p;
  return countOf([&](auto f) { forEachParticleColumn(p, f); });
}
std::uint32_t pairContactColumnCount()
{
  PairContacts c;
  return countOf([&](auto f) { forEachPairContactColumn(c, f); });
}
std::uint32_t wallContactColumnCount()
{
  WallContacts c;
  return countOf([&](auto f) { forEachWallContactColumn(c, f); });
}

/// Calls each(column) on every column of a bond table, in its forEachColumn's order.
template <typename Each>
void forEachBondColumn(BondTable& table, Each each)
{
  struct Visitor : BondTable::ColumnVisitor
  {
    explicit Visitor(Each& e) : each(e) {}
    Each& each;
    void column(std::vector<int>& c) override { each(c); }
    void column(std::vector<std::uint8_t>& c) override { each(c); }
    void column(std::vector<float>& c) override { each(c); }
    void column(std::vector<double>& c) override { each(c); }
    void column(std::vector<BondStatus>& c) override { each(c); }
  } visitor(each);
  table.visitColumns(visitor);
}

std::uint32_t bondColumnCount()
{
  BondTable table;
  std::uint32_t n = 0;
  forEachBondColumn(table, [&](const auto&) { ++n; });
  return n;
}

void saveBonds(StateWriter& out, const BondTable& table)
{
  out.columns(bondColumnCount());
  // The visitor hands out mutable columns; saving only reads them.
  forEachBondColumn(const_cast<BondTable&>(table), [&](const auto& column) { out.column(column); });
}

void loadBonds(StateReader& in, BondTable& table, const char* name)
{
  in.columns(name, bondColumnCount());
  forEachBondColumn(table, [&](auto& column) { in.column(column, name); });
  const std::size_t rows = table.size();
  forEachBondColumn(table, [&](const auto& column) {
    if (column.size() != rows)
      throw StateError(std::string("its ") + name + " table has columns of different lengths");
  });
}

void saveEnergy(StateWriter& out, const EnergyReport& e)
{
  forEachEnergyTerm(e, [&](double v) { out.f64(v); });
}

void loadEnergy(StateReader& in, EnergyReport& e)
{
  forEachEnergyTerm(e, [&](double& v) { v = in.f64("the energy ledger"); });
}

/// Throws unless every column `each` walks has `rows` rows.
template <typename Each>
void checkRows(Each each, std::size_t rows, const char* table)
{
  each([&](const auto& column) {
    if (column.size() != rows)
      throw StateError(std::string("its ") + table + " table has columns of different lengths");
  });
}

/// Throws unless every index lies in [0, bound).
void checkIndices(const std::vector<int>& indices, std::size_t bound, const char* what)
{
  for (int k : indices)
    if (k < 0 || static_cast<std::size_t>(k) >= bound)
      throw StateError(std::string("its ") + what + " refer to an index out of range");
}
}  // namespace

SavedColumnCounts savedColumnCounts()
{
  SavedColumnCounts counts;
  counts.particles = particleColumnCount() + 1;  // the schedules
  counts.pair_contacts = pairContactColumnCount();
  counts.wall_contacts = wallContactColumnCount();
  counts.bonds = bondColumnCount();
  EnergyReport e;
  counts.energy_terms = countOf([&](auto f) { forEachEnergyTerm(e, f); });
  return counts;
}

void World::saveState(StateWriter& out) const
{
  out.u32(static_cast<std::uint32_t>(settings_.work_chunks));
  out.f64(settings_.time_step_s);
  out.f64(time_s_);
  out.u64(step_count_);
  out.u8(forces_current_ ? 1 : 0);

  out.columns(particleColumnCount());
  forEachParticleColumn(particles_, [&](const auto& column) { out.column(column); });
  out.u64(particles_.schedules.size());
  for (const VelocitySchedule& schedule : particles_.schedules)
  {
    out.vec3(schedule.initial_mps);
    out.u64(schedule.segments.size());
    for (const VelocitySchedule::Segment& segment : schedule.segments)
    {
      out.f64(segment.until_s);
      out.vec3(segment.velocity_mps);
    }
  }

  out.u64(walls_.size());
  for (const WallSpec& wall : walls_)
    out.text(wall.name);
  out.column(wall_offset_m_);
  out.column(wall_velocity_mps_);
  out.column(wall_force_n_);
  out.column(wall_torque_nm_);
  out.f64(wall_travel_since_build_m_);

  out.column(neighbors_.positionsAtBuildM());
  out.u64(neighbors_.buildCount());
  out.columns(pairContactColumnCount());
  forEachPairContactColumn(contacts_.pairs, [&](const auto& column) { out.column(column); });
  out.columns(wallContactColumnCount());
  forEachWallContactColumn(contacts_.walls, [&](const auto& column) { out.column(column); });
  out.column(chunk_cuts_);
  // The order: where each index's particle was added (a sort may have moved them since the
  // build), and the measure that decides the next sort.
  out.column(added_position_);
  out.u8(order_pending_ ? 1 : 0);
  out.f64(order_gap_);
  out.f64(order_gap_at_sort_);
  out.u8(resort_due_ ? 1 : 0);
  out.u64(resort_count_);

  forEachBondParam(bond_params_, [&](double v) { out.f64(v); });
  out.u8(bond_params_.compression_counts ? 1 : 0);
  saveBonds(out, pair_bonds_);
  saveBonds(out, wall_bonds_);
  out.u64(broken_bonds_.size());
  for (const BrokenBond& b : broken_bonds_)
  {
    out.u64(static_cast<std::uint64_t>(static_cast<std::int64_t>(b.id_a)));
    out.u64(static_cast<std::uint64_t>(static_cast<std::int64_t>(b.id_b)));
    out.u64(static_cast<std::uint64_t>(static_cast<std::int64_t>(b.wall)));
    out.f64(b.time_s);
  }

  out.f64(elastic_energy_j_);
  saveEnergy(out, accumulated_);
  out.u8(initial_energy_ ? 1 : 0);
  if (initial_energy_)
    saveEnergy(out, *initial_energy_);

  // The clumps' motion; their shapes and members come from the run's config.
  out.u64(clumps_.size());
  for (const Clump& clump : clumps_.clumps)
  {
    out.u64(static_cast<std::uint64_t>(static_cast<std::int64_t>(clump.id)));
    out.column(clump.member_index);
    out.vec3(clump.x_m);
    out.vec3(clump.v_mps);
    const Quat& q = clump.rotation.q_body_to_world;
    for (double c : { q.w(), q.x(), q.y(), q.z() })
      out.f64(c);
    for (int c = 0; c < 4; ++c)
      out.f64(clump.rotation.conjugate_momentum[c]);
    out.vec3(clump.force_n);
    out.vec3(clump.torque_nm);
  }
}

void World::loadState(StateReader& in)
{
  const std::uint32_t chunks = in.u32("the settings");
  if (chunks != static_cast<std::uint32_t>(settings_.work_chunks))
    throw StateError("it was saved with work_chunks = " + std::to_string(chunks) + ", this run has " +
                     std::to_string(settings_.work_chunks));
  const double time_step_s = in.f64("the settings");
  if (!(time_step_s > 0.0))
    throw StateError("its time step is not positive");
  settings_.time_step_s = time_step_s;
  time_s_ = in.f64("the clock");
  step_count_ = in.u64("the clock");
  forces_current_ = in.u8("the clock") != 0;

  const std::size_t particle_count = particles_.size();
  // The particles' ids by the place they were added in, and the clumps' members by id, as this
  // run built them: the saved run may have sorted them since.
  std::vector<int> id_added(particle_count);
  for (std::size_t k = 0; k < particle_count; ++k)
    id_added[k] = particles_.id[added_order_[k]];
  std::vector<std::vector<int>> member_ids(clumps_.size());
  for (std::size_t c = 0; c < clumps_.size(); ++c)
    for (int i : clumps_.clumps[c].member_index)
      member_ids[c].push_back(particles_.id[static_cast<std::size_t>(i)]);
  in.columns("particle", particleColumnCount());
  forEachParticleColumn(particles_, [&](auto& column) { in.column(column, "particle"); });
  if (particles_.size() != particle_count)
    throw StateError("it holds " + std::to_string(particles_.size()) + " particles, this run " +
                     std::to_string(particle_count));
  checkRows([&](auto f) { forEachParticleColumn(particles_, f); }, particle_count, "particle");
  particles_.schedules.resize(in.u64("the schedules"));
  for (VelocitySchedule& schedule : particles_.schedules)
  {
    schedule.initial_mps = in.vec3("the schedules");
    schedule.segments.resize(in.u64("the schedules"));
    for (VelocitySchedule::Segment& segment : schedule.segments)
    {
      segment.until_s = in.f64("the schedules");
      segment.velocity_mps = in.vec3("the schedules");
    }
  }
  for (std::size_t i = 0; i < particle_count; ++i)
    if (particles_.kinematic[i] && (particles_.schedule_index[i] < 0 ||
                                    static_cast<std::size_t>(particles_.schedule_index[i]) >= particles_.schedules.size()))
      throw StateError("its particles refer to a velocity schedule out of range");

  const std::uint64_t wall_count = in.u64("the walls");
  if (wall_count != walls_.size())
    throw StateError("it holds " + std::to_string(wall_count) + " walls, this run " + std::to_string(walls_.size()));
  for (const WallSpec& wall : walls_)
    if (const std::string name = in.text("the walls"); name != wall.name)
      throw StateError("its wall '" + name + "' is '" + wall.name + "' in this run");
  for (std::vector<Vec3>* column : { &wall_offset_m_, &wall_velocity_mps_, &wall_force_n_, &wall_torque_nm_ })
  {
    in.column(*column, "wall");
    if (column->size() != walls_.size())
      throw StateError("its wall table has columns of different lengths");
  }
  wall_travel_since_build_m_ = in.f64("the walls");

  std::vector<Vec3> x_at_build_m;
  in.column(x_at_build_m, "neighbour");
  neighbors_.restoreBuild(std::move(x_at_build_m), in.u64("the neighbour build"));
  in.columns("pair contact", pairContactColumnCount());
  forEachPairContactColumn(contacts_.pairs, [&](auto& column) { in.column(column, "pair contact"); });
  checkRows([&](auto f) { forEachPairContactColumn(contacts_.pairs, f); }, contacts_.pairs.size(), "pair contact");
  checkIndices(contacts_.pairs.i, particle_count, "pair contacts");
  checkIndices(contacts_.pairs.j, particle_count, "pair contacts");
  in.columns("wall contact", wallContactColumnCount());
  forEachWallContactColumn(contacts_.walls, [&](auto& column) { in.column(column, "wall contact"); });
  checkRows([&](auto f) { forEachWallContactColumn(contacts_.walls, f); }, contacts_.walls.size(), "wall contact");
  checkIndices(contacts_.walls.particle, particle_count, "wall contacts");
  checkIndices(contacts_.walls.wall, walls_.size(), "wall contacts");
  in.column(chunk_cuts_, "chunk");
  for (std::size_t cut : chunk_cuts_)
    if (cut > particle_count)
      throw StateError("its chunk cuts lie beyond the particles");
  in.column(added_position_, "order");
  std::vector<std::uint8_t> seen(particle_count, 0);
  if (added_position_.size() != particle_count)
    throw StateError("its order has " + std::to_string(added_position_.size()) + " entries for " +
                     std::to_string(particle_count) + " particles");
  for (std::size_t k = 0; k < particle_count; ++k)
  {
    const std::size_t position = added_position_[k];
    if (position >= particle_count || seen[position])
      throw StateError("its order is not a permutation of the particles");
    seen[position] = 1;
    added_order_[position] = k;
  }
  for (std::size_t k = 0; k < particle_count; ++k)
    if (particles_.id[added_order_[k]] != id_added[k])
      throw StateError("its particle added at place " + std::to_string(k) + " has id " +
                       std::to_string(particles_.id[added_order_[k]]) + ", this run's " + std::to_string(id_added[k]));
  order_pending_ = in.u8("the order") != 0;
  order_gap_ = in.f64("the order");
  order_gap_at_sort_ = in.f64("the order");
  resort_due_ = in.u8("the order") != 0;
  resort_count_ = in.u64("the order");

  forEachBondParam(bond_params_, [&](double& v) { v = in.f64("the bond parameters"); });
  bond_params_.compression_counts = in.u8("the bond parameters") != 0;
  loadBonds(in, pair_bonds_, "pair bond");
  loadBonds(in, wall_bonds_, "wall bond");
  checkIndices(pair_bonds_.i, particle_count, "pair bonds");
  checkIndices(pair_bonds_.j, particle_count, "pair bonds");
  checkIndices(wall_bonds_.i, particle_count, "wall bonds");
  checkIndices(wall_bonds_.j, walls_.size(), "wall bonds");
  // The links between the bonds and their pairs' contact candidates, whose rows the bond loops
  // read and write every step, follow from the pairs: formed again here, not taken from the file.
  for (const BondTable* table : { &pair_bonds_, &wall_bonds_ })
    for (std::size_t k = 1; k < table->size(); ++k)
      if (!(std::make_pair(table->i[k - 1], table->j[k - 1]) < std::make_pair(table->i[k], table->j[k])))
        throw StateError("its bonds are not sorted by pair");
  contacts_.linkBonds(pair_bonds_, wall_bonds_);
  broken_bonds_.resize(in.u64("the broken bonds"));
  for (BrokenBond& b : broken_bonds_)
  {
    b.id_a = static_cast<int>(static_cast<std::int64_t>(in.u64("the broken bonds")));
    b.id_b = static_cast<int>(static_cast<std::int64_t>(in.u64("the broken bonds")));
    b.wall = static_cast<int>(static_cast<std::int64_t>(in.u64("the broken bonds")));
    b.time_s = in.f64("the broken bonds");
  }

  elastic_energy_j_ = in.f64("the energy ledger");
  loadEnergy(in, accumulated_);
  initial_energy_.reset();
  if (in.u8("the energy ledger") != 0)
  {
    EnergyReport e0;
    loadEnergy(in, e0);
    initial_energy_ = e0;
  }

  const std::uint64_t clump_count = in.u64("the clumps");
  if (clump_count != clumps_.size())
    throw StateError("it holds " + std::to_string(clump_count) + " clumps, this run " + std::to_string(clumps_.size()));
  for (Clump& clump : clumps_.clumps)
  {
    const int id = static_cast<int>(static_cast<std::int64_t>(in.u64("the clumps")));
    std::vector<int> members;
    in.column(members, "clump");
    checkIndices(members, particle_count, "clumps");
    std::vector<int> ids;
    for (int i : members)
      ids.push_back(particles_.id[static_cast<std::size_t>(i)]);
    const std::size_t c = static_cast<std::size_t>(&clump - clumps_.clumps.data());
    if (id != clump.id || ids != member_ids[c])
      throw StateError("its clump " + std::to_string(id) + " is not this run's clump " + std::to_string(clump.id) +
                       " with the same members");
    clump.member_index = members;
    clump.x_m = in.vec3("the clumps");
    clump.v_mps = in.vec3("the clumps");
    double q[4];
    for (double& c : q)
      c = in.f64("the clumps");
    clump.rotation.q_body_to_world = Quat(q[0], q[1], q[2], q[3]);
    for (int c = 0; c < 4; ++c)
      clump.rotation.conjugate_momentum[c] = in.f64("the clumps");
    clump.omega_radps = worldAngularVelocity(clump.rotation, clump.principal_moments_kgm2);  // derived, not saved
    clump.force_n = in.vec3("the clumps");
    clump.torque_nm = in.vec3("the clumps");
  }
  for (std::size_t i = 0; i < particle_count; ++i)
    if (particles_.clump_index[i] < -1 || particles_.clump_index[i] >= static_cast<int>(clumps_.size()))
      throw StateError("its particles refer to a clump out of range");

  // Scratch the step forms again from the state above.
  body_constants_.clear();
  clump_walk_.clear();
  drift_current_ = false;
  proposed_.clear();
}
}  // namespace ice_ridge_dem
