// Stage "stability check": a non-finite state, a runaway speed, or energy created; and the
// energy ledger it reads.
#include <array>
#include <cmath>
#include <sstream>

#include "ice_ridge_dem/engine/parallel.h"
#include "ice_ridge_dem/engine/world.h"

namespace ice_ridge_dem
{
void World::checkStability()
{
  const ParticleStore& p = particles_;
  const double max_sq = settings_.max_speed_mps * settings_.max_speed_mps;
  bool ok = true;
  for (const PassResult& pass : passes_)
    ok = ok && pass.finite && pass.max_speed_sq <= max_sq;
  for (std::size_t i = 0; !ok && i < p.size(); ++i)
  {
    const double speed_sq = p.v_mps[i].squaredNorm();
    const bool finite = p.x_m[i].allFinite() && std::isfinite(speed_sq) && p.omega_radps[i].allFinite();
    if (finite && speed_sq <= max_sq)
      continue;
    std::ostringstream msg;
    msg << "unstable run at t = " << time_s_ << " s (step " << step_count_ << "): particle " << p.id[i];
    if (!finite)
      msg << " has a non-finite position or velocity";
    else
      msg << " moves at " << std::sqrt(speed_sq) << " m/s, above max_speed_mps = " << settings_.max_speed_mps;
    msg << "; the time step " << settings_.time_step_s << " s is probably too large for the stiffness";
    throw InstabilityError(msg.str());
  }
  if (settings_.energy_check_interval > 0 && step_count_ % settings_.energy_check_interval == 0)
    checkEnergyGrowth();
}

// An integrator that has gone unstable creates energy. The guard allows the ledger's balance to
// grow by at most every legitimate energy flow together (initial kinetic energy, potential energy
// released, energy dissipated, boundary work) plus 1 J: far beyond integration error and the
// small non-conservation of the total-form Mindlin spring, far below a blow-up.
void World::checkEnergyGrowth()
{
  if (!initial_energy_)
  {
    initial_energy_ = energy();
    return;
  }
  checkEnergyNow();
}

void World::checkEnergyNow() const
{
  if (!initial_energy_ || settings_.energy_check_interval <= 0)
    return;
  const EnergyReport now = energy();
  const EnergyReport& e0 = *initial_energy_;
  const double created = now.balanceJ() - e0.balanceJ();
  const double dissipated = now.damping_dissipated_j + now.friction_dissipated_j + now.rolling_dissipated_j +
                            now.drag_dissipated_j;
  const double allowance =
      1.0 + e0.kinetic_j + std::abs(now.potential_j - e0.potential_j) + dissipated + std::abs(now.boundary_work_j);
  if (std::isfinite(created) && created <= allowance)
    return;
  std::ostringstream msg;
  msg << "unstable run at t = " << time_s_ << " s (step " << step_count_ << "): the energy grew by " << created
      << " J, more than the " << allowance << " J that entered or was released; the time step "
      << settings_.time_step_s << " s is probably too large for the stiffness";
  throw InstabilityError(msg.str());
}

EnergyReport World::energy() const
{
  EnergyReport e = accumulated_;
  const ParticleStore& p = particles_;
  const Vec3& g = settings_.gravity_mps2;
  const double s_n = bond_params_.normal_stiffness_npm3, s_t = bond_params_.shear_factor * s_n;
  // Per chunk of the particles and of each bond table (fixed ranges, work_split.h's chunk count),
  // added up in chunk order: the same sums on any thread count.
  struct alignas(64) Partial
  {
    double kinetic_j = 0.0, potential_j = 0.0, bond_elastic_j = 0.0;
  };
  const int chunks = settings_.work_chunks;
  // On the stack, so that the step's energy check allocates nothing: at most 3 x 256 lines.
  std::array<Partial, 3 * kMaxWorkChunks> partial{};
  forEachChunk(p.size(), chunks, settings_.threads, [&](int c, std::size_t begin, std::size_t end) {
    Partial& sum = partial[c];
    for (std::size_t i = begin; i < end; ++i)
    {
      if (p.kinematic[i] || p.clump_index[i] >= 0)  // a clump's members: counted with their clump below
        continue;
      sum.kinetic_j +=
          0.5 * p.mass_kg[i] * p.v_mps[i].squaredNorm() + 0.5 * p.inertia_kgm2[i] * p.omega_radps[i].squaredNorm();
      sum.potential_j -= (p.mass_kg[i] * g + p.external_force_n[i]).dot(p.x_m[i]);
      if (settings_.water)
        sum.potential_j += buoyancyPotentialJ(*settings_.water, -g.z(), p.x_m[i].z(), p.radius_m[i]);
    }
  });
  int offset = chunks;
  for (const BondTable* table : { &pair_bonds_, &wall_bonds_ })
  {
    forEachChunk(table->size(), chunks, settings_.threads, [&](int c, std::size_t begin, std::size_t end) {
      Partial& sum = partial[static_cast<std::size_t>(offset + c)];
      for (std::size_t k = begin; k < end; ++k)
        sum.bond_elastic_j += bondElasticEnergyJ(table->trial(k), table->section(k), s_n, s_t, table->damage[k]);
    });
    offset += chunks;
  }
  e.kinetic_j = 0.0;
  e.potential_j = 0.0;
  e.bond_elastic_j = 0.0;
  for (int c = 0; c < 3 * chunks; ++c)
  {
    const Partial& sum = partial[static_cast<std::size_t>(c)];
    e.kinetic_j += sum.kinetic_j;
    e.potential_j += sum.potential_j;
    e.bond_elastic_j += sum.bond_elastic_j;
  }
  // The clumps, in their order: each a rigid body, its energy counted once.
  for (const Clump& clump : clumps_.clumps)
  {
    e.kinetic_j += clumpKineticEnergyJ(clump);
    e.potential_j += clumpPotentialJ(clump);
  }
  e.elastic_j = elastic_energy_j_;
  return e;
}
}  // namespace ice_ridge_dem
