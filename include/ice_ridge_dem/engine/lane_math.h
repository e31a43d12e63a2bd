#pragma once

#include <cmath>

namespace ice_ridge_dem
{
/// The number type the laws are written in (contact_law.h, bond_law.h, body_forces.h). Each law is
/// one template over `Real`: the scalar path (walls, clumps, tests, the closed-form checks)
/// instantiates it with a double, and so do the SIMD loops (the pair kernels of
/// pair_bond_kernel.cpp, the body-load pass of step_integration.cpp), whose `omp simd` loops run
/// it on lanes of doubles. Branches are written as select(mask, a, b), so that the loops vectorise; a
/// lane type with select, sqrt and abs of its own (e.g. std::experimental::simd) fits the same
/// templates.
inline double select(bool mask, double if_true, double if_false)
{
  return mask ? if_true : if_false;
}

/// Components of a three-vector of `Real`s.
template <typename Real>
struct Vec3Of
{
  Real x, y, z;
};

template <typename Real>
inline Real dot(Vec3Of<Real> a, Vec3Of<Real> b)
{
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

template <typename Real>
inline Vec3Of<Real> cross(Vec3Of<Real> a, Vec3Of<Real> b)
{
  return { a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x };
}
}  // namespace ice_ridge_dem
