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
/// Reads the freeze-bond keys (stiffness, shear factor, strengths, disk scale, dissipation
/// distance, compression switch) against physical sense; `base` gives the defaults.
BondParams readBondParams(const YamlMap& map, const BondParams& base);
}  // namespace ice_ridge_dem
