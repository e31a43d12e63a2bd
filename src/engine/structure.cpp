#include "ice_ridge_dem/engine/structure.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ice_ridge_dem/engine/packing.h"

namespace ice_ridge_dem
{
namespace
{
World buildStructureWorld(const StructureSpec& spec, const Keel& keel, std::size_t& structure,
                          std::size_t& bonds_formed, std::size_t& blocks_removed)
{
  const PunchSpec& k = spec.keel;
  if (!k.geometry.domain_box)
    throw std::invalid_argument("StructureRun: the keel's geometry has no domain_box");
  const std::vector<ParticleSpec> blocks = blocksClearOfStructure(spec, keel.blocks);
  const std::vector<ClumpSpec> slabs = slabsClearOfStructure(spec, keel.slabs);
  blocks_removed = keel.blockCount() - blocks.size() - slabs.size();
  World world(keelWorldSettings(k, blocks, slabs));

  for (WallSpec side : domainSideWalls(k.geometry.domain_radius_m, k.geometry.domain_box, k.material))
  {
    side.bonded = k.bond_to_wall;
    world.addWall(side);
  }
  // The layer spans the domain: its underside, a plane facing down (the structure passes
  // through it; walls do not touch each other).
  WallSpec layer;
  layer.name = "consolidated_layer";
  layer.type = WallType::Plane;
  layer.point_m = Vec3(0.0, 0.0, layerUndersideZM(k));
  layer.axis = -Vec3::UnitZ();
  layer.bonded = k.bond_to_layer;
  layer.material = k.material;
  world.addWall(layer);
  // The structure: a solid vertical cylinder (a ring without a hole) from below the keel to the
  // layer's top.
  WallSpec pile;
  pile.name = "structure";
  pile.type = WallType::Ring;
  pile.point_m = Vec3(spec.start_x_m, 0.0, 0.0);
  pile.axis = Vec3::UnitZ();
  pile.inner_radius_m = 0.0;
  pile.radius_m = 0.5 * spec.diameter_m;
  pile.bottom_m = structureBottomZM(spec);
  pile.top_m = layerFreeboardM(k);
  pile.bonded = spec.bond_to_structure;
  pile.material = k.material;
  pile.motion.initial_mps = Vec3(spec.velocity_mps, 0.0, 0.0);
  structure = world.addWall(pile);
  bonds_formed = addKeelAndBonds(world, k, blocks, slabs);
  return world;
}
}  // namespace

double structureBottomZM(const StructureSpec& spec)
{
  const PunchGeometry& g = spec.keel.geometry;
  return layerUndersideZM(spec.keel) - 2.0 * g.keel_thickness_m - 2.0 * g.block_radius_max_m;
}

std::vector<ParticleSpec> blocksClearOfStructure(const StructureSpec& spec, const std::vector<ParticleSpec>& blocks)
{
  std::vector<ParticleSpec> clear;
  const double radius = 0.5 * spec.diameter_m;
  for (const ParticleSpec& p : blocks)
    if (std::hypot(p.position_m.x() - spec.start_x_m, p.position_m.y()) >= radius + p.radius_m)
      clear.push_back(p);
  return clear;
}

std::vector<ClumpSpec> slabsClearOfStructure(const StructureSpec& spec, const std::vector<ClumpSpec>& slabs)
{
  std::vector<ClumpSpec> clear;
  const double radius = 0.5 * spec.diameter_m;
  for (const ClumpSpec& slab : slabs)
  {
    const std::vector<Vec3> centres = clumpMemberCentresM(slab);
    bool overlaps = false;
    for (std::size_t m = 0; m < centres.size() && !overlaps; ++m)
      overlaps = std::hypot(centres[m].x() - spec.start_x_m, centres[m].y()) < radius + slab.members[m].radius_m;
    if (!overlaps)
      clear.push_back(slab);
  }
  return clear;
}

DrivenRun makeStructureRun(const StructureSpec& spec, const Keel& keel)
{
  DrivenBody body;
  World world = buildStructureWorld(spec, keel, body.wall, body.bonds_formed, body.blocks_removed);
  body.axis = DriveAxis{ 0, 1.0 };  // along +x
  DrivenRunSpec run;
  run.drive = spec.keel.drive;
  run.velocity_mps = spec.velocity_mps;
  run.travel_m = spec.travel_m;
  run.output_interval_s = spec.keel.output_interval_s;
  run.steady_from_m = spec.steady_from_m;
  return DrivenRun(std::move(world), body, run);
}
}  // namespace ice_ridge_dem
