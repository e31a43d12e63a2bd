#pragma once

#include "ice_ridge_dem/engine/sphere.h"

namespace ice_ridge_dem
{
/// The classical reading of a punch test as plug shear: the mean shear stress on the lateral
/// surface of the plug the indenter pushes out, tau = F_peak / (pi D h_k), Pa, with the indenter
/// diameter D and the keel thickness h_k. The sweep and the punch pass the keel's achieved
/// thickness (summary.json's keel_thickness_m): the plug's sheared height is that of the keel as
/// packed, as a field test measures the keel it punches, not the target of the config.
inline double plugShearStressPa(double peak_force_n, double indenter_diameter_m, double keel_thickness_m)
{
  return peak_force_n / (kPi * indenter_diameter_m * keel_thickness_m);
}
}  // namespace ice_ridge_dem
