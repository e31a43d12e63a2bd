#include "ice_ridge_dem/engine/packing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "ice_ridge_dem/engine/world.h"

namespace ice_ridge_dem
{
double uniformFromBits(std::uint64_t bits, double lo, double hi)
{
  return lo + (hi - lo) * static_cast<double>(bits >> 11) * 0x1.0p-53;
}

std::vector<WallSpec> domainSideWalls(double radius_m, const std::optional<PlanBox>& box, const Material& material)
{
  if (!box)
  {
    WallSpec side;
    side.name = "domain";
    side.type = WallType::Cylinder;
    side.radius_m = radius_m;
    side.inside = true;
    side.material = material;
    return { side };
  }
  std::vector<WallSpec> sides;
  const auto plane = [&](const char* name, const Vec3& inward, double half_extent_m) {
    WallSpec side;
    side.name = name;
    side.type = WallType::Plane;
    side.point_m = -half_extent_m * inward;
    side.axis = inward;
    side.material = material;
    sides.push_back(side);
  };
  plane("domain_x-", Vec3::UnitX(), 0.5 * box->length_m);
  plane("domain_x+", -Vec3::UnitX(), 0.5 * box->length_m);
  plane("domain_y-", Vec3::UnitY(), 0.5 * box->width_m);
  plane("domain_y+", -Vec3::UnitY(), 0.5 * box->width_m);
  return sides;
}

std::vector<WallSpec> packingWalls(const BuoyantPackingSpec& spec, const Material& material)
{
  WallSpec lid;
  lid.name = "lid";
  lid.type = WallType::Plane;
  lid.point_m = Vec3(0.0, 0.0, spec.lid_z_m);
  lid.axis = -Vec3::UnitZ();
  lid.material = material;
  std::vector<WallSpec> walls = { lid };
  for (const WallSpec& side : domainSideWalls(spec.domain_radius_m, spec.box, material))
    walls.push_back(side);
  return walls;
}

namespace
{
constexpr double kSoftRestitution = 0.2;

/// Runs one settling stage with the modulus divided by `softening`; updates the positions and
/// returns true when every block got slower than the settle speed (after `min_time_s`).
bool settleStage(const BuoyantPackingSpec& spec, double softening, double friction, double min_time_s,
                 double max_time_s, std::vector<ParticleSpec>& particles, std::vector<ClumpSpec>& clumps,
                 BuoyantPacking& out)
{
  WorldSettings settings;
  settings.particle_material = spec.material;
  settings.particle_material.youngs_modulus_pa /= softening;
  settings.particle_material.friction = friction;
  // The soft stages' contacts strongly damped (restitution at most kSoftRestitution): the blocks
  // come to rest sooner, and only where they rest is kept. (The last stage, at the real stiffness
  // and friction, keeps the real restitution: damped, it settled no faster.)
  if (softening > 1.0)
    settings.particle_material.restitution = std::min(settings.particle_material.restitution, kSoftRestitution);
  settings.water = spec.water;
  settings.water->drag_coefficient = spec.drag_coefficient;
  settings.skin_m = 0.1 * (clumps.empty() ? spec.radius_min_m : smallestMemberRadiusM(clumps));
  // The soft stages take a larger fraction of their (longer) Rayleigh step: their contacts are
  // strongly damped and only the packed geometry is kept.
  const double fraction = softening > 1.0 ? 0.35 : 0.2;
  settings.time_step_s = clumps.empty() ? recommendedTimeStepS(particles, settings.particle_material, fraction)
                                        : fraction * rayleighTimeStepS(smallestMemberRadiusM(clumps), settings.particle_material);
  settings.threads = spec.threads;
  settings.work_chunks = spec.work_chunks;

  World world(settings);
  for (const WallSpec& wall : packingWalls(spec, settings.particle_material))
    world.addWall(wall);
  // In slabs along x, so that the step's chunks are slabs (work_split.h).
  const std::vector<std::size_t> order = orderInSlabs(particles);
  for (std::size_t k : order)
    world.addParticle(particles[k]);
  for (const ClumpSpec& clump : clumps)
    world.addClump(clump);  // the World orders the members with the rest (World::orderParticles)

  const double check_interval_s = 0.25;
  const auto steps_per_check = static_cast<std::uint64_t>(std::ceil(check_interval_s / settings.time_step_s));
  bool settled = false;
  while (!settled && world.timeS() < max_time_s)
  {
    for (std::uint64_t s = 0; s < steps_per_check; ++s)
    {
      world.step();
      if (spec.progress && !spec.progress(out.sim_time_s + world.timeS()))
        throw PackingCancelled();
    }
    // Over every sphere, a slab's members included: a turning slab's ends move.
    double sum_sq = 0.0;
    for (const Vec3& v : world.particles().v_mps)
      sum_sq += v.squaredNorm();
    const double rms_speed = std::sqrt(sum_sq / static_cast<double>(world.particles().size()));
    // The soft stages only bring the blocks near rest (the final stage checks rest at the real
    // stiffness): three times the settle speed.
    settled = world.timeS() >= min_time_s && rms_speed < (softening > 1.0 ? 3.0 : 1.0) * spec.settle_speed_mps;
    out.final_rms_speed_mps = rms_speed;
  }
  // The k-th block added is particles[order[k]]; the World may have sorted it since
  // (World::addedOrder).
  for (std::size_t k = 0; k < order.size(); ++k)
  {
    ParticleSpec& p = particles[order[k]];
    p.position_m = world.particles().x_m[world.addedOrder()[k]];
    p.velocity_mps = Vec3::Zero();
    p.angular_velocity_radps = Vec3::Zero();
  }
  for (std::size_t k = 0; k < clumps.size(); ++k)
  {
    const Clump& c = world.clumps().clumps[k];
    clumps[k].position_m = c.x_m;
    clumps[k].orientation = inputOrientation(c).normalized();
    clumps[k].velocity_mps = Vec3::Zero();
    clumps[k].angular_velocity_radps = Vec3::Zero();
  }
  out.sim_time_s += world.timeS();
  out.steps += world.stepCount();
  return settled;
}
}  // namespace

double smallestMemberRadiusM(const std::vector<ClumpSpec>& clumps)
{
  double smallest = std::numeric_limits<double>::infinity();
  for (const ClumpSpec& c : clumps)
    for (const ClumpMemberSpec& m : c.members)
      smallest = std::min(smallest, m.radius_m);
  return smallest;
}

namespace
{
/// The slabs' lattice: cells that hold the largest slab tilted by up to kSlabTiltMaxRad from lying
/// flat, in layers below the lid whose slabs lie along x and along y in turn (crossed, as rubble
/// is not stacked), each slab tilted about a random horizontal axis. A rotation by theta about
/// any axis widens a box's half-extent h_i by at most (sin theta + 1 - cos theta) (h_j + h_k).
constexpr double kSlabTiltMaxRad = 0.15;

std::vector<ClumpSpec> seedSlabs(const BuoyantPackingSpec& spec, std::mt19937_64& rng)
{
  const SlabShape& shape = *spec.slabs;
  const double widen = std::sin(kSlabTiltMaxRad) + 1.0 - std::cos(kSlabTiltMaxRad);
  const double hl = 0.5 * shape.largestLengthM(), hw = 0.5 * shape.largestWidthM(), ht = 0.5 * shape.thickness_max_m;
  const double gap = 0.02 * shape.thickness_max_m;
  const double along = hl + widen * (hw + ht) + 0.5 * gap, across = hw + widen * (hl + ht) + 0.5 * gap;
  const double half_height = ht + widen * (hl + hw) + 0.5 * gap;
  const double plan_reach = std::hypot(along, across);
  std::vector<ClumpSpec> seeded;
  for (int layer = 0; static_cast<int>(seeded.size()) < spec.count; ++layer)
  {
    const bool along_x = layer % 2 == 0;
    const double ex = along_x ? along : across, ey = along_x ? across : along;
    const double z = spec.lid_z_m - half_height - 2.0 * half_height * layer;
    const double reach_x = spec.box ? 0.5 * spec.box->length_m - ex : spec.domain_radius_m - plan_reach;
    const double reach_y = spec.box ? 0.5 * spec.box->width_m - ey : spec.domain_radius_m - plan_reach;
    if (std::min(reach_x, reach_y) < 0.0)
      throw std::invalid_argument("packUnderLid: the domain is narrower than the largest slab");
    const int n_x = static_cast<int>(reach_x / (2.0 * ex)), n_y = static_cast<int>(reach_y / (2.0 * ey));
    for (int b = -n_y; b <= n_y && static_cast<int>(seeded.size()) < spec.count; ++b)
      for (int a = -n_x; a <= n_x && static_cast<int>(seeded.size()) < spec.count; ++a)
      {
        const double x = 2.0 * ex * a, y = 2.0 * ey * b;
        if (!spec.box && std::hypot(x, y) > reach_x)
          continue;
        const std::uint64_t bits_t = rng(), bits_l = rng(), bits_w = rng(), bits_axis = rng(), bits_tilt = rng();
        ClumpSpec slab = drawSlab(shape, bits_t, bits_l, bits_w, static_cast<int>(seeded.size()));
        const double axis_angle = uniformFromBits(bits_axis, 0.0, 2.0 * kPi);
        const Quat tilt(Eigen::AngleAxisd(uniformFromBits(bits_tilt, 0.0, kSlabTiltMaxRad),
                                          Vec3(std::cos(axis_angle), std::sin(axis_angle), 0.0)));
        const Quat yaw(Eigen::AngleAxisd(along_x ? 0.0 : 0.5 * kPi, Vec3::UnitZ()));
        slab.orientation = (tilt * yaw).normalized();
        slab.position_m = Vec3(x, y, z);
        seeded.push_back(std::move(slab));
      }
  }
  // Each slab's mass properties once, for every stage's World (about 1 ms each; independent).
  const double density = spec.material.density_kgpm3;
#pragma omp parallel for schedule(dynamic, 16) num_threads(spec.threads)
  for (std::size_t k = 0; k < seeded.size(); ++k)
    seeded[k].mass = clumpMassProperties(seeded[k], density);
  return seeded;
}
}  // namespace

BuoyantPacking packUnderLid(const BuoyantPackingSpec& spec)
{
  std::mt19937_64 rng(spec.seed);
  if (spec.slabs)
  {
    std::vector<ParticleSpec> none;
    std::vector<ClumpSpec> slabs = seedSlabs(spec, rng);
    BuoyantPacking out;
    settleStage(spec, spec.modulus_softening, spec.friction, 1.0, spec.max_time_s, none, slabs, out);
    for (double softening = spec.modulus_softening / 10.0; softening > 1.0; softening /= 10.0)
      settleStage(spec, softening, spec.friction, 0.5, 0.5, none, slabs, out);
    out.settled = settleStage(spec, 1.0, spec.material.friction, 0.5, 5.0, none, slabs, out);
    out.clumps = std::move(slabs);
    return out;
  }
  // A face-centred cubic lattice below the lid (triangular rows, layers offset), cut to the
  // cylinder (or the box) and filled until `count` blocks: neighbours 2.02 R_max apart, so no two
  // blocks touch, and the lattice is as dense as that allows (0.74 of the spheres of radius
  // R_max), which keeps the rise to the lid short.
  const double spacing = 2.02 * spec.radius_max_m;
  const double row = spacing * std::sqrt(3.0) / 2.0, layer_height = spacing * std::sqrt(2.0 / 3.0);
  const double reach = spec.domain_radius_m - spec.radius_max_m;
  // The box's reach along x and y (a centre at most this far from the axis stays inside).
  const double reach_x = spec.box ? 0.5 * spec.box->length_m - spec.radius_max_m : reach;
  const double reach_y = spec.box ? 0.5 * spec.box->width_m - spec.radius_max_m : reach;
  const int n_x = static_cast<int>(reach_x / spacing) + 1, n_y = static_cast<int>(reach_y / row) + 1;
  const auto outside = [&](double x, double y) {
    return spec.box ? std::abs(x) > reach_x || std::abs(y) > reach_y : x * x + y * y > reach * reach;
  };
  // A domain that holds a block (reach >= 0) holds one on the axis of every third layer, so the
  // seeding ends; a narrower one would never fill.
  if (std::min(reach_x, reach_y) < 0.0)
    throw std::invalid_argument("packUnderLid: the domain is narrower than a block of radius_max_m");
  std::vector<ParticleSpec> seeded;
  for (int layer = 0; static_cast<int>(seeded.size()) < spec.count; ++layer)
  {
    const double z = spec.lid_z_m - spec.radius_max_m - layer * layer_height;
    // ABC stacking: each layer shifted by a third of the triangle's height.
    const double shift_x = (layer % 3) * 0.5 * spacing, shift_y = (layer % 3) * row / 3.0;
    for (int b = -n_y; b <= n_y && static_cast<int>(seeded.size()) < spec.count; ++b)
      for (int a = -n_x; a <= n_x && static_cast<int>(seeded.size()) < spec.count; ++a)
      {
        const double x = a * spacing + (b % 2 != 0 ? 0.5 * spacing : 0.0) + shift_x - (layer % 3 == 2 ? spacing : 0.0);
        const double y = b * row + shift_y;
        if (outside(x, y))
          continue;
        ParticleSpec p;
        p.id = static_cast<int>(seeded.size());
        p.radius_m = uniformFromBits(rng(), spec.radius_min_m, spec.radius_max_m);
        p.position_m = Vec3(x, y, z);
        seeded.push_back(p);
      }
  }
  BuoyantPacking out;
  // Soft stage: rise and pack with a large step. Then the modulus steps up to the real one in
  // factors of about ten, so that the energy the shrinking overlaps release each time is small.
  // The soft stages slide with spec.friction (dense when low); the last one has the material's.
  // Packed means at rest at the real stiffness, in the final stage.
  std::vector<ClumpSpec> no_clumps;
  settleStage(spec, spec.modulus_softening, spec.friction, 1.0, spec.max_time_s, seeded, no_clumps, out);
  // The intermediate stiffnesses are a ramp, not a settling: 0.5 s each.
  for (double softening = spec.modulus_softening / 10.0; softening > 1.0; softening /= 10.0)
    settleStage(spec, softening, spec.friction, 0.5, 0.5, seeded, no_clumps, out);
  out.settled = settleStage(spec, 1.0, spec.material.friction, 0.5, 5.0, seeded, no_clumps, out);
  out.particles = seeded;
  return out;
}
}  // namespace ice_ridge_dem
