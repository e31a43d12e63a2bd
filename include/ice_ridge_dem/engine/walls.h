#pragma once

#include <string>
#include <vector>

#include "ice_ridge_dem/engine/material.h"
#include "ice_ridge_dem/engine/vector.h"
#include "ice_ridge_dem/engine/velocity_schedule.h"

namespace ice_ridge_dem
{
enum class WallType
{
  Plane,     ///< infinite plane; particles live on the side `axis` points to
  Cylinder,  ///< infinite circular cylinder about `axis`; particles inside or outside
  Ring,      ///< solid annular cylinder (a slab with a hole, or a disk when inner radius is 0);
             ///< particles outside it
};

/// A rigid wall. It moves rigidly with `motion` (translation only) and reports the resultant
/// force and torque the particles exert on it, so a moving wall is a displacement-driven body.
struct WallSpec
{
  std::string name;
  WallType type = WallType::Plane;
  Vec3 point_m = Vec3::Zero();  ///< a point on the plane, or on the cylinder axis; torque reference
  Vec3 axis = Vec3::UnitZ();    ///< plane normal or cylinder axis (normalised on add)
  double radius_m = 0.0;        ///< cylinder radius, or ring outer radius
  bool inside = true;           ///< cylinder only: particles inside
  double inner_radius_m = 0.0;  ///< ring only: radius of the hole (0: a full disk)
  double bottom_m = 0.0;        ///< ring only: extent along `axis` from `point_m`, bottom < top
  double top_m = 0.0;
  bool bonded = false;          ///< freeze bonds may form to this wall
  Material material;
  VelocitySchedule motion;      ///< prescribed velocity; zero for a fixed wall
};

/// Where a particle centre is relative to a wall surface.
struct WallProximity
{
  double distance_m = 0.0;  ///< signed distance from the centre to the surface, > 0 on the particle side
  Vec3 normal;              ///< unit normal from the wall towards the particle centre
};

/// The radius of the domain the particles live in: the smallest cylinder with particles inside
/// (infinity when no wall is one). A ring such as the consolidated layer reaches beyond it, so
/// pictures of the geometry clip rings to it.
double domainRadiusM(const std::vector<WallSpec>& walls);

/// Proximity of a point to a wall displaced by `offset_m` from its spec position.
WallProximity wallProximity(const WallSpec& wall, const Vec3& offset_m, const Vec3& centre_m);
}  // namespace ice_ridge_dem
