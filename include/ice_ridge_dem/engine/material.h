#pragma once

namespace ice_ridge_dem
{
/// Bulk and interaction properties of a material (paper, Table 1 defaults: sea ice).
/// A wall may set youngs_modulus_pa to infinity to be perfectly rigid.
struct Material
{
  double density_kgpm3 = 920.0;
  double youngs_modulus_pa = 2.7e9;
  double poisson_ratio = 0.35;
  double restitution = 0.8;       ///< coefficient of restitution e, in (0, 1]
  double friction = 0.5;          ///< static (Coulomb) friction coefficient mu_s
  double rolling_friction = 0.001;  ///< EDEM type A rolling friction coefficient mu_r
};

/// G = E / (2 (1 + nu)).
double shearModulusPa(const Material& material);
}  // namespace ice_ridge_dem
