#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <vector>

#include "ice_ridge_dem/engine/body_forces.h"
#include "ice_ridge_dem/engine/material.h"
#include "ice_ridge_dem/engine/particles.h"
#include "ice_ridge_dem/engine/slab_blocks.h"
#include "ice_ridge_dem/engine/walls.h"

namespace ice_ridge_dem
{
/// Called by a packing after every step with its simulated time so far (over all its stages), s;
/// returning false cancels the packing, which then throws PackingCancelled. Lets a caller report
/// progress and stop a long packing (the node on SIGINT) without waiting for its end.
using PackingProgress = std::function<bool(double packing_time_s)>;

/// Thrown by a packing whose PackingProgress returned false.
class PackingCancelled : public std::runtime_error
{
public:
  PackingCancelled() : std::runtime_error("the packing was cancelled") {}
};

/// A rectangular domain in plan, centred on the z axis: x in [-length/2, length/2] (the structure
/// scenario's travel), y in [-width/2, width/2], bounded by four vertical planes.
struct PlanBox
{
  double length_m = 0.0;
  double width_m = 0.0;
};

/// The side walls of a keel's domain, of `material`, facing in: the cylinder of `radius_m` about
/// the z axis (named "domain"), or the four planes of `box` when given ("domain_x-", "domain_x+",
/// "domain_y-", "domain_y+").
std::vector<WallSpec> domainSideWalls(double radius_m, const std::optional<PlanBox>& box, const Material& material);

/// A buoyant packing: polydisperse ice blocks seeded on a loose lattice below a horizontal lid
/// inside a vertical cylinder (or a box), then left to rise and pack against the lid under buoyancy.
/// The blocks are spheres of radius_min_m to radius_max_m, or the slabs of `slabs` (rigid clumps).
struct BuoyantPackingSpec
{
  int count = 500;
  double radius_min_m = 0.2275;
  double radius_max_m = 0.4725;
  std::optional<SlabShape> slabs;  ///< slab blocks instead of spheres
  std::uint64_t seed = 1;
  double domain_radius_m = 10.0;   ///< cylinder about the z axis
  std::optional<PlanBox> box;      ///< a box domain instead of the cylinder
  double lid_z_m = 0.0;            ///< underside of the lid; blocks pack below it
  Material material;
  Water water;
  /// The packing runs with E divided by this factor (a larger stable step); the packed
  /// geometry barely depends on it because overlaps stay tiny either way.
  double modulus_softening = 100.0;
  double drag_coefficient = 1.0;   ///< water drag while packing, to settle quickly
  double friction = 0.0;           ///< sliding friction of the soft stages (0: a dense random packing);
                                   ///< the final stage at the real stiffness has the material's
  double settle_speed_mps = 0.01;  ///< packed when the RMS block speed is below this
  double max_time_s = 60.0;        ///< simulated time limit of the packing
  int threads = 2;                 ///< threads of the packing's step (the packing does not depend on it)
  int work_chunks = 16;            ///< chunks of the packing's step (it does depend on them)
  PackingProgress progress;        ///< optional; none runs the packing to its end
};

struct BuoyantPacking
{
  std::vector<ParticleSpec> particles;  ///< ids 0..count-1, at rest (none when the blocks are slabs)
  std::vector<ClumpSpec> clumps;        ///< the slabs, ids 0..count-1, at rest, with their mass properties
  double sim_time_s = 0.0;
  std::uint64_t steps = 0;
  bool settled = false;
  double final_rms_speed_mps = 0.0;  ///< root-mean-square block speed at the end
};

/// Uniform radius in [lo, hi] from a 64-bit generator, independent of the standard library.
double uniformFromBits(std::uint64_t bits, double lo, double hi);

/// The smallest member radius of the clumps (infinity for none), m: their Rayleigh step.
double smallestMemberRadiusM(const std::vector<ClumpSpec>& clumps);

/// The lid (a plane facing down) and the domain's side walls of a packing, of `material`.
std::vector<WallSpec> packingWalls(const BuoyantPackingSpec& spec, const Material& material);

/// Seeds the blocks on a lattice (radii, or the slabs' sizes and tilts, from `seed`), packs them,
/// and returns them at rest.
BuoyantPacking packUnderLid(const BuoyantPackingSpec& spec);
}  // namespace ice_ridge_dem
