#pragma once

#include "ice_ridge_dem/config/yaml_reader.h"
#include "ice_ridge_dem/engine/body_forces.h"
#include "ice_ridge_dem/engine/bond_law.h"
#include "ice_ridge_dem/engine/material.h"

namespace ice_ridge_dem
{
/// Reads a material mapping; absent keys keep the values of `base`. With `rigid_allowed`,
/// youngs_modulus_pa may be .inf (a perfectly rigid wall).
Material readMaterial(const YamlMap& map, const Material& base, bool rigid_allowed);
/// Reads a water mapping (level, density, drag coefficient).
Water readWater(const YamlMap& map);
/// The shortest softening a config may give a bond, m (BondRanges::dissipation_distance_m).
constexpr double kMinDissipationDistanceM = 1e-9;
/// Allowed ranges of the freeze-bond keys.
struct BondRanges
{
  Range normal_stiffness_npm3 = Range::positive();
  /// beta = S_Bt / S_Bn (docs/model.md's shear factor; the paper's 0.5-2, a generous 0-5 here).
  Range shear_factor = Range::closed(0.0, 5.0);
  Range strength_pa = Range::positive();
  /// r_B = BDS min(R_i, R_j): a disk of less than a thousandth of the radius carries next to
  /// nothing before it breaks, and at 1e-300 its area is zero and the bond's stresses NaN.
  Range disk_scale = Range::closed(1e-3, 1.0);
  /// At least a nanometre: a bond softening over less is brittle to within what a separation
  /// resolves (a double at 100 m from the origin carries 1e-14 m), and a denormal such as 5e-324
  /// makes the envelope's slope -strength / distance overflow to -inf.
  Range dissipation_distance_m = { kMinDissipationDistanceM, 1e308, false, false, false };

  /// The paper's ranges (Table 1), for punch runs.
  static BondRanges paper();
};

/// Reads the freeze-bond keys (stiffness, shear factor, strengths, disk scale, dissipation
/// distance, compression switch); the default ranges are physical sense, `base` gives defaults.
BondParams readBondParams(const YamlMap& map, const BondParams& base, const BondRanges& ranges = BondRanges());
}  // namespace ice_ridge_dem
