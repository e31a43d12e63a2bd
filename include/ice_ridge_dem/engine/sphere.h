#pragma once

#include <cmath>

namespace ice_ridge_dem
{
/// pi, once for the engine, its configs and tools (M_PI is POSIX, not C++17).
inline constexpr double kPi = 3.14159265358979323846;

/// Volume of a sphere of radius r, m^3.
inline double sphereVolumeM3(double radius_m)
{
  return 4.0 / 3.0 * kPi * radius_m * radius_m * radius_m;
}

/// Mass of an ice sphere of radius r at `density`, kg (in this order of operations: a particle's
/// mass, so every result, depends on its last bit).
inline double sphereMassKg(double radius_m, double density_kgpm3)
{
  return density_kgpm3 * 4.0 / 3.0 * kPi * radius_m * radius_m * radius_m;
}

/// Mean volume of a sphere whose radius is uniform in [a, b], m^3:
/// (1 / (b - a)) int_a^b 4/3 pi r^3 dr = 4/3 pi (b^4 - a^4) / (4 (b - a)); a sphere of radius a
/// when b <= a. (The keel's block count, docs/model.md section 4: N = (1 - n) V / V_mean.)
inline double meanUniformSphereVolumeM3(double a_m, double b_m)
{
  if (b_m <= a_m)
    return sphereVolumeM3(a_m);
  return 4.0 / 3.0 * kPi * (std::pow(b_m, 4) - std::pow(a_m, 4)) / (4.0 * (b_m - a_m));
}
}  // namespace ice_ridge_dem
