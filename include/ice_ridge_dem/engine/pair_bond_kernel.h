#pragma once

#include <cstddef>

#include "ice_ridge_dem/engine/contact_law.h"

namespace ice_ridge_dem
{
/// The pair bond loop on SIMD lanes: for a block of bonded pairs, their Hertz-Mindlin contact
/// (hertzMindlinLaw of contact_law.h) and the bond pipeline of bond_law.h up to the cheap stress
/// bound (rotation, increment, bound, transmitted loads at the current damage), instantiated on
/// the lanes: the kernel adds only the pair's kinematics and the combination of the loads.
/// World gathers the inputs into a block, runs the kernel, then finishes each bond in order
/// (the exact stress and damage where the bound asks for it, the scatter to the particles).
/// Plain double columns only, so that the loops vectorise; pairContactKernel does the same for
/// the contacts of unbonded pairs.
constexpr std::size_t kBondBlock = 64;

/// One block's columns: inputs gathered per bond, outputs per bond.
struct alignas(64) PairBondBlock
{
  // Inputs: x_i - x_j, radii, v_i - v_j, angular velocities.
  double dx[kBondBlock], dy[kBondBlock], dz[kBondBlock];
  double radius_i[kBondBlock], radius_j[kBondBlock];
  double dvx[kBondBlock], dvy[kBondBlock], dvz[kBondBlock];
  double wix[kBondBlock], wiy[kBondBlock], wiz[kBondBlock];
  double wjx[kBondBlock], wjy[kBondBlock], wjz[kBondBlock];
  // The pair's contact state, gathered from its candidate (ContactTable) and scattered back: whether
  // it has one this step (1, or 0 without a candidate), R* and m* (formed from the radii and the
  // inverse masses, formPairConstants; a wall's given), the tangential history (in and out) and
  // whether it touches (out, 1 or 0).
  double has_contact[kBondBlock], inv_mass_i[kBondBlock], inv_mass_j[kBondBlock];
  double radius_eff[kBondBlock], mass_eff[kBondBlock];
  double hx[kBondBlock], hy[kBondBlock], hz[kBondBlock], touching[kBondBlock];
  // Outputs of the contact (zero when not touching).
  double contact_normal_force[kBondBlock];  ///< F_N along n
  double ftx[kBondBlock], fty[kBondBlock], ftz[kBondBlock];
  double rolling[kBondBlock];  ///< mu_r F_n, times the lever arm gives the rolling resistance
  double elastic_energy[kBondBlock], damping_power[kBondBlock], friction_power[kBondBlock];
  double arm_i[kBondBlock], arm_j[kBondBlock];
  // Outputs of the bond at its current damage, and whether the exact stress must be evaluated.
  double fbx[kBondBlock], fby[kBondBlock], fbz[kBondBlock];
  double mx[kBondBlock], my[kBondBlock], mz[kBondBlock];
  double needs_exact[kBondBlock];
  // The pair's loads, contact and bond together: the force on i (j gets its negative), the torques
  // on i and j about their centres, and the rolling resistances mu_r F_n times each arm.
  double fx[kBondBlock], fy[kBondBlock], fz[kBondBlock];
  double tix[kBondBlock], tiy[kBondBlock], tiz[kBondBlock];
  double tjx[kBondBlock], tjy[kBondBlock], tjz[kBondBlock];
  double rolling_i[kBondBlock], rolling_j[kBondBlock];
};

/// Contact and bond constants of the kernel.
struct PairBondKernelParams
{
  HertzMindlinParams contact;
  double bond_normal_stiffness_npm3, bond_shear_stiffness_npm3, inverse_shear_factor_sq;
  bool compression_counts;
  double increment_dt_s;  ///< 0 at the t = 0 evaluation
  double bound_margin;    ///< kBondBoundMargin of bond_law.h
};

/// The bond table's columns from the block's first bond on (see BondTable); updated in place.
struct PairBondColumns
{
  double *normal_force, *twist, *shear_x, *shear_y, *shear_z, *bend_x, *bend_y, *bend_z;
  double *frame_x, *frame_y, *frame_z;
  const double* bond_radius;
  const double *max_separation, *damage, *strength;
};

/// A block of touching unbonded pairs for pairContactKernel: the same inputs as PairBondBlock and
/// the contact's inverse masses, R* and m* (formPairConstants) and tangential history (in and
/// out); out, the pair's loads and energy terms.
struct alignas(64) PairContactBlock
{
  double dx[kBondBlock], dy[kBondBlock], dz[kBondBlock];
  double radius_i[kBondBlock], radius_j[kBondBlock];
  double dvx[kBondBlock], dvy[kBondBlock], dvz[kBondBlock];
  double wix[kBondBlock], wiy[kBondBlock], wiz[kBondBlock];
  double wjx[kBondBlock], wjy[kBondBlock], wjz[kBondBlock];
  double inv_mass_i[kBondBlock], inv_mass_j[kBondBlock], radius_eff[kBondBlock], mass_eff[kBondBlock];
  double hx[kBondBlock], hy[kBondBlock], hz[kBondBlock];
  double fx[kBondBlock], fy[kBondBlock], fz[kBondBlock];
  double tix[kBondBlock], tiy[kBondBlock], tiz[kBondBlock];
  double tjx[kBondBlock], tjy[kBondBlock], tjz[kBondBlock];
  double rolling_i[kBondBlock], rolling_j[kBondBlock];
  double elastic_energy[kBondBlock], damping_power[kBondBlock], friction_power[kBondBlock];
};

/// R* and m* of lanes [0, count) of a block of particle pairs, from their radii and inverse masses
/// (contact_law.h's laws, on the lanes): the contact table keeps neither.
template <typename Block>
inline void formPairConstants(Block& block, std::size_t count)
{
#pragma omp simd
  for (std::size_t q = 0; q < count; ++q)
  {
    block.radius_eff[q] = effectiveRadiusM(block.radius_i[q], block.radius_j[q]);
    block.mass_eff[q] = pairMassEffKg(block.inv_mass_i[q], block.inv_mass_j[q]);
  }
}

/// Lane q's pair loads (fx ... rolling_j) from its contact and bond loads and the frame normal n, as
/// the kernel forms them: for a lane whose bond loads changed after the kernel (the exact damage path).
void combinePairLoads(PairBondBlock& block, std::size_t q, double nx, double ny, double nz);

void pairBondKernel(const PairBondKernelParams& params, PairBondBlock& block, const PairBondColumns& bonds,
                    std::size_t count);

/// The Hertz-Mindlin contacts of a block of pairs that all touch (the contact loop's test), as
/// hertzMindlinContact gives them, with the pair's loads F = F_N n + F_t on i and arm F_t x n on
/// each side; the bond constants of `params` unused.
void pairContactKernel(const PairBondKernelParams& params, PairContactBlock& block, std::size_t count);
}  // namespace ice_ridge_dem
