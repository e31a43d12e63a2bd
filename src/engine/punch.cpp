#include "ice_ridge_dem/engine/punch.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "ice_ridge_dem/engine/packing.h"
#include "ice_ridge_dem/engine/sphere.h"

namespace ice_ridge_dem
{
namespace
{

WallSpec ring(const std::string& name, double inner, double outer, double bottom, double top, const Material& m)
{
  WallSpec w;
  w.name = name;
  w.type = WallType::Ring;
  w.point_m = Vec3::Zero();
  w.axis = Vec3::UnitZ();
  w.inner_radius_m = inner;
  w.radius_m = outer;
  w.bottom_m = bottom;
  w.top_m = top;
  w.material = m;
  return w;
}

World buildPunchWorld(const PunchSpec& spec, const Keel& keel, std::size_t& indenter, std::size_t& bonds_formed)
{
  const PunchGeometry& g = spec.geometry;
  if (g.domain_box)
    throw std::invalid_argument("PunchRun: the punch runs in the cylinder domain, not in a box");
  World world(keelWorldSettings(spec, keel.blocks, keel.slabs));
  const double bottom = layerUndersideZM(spec), top = layerFreeboardM(spec);
  WallSpec domain = domainSideWalls(g.domain_radius_m, std::nullopt, spec.material).front();
  domain.bonded = spec.bond_to_wall;
  world.addWall(domain);
  WallSpec layer = ring("consolidated_layer", 0.5 * g.indenter_diameter_m, g.domain_radius_m + 1.0, bottom, top,
                        spec.material);
  layer.bonded = spec.bond_to_layer;
  world.addWall(layer);
  WallSpec plug = ring("indenter", 0.0, 0.5 * g.indenter_diameter_m, bottom, top, spec.material);
  plug.bonded = spec.bond_to_indenter;
  plug.motion.initial_mps = Vec3(0.0, 0.0, -spec.indenter_velocity_mps);
  indenter = world.addWall(plug);
  bonds_formed = addKeelAndBonds(world, spec, keel.blocks, keel.slabs);
  return world;
}
}  // namespace

double meanKeelBlockVolumeM3(const PunchSpec& spec)
{
  const PunchGeometry& g = spec.geometry;
  return spec.slab_blocks ? meanSlabVolumeM3(*spec.slab_blocks)
                          : meanUniformSphereVolumeM3(g.block_radius_min_m, g.block_radius_max_m);
}

std::size_t Keel::sphereCount() const
{
  std::size_t count = blocks.size();
  for (const ClumpSpec& slab : slabs)
    count += slab.members.size();
  return count;
}

WorldSettings keelWorldSettings(const PunchSpec& spec, const std::vector<ParticleSpec>& blocks,
                                const std::vector<ClumpSpec>& slabs)
{
  WorldSettings settings;
  settings.particle_material = spec.material;
  settings.water = spec.water;
  settings.skin_m = spec.skin_m;
  settings.resort_gap_factor = spec.resort_gap_factor;
  settings.threads = spec.threads;
  settings.work_chunks = spec.work_chunks;
  settings.time_step_s = recommendedTimeStepS(blocks, spec.material, spec.time_step_fraction);
  if (!slabs.empty())  // the Rayleigh step of the smallest member
  {
    const double members_s = spec.time_step_fraction * rayleighTimeStepS(smallestMemberRadiusM(slabs), spec.material);
    settings.time_step_s = blocks.empty() ? members_s : std::min(settings.time_step_s, members_s);
  }
  return settings;
}

std::size_t addKeelAndBonds(World& world, const PunchSpec& spec, const std::vector<ParticleSpec>& blocks,
                            const std::vector<ClumpSpec>& slabs)
{
  for (const ParticleSpec& p : orderedInSlabs(blocks))
    world.addParticle(p);
  for (const ClumpSpec& slab : slabs)
    world.addClump(slab);  // the World orders the members in slabs with the rest
  if (!spec.form_bonds)
    return 0;
  const std::size_t formed = world.formBonds(spec.bond, spec.bond_gap_m);
  world.setTimeStepS(std::min(world.timeStepS(), spec.time_step_bond_fraction * world.bondStableTimeStepS()));
  return formed;
}

double keelDomainAreaM2(const PunchGeometry& geometry)
{
  if (geometry.domain_box)
    return geometry.domain_box->length_m * geometry.domain_box->width_m;
  return kPi * geometry.domain_radius_m * geometry.domain_radius_m;
}

double layerFreeboardM(const PunchSpec& spec)
{
  return spec.water.level_m +
         spec.geometry.layer_thickness_m * (1.0 - spec.material.density_kgpm3 / spec.water.density_kgpm3);
}

double layerUndersideZM(const PunchSpec& spec)
{
  return layerFreeboardM(spec) - spec.geometry.layer_thickness_m;
}

int keelBlockCount(const PunchSpec& spec, double porosity)
{
  const PunchGeometry& g = spec.geometry;
  const double volume = keelDomainAreaM2(g) * g.keel_thickness_m;
  return std::max(1, static_cast<int>(std::lround((1.0 - porosity) * volume / meanKeelBlockVolumeM3(spec))));
}

int keelBlockCount(const PunchSpec& spec)
{
  return keelBlockCount(spec, spec.porosity_guess);
}

std::string checkKeelBlocks(const PunchSpec& spec, const std::vector<ParticleSpec>& blocks)
{
  if (blocks.empty())
    return "holds no blocks";
  const PunchGeometry& g = spec.geometry;
  const double tolerance = 1e-6;
  std::vector<int> ids;
  for (const ParticleSpec& p : blocks)
  {
    ids.push_back(p.id);
    if (p.radius_m < g.block_radius_min_m - tolerance || p.radius_m > g.block_radius_max_m + tolerance)
      return "block " + std::to_string(p.id) + " has a radius outside geometry.keel [radius_min_m, radius_max_m]";
    const double slack = 0.1 * p.radius_m, x = p.position_m.x(), y = p.position_m.y();
    const bool outside =
        g.domain_box ? std::abs(x) + p.radius_m > 0.5 * g.domain_box->length_m + slack ||
                           std::abs(y) + p.radius_m > 0.5 * g.domain_box->width_m + slack
                     : std::hypot(x, y) + p.radius_m > g.domain_radius_m + slack;
    if (outside || p.position_m.z() + p.radius_m > layerUndersideZM(spec) + slack)
      return "block " + std::to_string(p.id) + " lies outside the domain or above the layer's underside";
  }
  std::sort(ids.begin(), ids.end());
  if (std::adjacent_find(ids.begin(), ids.end()) != ids.end())
    return "holds duplicate block ids";
  return "";
}

Keel describeKeel(const PunchSpec& spec, std::vector<ParticleSpec> blocks, std::vector<ClumpSpec> slabs)
{
  Keel keel;
  keel.blocks = std::move(blocks);
  keel.slabs = std::move(slabs);
  const double underside = layerUndersideZM(spec);
  double solid = 0.0;
  std::vector<double> bottoms;
  for (const ParticleSpec& p : keel.blocks)
  {
    bottoms.push_back(p.position_m.z() - p.radius_m);
    solid += sphereVolumeM3(p.radius_m);
  }
  // A slab's bottom is its lowest member's; its volume the union's.
  for (ClumpSpec& slab : keel.slabs)
  {
    if (!slab.mass)
      slab.mass = clumpMassProperties(slab, spec.material.density_kgpm3);
    const std::vector<Vec3> centres = clumpMemberCentresM(slab);
    double bottom = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < centres.size(); ++k)
      bottom = std::min(bottom, centres[k].z() - slab.members[k].radius_m);
    bottoms.push_back(bottom);
    solid += slab.mass->volume_m3;
  }
  // The deepest 2 % of the blocks are left out: a few stragglers do not make a keel deeper.
  double lowest = underside;
  if (!bottoms.empty())
  {
    const std::size_t k = bottoms.size() / 50;
    std::nth_element(bottoms.begin(), bottoms.begin() + static_cast<long>(k), bottoms.end());
    lowest = std::min(underside, bottoms[k]);
  }
  keel.thickness_m = underside - lowest;
  keel.porosity = keel.thickness_m > 0.0 ? 1.0 - solid / (keelDomainAreaM2(spec.geometry) * keel.thickness_m) : 0.0;
  return keel;
}

namespace
{
Keel packKeelOnce(const PunchSpec& spec, int count, const PackingProgress& progress)
{
  BuoyantPackingSpec packing;
  packing.count = count;
  packing.radius_min_m = spec.geometry.block_radius_min_m;
  packing.radius_max_m = spec.geometry.block_radius_max_m;
  packing.slabs = spec.slab_blocks;
  packing.seed = spec.seed;
  packing.domain_radius_m = spec.geometry.domain_radius_m;
  packing.box = spec.geometry.domain_box;
  packing.lid_z_m = layerUndersideZM(spec);  // the layer with the plug in place: a flat underside
  packing.material = spec.material;
  packing.water = spec.water;
  packing.drag_coefficient = spec.packing_drag_coefficient;
  packing.friction = spec.packing_friction;
  packing.max_time_s = spec.packing_max_time_s;
  packing.threads = spec.threads;
  packing.work_chunks = spec.work_chunks;
  packing.progress = progress;
  const BuoyantPacking packed = packUnderLid(packing);
  Keel keel = describeKeel(spec, packed.particles, packed.clumps);
  keel.pack_sim_time_s = packed.sim_time_s;
  keel.settled = packed.settled;
  return keel;
}
}  // namespace

Keel packKeel(const PunchSpec& spec, const PackingProgress& progress)
{
  Keel keel = packKeelOnce(spec, keelBlockCount(spec), progress);
  const double target = spec.geometry.keel_thickness_m;
  if (std::abs(keel.thickness_m - target) <= 0.05 * target || keel.porosity <= 0.0 || keel.porosity >= 1.0)
    return keel;
  const double first_time = keel.pack_sim_time_s;
  PackingProgress second;
  if (progress)
    second = [&progress, first_time](double t) { return progress(first_time + t); };
  keel = packKeelOnce(spec, keelBlockCount(spec, keel.porosity), second);
  keel.pack_sim_time_s += first_time;
  return keel;
}

const char* failureModeName(FailureMode mode)
{
  switch (mode)
  {
    case FailureMode::Continuous:
      return "continuous";
    case FailureMode::Critical:
      return "critical";
    case FailureMode::Minimal:
      return "minimal";
  }
  return "unknown";
}

FailureMode classifyFailure(const std::vector<DrivenSample>& history, std::size_t bonds_formed, const FailureRule& rule)
{
  if (bonds_formed == 0 || history.empty())
    return FailureMode::Continuous;
  std::size_t peak = 0;
  for (std::size_t k = 0; k < history.size(); ++k)
    if (history[k].force_n > history[peak].force_n)
      peak = k;
  const double f_peak = history[peak].force_n;
  const double window = std::max(0.02, rule.drop_window_fraction * history.back().displacement_m);
  // A burst: within the window after the peak, at least burst_fraction of the bonds break, and at
  // least burst_rate_factor times as many as the run's mean breaking rate would give.
  const double mean_rate = history.back().displacement_m > 0.0
                               ? static_cast<double>(history.back().bonds.broken) / history.back().displacement_m
                               : 0.0;
  for (std::size_t k = peak + 1; k < history.size() && f_peak > 0.0; ++k)
  {
    const double span = history[k].displacement_m - history[peak].displacement_m;
    if (span > window)
      break;
    const double drop = (f_peak - history[k].force_n) / f_peak;
    const double broken = static_cast<double>(history[k].bonds.broken - history[peak].bonds.broken);
    const bool burst = broken >= rule.burst_fraction * static_cast<double>(bonds_formed) &&
                       broken >= rule.burst_rate_factor * mean_rate * window;
    if (drop >= rule.drop_fraction && burst)
      return FailureMode::Critical;
  }
  const double broken = static_cast<double>(history.back().bonds.broken) / static_cast<double>(bonds_formed);
  return broken < rule.minimal_broken_fraction ? FailureMode::Minimal : FailureMode::Continuous;
}

DrivenRun makePunchRun(const PunchSpec& spec, const Keel& keel)
{
  DrivenBody body;
  World world = buildPunchWorld(spec, keel, body.wall, body.bonds_formed);
  body.axis = DriveAxis{ 2, -1.0 };  // down
  DrivenRunSpec run;
  run.drive = spec.drive;
  run.velocity_mps = spec.indenter_velocity_mps;
  run.travel_m = spec.final_displacement_m;
  run.output_interval_s = spec.output_interval_s;
  return DrivenRun(std::move(world), body, run);
}
}  // namespace ice_ridge_dem
