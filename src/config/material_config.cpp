#include "ice_ridge_dem/config/material_config.h"

#include "ice_ridge_dem/config/limits.h"

namespace ice_ridge_dem
{
Material readMaterial(const YamlMap& map, const Material& base, bool rigid_allowed)
{
  Material m;
  m.density_kgpm3 = map.number("density_kgpm3", Range{ 0.0, 1e5, true, false, false }, base.density_kgpm3);
  Range modulus{ 0.0, limits::kMaxYoungsModulusPa, true, false, false };
  modulus.allow_infinity = rigid_allowed;
  m.youngs_modulus_pa = map.number("youngs_modulus_pa", modulus, base.youngs_modulus_pa);
  m.poisson_ratio = map.number("poisson_ratio", Range{ 0.0, 0.5, false, true, false }, base.poisson_ratio);
  m.restitution = map.number("restitution", Range{ 0.0, 1.0, true, false, false }, base.restitution);
  m.friction = map.number("friction", Range::closed(0.0, 10.0), base.friction);
  m.rolling_friction = map.number("rolling_friction", Range::closed(0.0, 1.0), base.rolling_friction);
  map.finish();
  return m;
}

Water readWater(const YamlMap& map)
{
  Water w;
  w.level_m = map.number("level_m", Range::closed(-limits::kMaxCoordinateM, limits::kMaxCoordinateM), w.level_m);
  w.density_kgpm3 = map.number("density_kgpm3", Range{ 0.0, 1e5, true, false, false }, w.density_kgpm3);
  w.drag_coefficient = map.number("drag_coefficient", Range::closed(0.0, 100.0), w.drag_coefficient);
  map.finish();
  return w;
}
BondRanges BondRanges::paper()
{
  BondRanges r;
  r.normal_stiffness_npm3 = Range::closed(1e3, 1e9);
  r.strength_pa = Range::closed(1e3, 1e9);
  r.disk_scale = Range::closed(0.1, 1.0);
  r.dissipation_distance_m = Range::closed(kMinDissipationDistanceM, 1e-3);
  return r;
}

BondParams readBondParams(const YamlMap& map, const BondParams& base, const BondRanges& ranges)
{
  BondParams b;
  b.normal_stiffness_npm3 =
      map.number("normal_stiffness_npm3", ranges.normal_stiffness_npm3, base.normal_stiffness_npm3);
  b.shear_factor = map.number("shear_factor", ranges.shear_factor, base.shear_factor);
  b.strength_pa = map.number("strength_pa", ranges.strength_pa, base.strength_pa);
  b.geometry_strength_factor = map.number("geometry_strength_factor", Range::positive(), base.geometry_strength_factor);
  b.disk_scale = map.number("disk_scale", ranges.disk_scale, base.disk_scale);
  b.dissipation_distance_m =
      map.number("dissipation_distance_m", ranges.dissipation_distance_m, base.dissipation_distance_m);
  b.compression_counts = map.boolean("compression_counts", base.compression_counts);
  return b;
}
}  // namespace ice_ridge_dem
