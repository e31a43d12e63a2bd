#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ice_ridge_dem/engine/body_forces.h"
#include "ice_ridge_dem/engine/bond_table.h"
#include "ice_ridge_dem/engine/clumps.h"
#include "ice_ridge_dem/engine/contact_law.h"
#include "ice_ridge_dem/engine/contact_table.h"
#include "ice_ridge_dem/engine/energy.h"
#include "ice_ridge_dem/engine/neighbor_search.h"
#include "ice_ridge_dem/engine/pair_bond_kernel.h"
#include "ice_ridge_dem/engine/parallel.h"
#include "ice_ridge_dem/engine/particles.h"
#include "ice_ridge_dem/engine/walls.h"
#include "ice_ridge_dem/engine/work_split.h"

namespace ice_ridge_dem
{
class StateWriter;
class StateReader;

/// WorldSettings::resort_gap_factor's default and bounds (0 turns the sorts off).
constexpr double kDefaultResortGapFactor = 2.0;
constexpr double kMinResortGapFactor = 1.1;
constexpr double kMaxResortGapFactor = 1000.0;

/// Everything a World needs that is not a particle or a wall.
struct WorldSettings
{
  double time_step_s = 0.0;                ///< required, > 0 (see recommendedTimeStepS)
  Vec3 gravity_mps2 = Vec3(0.0, 0.0, -9.81);
  std::optional<Water> water;              ///< none: no buoyancy and no drag
  Material particle_material;
  double skin_m = 0.05;                    ///< Verlet skin of the neighbour search
  bool clamp_normal_force = false;         ///< false: LIGGGHTS default, F_N may turn attractive
  double max_speed_mps = 100.0;            ///< a faster particle means the run went unstable
  int energy_check_interval = 64;          ///< steps between checks of the energy ledger (0: off)
  int threads = 2;                         ///< OpenMP threads of the step, [1, kMaxThreads]; results do not depend on it
  /// Chunks the interactions are split into (work_split.h), [1, kMaxWorkChunks]: part of the
  /// run like the order of the particles (the order of the sums follows it), not of the machine.
  int work_chunks = 16;
  /// The particles are sorted again (World's order, addParticle) at the neighbour rebuild after
  /// the one where the mean index gap j - i of the candidate pairs and bonds has grown past this
  /// factor of its value after the last sort (blocks that travelled far from their neighbours in
  /// memory); 0: never. 0 or in [kMinResortGapFactor, kMaxResortGapFactor] (resortGapFactorRule).
  double resort_gap_factor = kDefaultResortGapFactor;
};

/// Whether `factor` is a WorldSettings::resort_gap_factor the World takes, and the rule as the
/// errors of the World and of the configs give it: "0 (never sort again) or in [1.1, 1000]".
bool isResortGapFactor(double factor);
std::string resortGapFactorRule();

/// Thrown when a run becomes unstable: a non-finite state, a runaway speed, or energy created
/// beyond every legitimate flow of the ledger (see World::checkEnergyGrowth).
class InstabilityError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// Default time step: `fraction` of the Rayleigh step of the smallest particle, s.
double recommendedTimeStepS(const std::vector<ParticleSpec>& particles, const Material& material, double fraction);

/// Numbers of bonds by state.
struct BondCounts
{
  std::size_t intact = 0, softening = 0, broken = 0;
};

/// The DEM world: particles, walls, contacts, freeze bonds, and the velocity Verlet step.
class World
{
public:
  explicit World(const WorldSettings& settings);

  /// Adds a particle. The World keeps its particles in an order of its own, slabs along x walked
  /// along a Z-order curve (orderInSlabs): before the first bonds or force evaluation it sorts
  /// the particles added so far, whatever order they came in, so that the step's chunks are
  /// slabs of the assembly (its parallel speed does not depend on the input's order) and the
  /// order, a total one, is the same for any permutation of the same particles (so are the
  /// results, to the bit). Indices refer to that order; addedOrder() maps back. Returns the index
  /// it has until that sort.
  std::size_t addParticle(const ParticleSpec& spec);
  /// Puts the particle now at index order[k] at index k (order a permutation of the indices):
  /// every column, clump, contact and bond follows (a pair whose indices turn is stored as seen
  /// from its other particle, see BondTable::renumber), and addedOrder() still maps the user's
  /// order. The results of the steps after it differ from those without it only in the order of
  /// the sums. The World's own sorts use it (at the build, and when the order has degraded:
  /// WorldSettings::resort_gap_factor). Throws std::invalid_argument for a non-permutation.
  void reorderParticles(const std::vector<std::size_t>& order);
  /// How many times the particles were sorted again because the order had degraded.
  std::uint64_t resortCount() const { return resort_count_; }
  /// The mean index gap j - i of the candidate pairs and pair bonds at the last neighbour
  /// rebuild, and at the first rebuild after the last sort that found any (the measure of the
  /// order; 0 before).
  double orderGap() const { return order_gap_; }
  double orderGapAtSort() const { return order_gap_at_sort_; }
  /// The particles in the order they were added: addedOrder()[k] is the index of the k-th one
  /// (outputs keyed by the user walk this, so that they keep the user's order).
  const std::vector<std::size_t>& addedOrder() const { return added_order_; }
  /// Where the particle of index i was added: addedPosition()[i] (the inverse of addedOrder).
  const std::vector<std::size_t>& addedPosition() const { return added_position_; }
  std::size_t addWall(const WallSpec& spec);
  /// Adds a rigid clump (clumps.h): its members become particles (their ids the members' ids,
  /// clump_index this clump's index), placed and moving as the spec says, with the mass
  /// properties of the union of the members at the particle material's density. For the
  /// contact law's effective mass m* a member counts with its clump's mass (its mass_kg and
  /// inv_mass_per_kg are the clump's, as LIGGGHTS' fix multisphere does); its inertia_kgm2 is
  /// the clump's smallest principal moment over the member count (only the rolling friction's
  /// anti-chatter guard reads it: the members' guards together then stop the clump's spin at
  /// most). Two members of one clump never touch or bond. Throws std::invalid_argument for an
  /// empty clump, members unusable by unionMassProperties, or water drag (not modelled for
  /// clumps yet). Returns the clump's index.
  std::size_t addClump(const ClumpSpec& spec);
  const ClumpStore& clumps() const { return clumps_; }

  /// Forms freeze bonds now (the formation instant): between particles whose surfaces are at most
  /// `gap_m` apart and from particles to walls marked `bonded`. Returns the number formed.
  std::size_t formBonds(const BondParams& params, double gap_m);
  /// Largest stable step of the bonded system, 2 / omega_max with omega_max^2 = max_i (2/m_i)
  /// sum_bonds (k_n + 3.5 k_t), k = S A (docs/model.md section 2); infinite without bonds. The
  /// max runs over bodies: a clump is one (the bonds of all its members summed on its mass), a
  /// free sphere another.
  double bondStableTimeStepS() const;
  /// Changes the time step (before the first step, e.g. once bonds bound it).
  void setTimeStepS(double time_step_s);

  /// Sets wall k's velocity from now on: the wall then moves at it until set again (a driven
  /// body's, drive.h; replaces the velocity schedule of its spec).
  void setWallVelocity(std::size_t k, const Vec3& velocity_mps);

  /// Advances the world by one time step.
  void step();
  /// The forces at the current state, as the first step evaluates them (nothing when they are
  /// current): for a driven body whose first half kick needs its load at the start.
  void evaluateForces();
  /// The energy guard of the step (it runs every energy_check_interval steps), now: throws
  /// InstabilityError when the run created energy. A run calls it after its last step, so that
  /// a short run is checked too.
  void checkEnergyNow() const;

  double timeS() const { return time_s_; }
  std::uint64_t stepCount() const { return step_count_; }
  double timeStepS() const { return settings_.time_step_s; }
  const WorldSettings& settings() const { return settings_; }
  const ParticleStore& particles() const { return particles_; }
  const ContactTable& contacts() const { return contacts_; }
  const NeighborSearch& neighborSearch() const { return neighbors_; }
  const std::vector<WallSpec>& walls() const { return walls_; }
  /// Current displacement of wall k from its spec position, m.
  const Vec3& wallOffsetM(std::size_t k) const { return wall_offset_m_[k]; }
  /// Resultant force the particles exert on wall k at the last force evaluation, N.
  const Vec3& wallForceN(std::size_t k) const { return wall_force_n_[k]; }
  /// Resultant torque about the wall's current reference point, N m.
  const Vec3& wallTorqueNm(std::size_t k) const { return wall_torque_nm_[k]; }
  EnergyReport energy() const;
  /// The ledger at the first force evaluation (none before it), the reference of the blow-up guard.
  const std::optional<EnergyReport>& initialEnergy() const { return initial_energy_; }
  const BondParams& bondParams() const { return bond_params_; }
  const BondTable& pairBonds() const { return pair_bonds_; }   ///< i < j particle indices
  const BondTable& wallBonds() const { return wall_bonds_; }   ///< j is the wall index
  const std::vector<BrokenBond>& brokenBonds() const { return broken_bonds_; }
  BondCounts bondCounts() const;
  /// Cut points of the interaction chunks since the last neighbour rebuild (work_split.h).
  const std::vector<std::size_t>& chunkCuts() const { return chunk_cuts_; }
  /// Number of contacts touching now, bonded pairs' included.
  std::size_t touchingContactCount() const;

  /// Saves the whole state the step reads, for a checkpoint (world_state.cpp): the particles,
  /// the walls' offsets, velocities and loads, the contact histories, the bond tables, the
  /// neighbour build, the chunks, time, step count and the energy ledger. The walls themselves
  /// and the settings other than the time step come from the run's config.
  void saveState(StateWriter& out) const;
  /// Loads a saveState into a World built as the saved one was (same settings and walls): it
  /// then steps bitwise as the saved one would have. Throws StateError when the state does not
  /// fit this World (its walls, work chunks or columns differ); the World is not usable then.
  void loadState(StateReader& in);

private:
  /// Energy terms of one chunk's contact evaluations.
  struct ContactSums
  {
    double elastic_energy_j = 0.0, damping_power_w = 0.0, friction_power_w = 0.0;
    ContactSums& operator+=(const ContactSums& other)
    {
      elastic_energy_j += other.elastic_energy_j;
      damping_power_w += other.damping_power_w;
      friction_power_w += other.friction_power_w;
      return *this;
    }
  };
  /// What one chunk of interactions adds up besides the particles' loads (which it adds onto the
  /// particles themselves, see work_split.h): the loads on the walls (torque about their
  /// reference point), energy terms and failures. The step adds the chunks' sums in chunk order.
  /// One cache line or more each, so that two threads never write to a shared line.
  struct alignas(64) ChunkSums
  {
    std::vector<Vec3> wall_force_n, wall_torque_nm;
    ContactSums contact;
    double bond_dissipated_j = 0.0;  ///< released by damage and failures in this evaluation
    std::size_t bonds_broken = 0;    ///< bonds that failed in this evaluation
    void reset(std::size_t wall_count);
  };
  /// A thread's blocks for the SIMD kernels (their contents never outlive one block of bonds).
  struct alignas(64) KernelScratch
  {
    PairBondBlock bond_block;
    PairContactBlock contact_block;
  };
  /// Where one chunk's interaction loops add their loads (step_loads.h).
  struct ChunkLoads;
  /// Per-chunk results of the particle passes.
  struct alignas(64) PassResult
  {
    double max_speed_sq = 0.0;
    double drag_power_w = 0.0, rolling_power_w = 0.0, boundary_power_w = 0.0;
    bool finite = true;
  };
  /// Largest squared displacement since the neighbour build, per chunk of the drift pass, so that
  /// the rebuild test need not read every position again on one thread.
  struct alignas(64) Drift
  {
    double max_sq_m2 = 0.0;
  };

  // The stages of a step, in the order World::step calls them, each in a file of its own.
  void kickAndDrift();                               // step_integration.cpp
  void updateNeighbors();                            // step_neighbors.cpp
  void balanceChunks(bool measure_order);            // step_neighbors.cpp
  /// Contact, bond and body forces, and (`closing_kick`) the closing half kick: the interactions
  /// chunk by chunk in two colours, and each chunk's particles given their body loads and kick
  /// as soon as their last interaction chunk is done (work_split.h, chunksCompletedBy), while
  /// they are in this core's cache and without a pass of its own.
  void addLoadsAndKick(double increment_dt, bool closing_kick);  // step_interactions.cpp
  void prepareBodyLoads();                                         // step_integration.cpp
  /// Rolling friction's torque, body loads and (kick) the closing half kick of particles
  /// [begin, end); their powers and checks.
  PassResult addBodyLoadsAndKick(std::size_t begin, std::size_t end, bool kick);  // step_integration.cpp
  void addBodyPowers();                                            // step_integration.cpp
  void removeBrokenBonds();                          // step_bonds.cpp
  void checkStability();                             // step_checks.cpp
  void checkEnergyGrowth();                          // step_checks.cpp
  // The clumps' stages, run only when there are clumps (step_clumps.cpp): after kickAndDrift,
  // each clump's first half kick and drift, its members placed and moving with it; after the
  // interactions, its members' loads and its body loads summed and (kick) its closing half kick.
  void driftClumps();
  void addClumpLoadsAndKick(bool kick);
  /// Leaves out of `pairs` those of two members of one clump.
  void removeSameClumpPairs(std::vector<ParticlePair>& pairs) const;
  /// The clump's potential energy of gravity and buoyancy, J (step_clumps.cpp).
  double clumpPotentialJ(const Clump& clump) const;
  /// The forces at the current state without a step (t = 0, or after particles were added).
  void evaluateForcesNow();
  /// Sorts the particles added since the last sort into the World's order (addParticle), while
  /// nothing refers to their indices yet (no contacts, bonds or steps); otherwise keeps them.
  void orderParticles();
  /// Puts the particles in the World's order (orderInSlabs of their current positions).
  void sortParticles();
  /// At a neighbour rebuild: sorts the particles again when the last rebuild found the order
  /// degraded (balanceChunks).
  void resortIfDegraded();
  // The interaction loops of one chunk, over [begin, end) of their (particle-sorted) table;
  // a bond loop also evaluates the contact of its bonded pair.
  void addPairContacts(std::size_t begin, std::size_t end, ChunkLoads& out, double increment_dt);  // step_contacts.cpp
  void addWallContacts(std::size_t begin, std::size_t end, ChunkLoads& out, double increment_dt);  // step_contacts.cpp
  void addPairBonds(std::size_t begin, std::size_t end, ChunkLoads& out, double increment_dt);     // step_bonds.cpp
  void addWallBonds(std::size_t begin, std::size_t end, ChunkLoads& out, double increment_dt);     // step_bonds.cpp
  /// One geometry bond by the scalar laws (a particle centre inside the wall).
  void addWallBondScalar(std::size_t k, ChunkLoads& out, double increment_dt);

  WorldSettings settings_;
  HertzMindlinParams pair_params_;
  std::vector<HertzMindlinParams> wall_params_;
  ParticleStore particles_;
  ClumpStore clumps_;
  /// Scratch of the clumps' buoyancy (their members in the world frame): for the ledger, and one
  /// per thread for the clump passes.
  mutable std::vector<ClumpMember> clump_scratch_;
  std::vector<std::vector<ClumpMember>> clump_thread_scratch_;
  /// Per chunk of the clump passes: the largest squared member displacement since the build, the
  /// drag's power, and the first clump whose state or load is not finite (-1: none).
  struct alignas(64) ClumpPass
  {
    double max_sq_m2 = 0.0, drag_power_w = 0.0;
    long unstable = -1;
  };
  std::vector<ClumpPass> clump_passes_;
  /// The order the clump passes walk the clumps in: by their first member's index, so that they
  /// read and write the particle columns front to back (formed again after a sort or an addClump).
  std::vector<std::size_t> clump_walk_;
  const std::vector<std::size_t>& clumpWalk();
  std::vector<std::size_t> added_order_, added_position_;
  bool order_pending_ = false;  ///< particles were added since the last orderParticles
  double order_gap_ = 0.0, order_gap_at_sort_ = 0.0;  ///< see orderGap(); 0 at sort: not measured yet
  bool resort_due_ = false;
  std::uint64_t resort_count_ = 0;
  std::vector<WallSpec> walls_;
  std::vector<Vec3> wall_offset_m_, wall_velocity_mps_, wall_force_n_, wall_torque_nm_;
  double wall_travel_since_build_m_ = 0.0;
  NeighborSearch neighbors_;
  ContactTable contacts_;
  /// Cut points of the interaction chunks (work_split.h), set at every neighbour rebuild.
  std::vector<std::size_t> chunk_cuts_;
  std::vector<double> chunk_cost_;         ///< scratch of balanceChunks
  std::vector<std::size_t> chunk_reach_;   ///< scratch of balanceChunks
  std::vector<ChunkSums> chunk_sums_;
  ChunkMarks chunk_marks_;  ///< which chunks of colour 0 are done, for those of colour 1
  /// Where each chunk's run of the four interaction tables begins (pairs, pair bonds, wall
  /// contacts, wall bonds), found every step; kept so that the step allocates nothing.
  std::array<std::vector<std::size_t>, 4> chunk_table_starts_;
  std::vector<std::unique_ptr<KernelScratch>> scratch_;  ///< one per thread
  std::vector<PassResult> passes_;  ///< one per chunk of the body-load pass (the interaction chunks)
  std::vector<Drift> drift_;        ///< one per chunk of the drift pass
  /// Per particle, for the body loads: I / dt for the rolling friction's guard (formed again when
  /// dt or the particle count changes) and, while the water has drag, R^5 for its rotational drag
  /// (when the count changes). Particles are only ever appended; reorderParticles, addClump and
  /// loadState clear both, as a way to remove particles must.
  struct BodyLoadConstants
  {
    std::vector<double> spin_stop_nms, radius_pow5_m5;
    double time_step_s = 0.0;
    void clear()
    {
      spin_stop_nms.clear();
      radius_pow5_m5.clear();
      time_step_s = 0.0;
    }
  };
  BodyLoadConstants body_constants_;
  bool drift_current_ = false;  ///< set by kickAndDrift, used once by updateNeighbors
  std::vector<ParticlePair> proposed_;
  bool forces_current_ = false;
  double time_s_ = 0.0;
  std::uint64_t step_count_ = 0;
  double elastic_energy_j_ = 0.0;
  EnergyReport accumulated_;  ///< only the dissipated and work terms are used
  std::optional<EnergyReport> initial_energy_;  ///< at the first step, for the blow-up guard
  BondParams bond_params_;
  BondTable pair_bonds_, wall_bonds_;
  std::vector<BrokenBond> broken_bonds_;
};
}  // namespace ice_ridge_dem
