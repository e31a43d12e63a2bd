#pragma once

namespace ice_ridge_dem
{
/// Energy bookkeeping for diagnostics. Stored terms describe the current state; dissipated and
/// input terms accumulate from the start. For a closed system balanceJ() stays constant.
struct EnergyReport
{
  double kinetic_j = 0.0;            ///< translational plus rotational, dynamic particles
  double potential_j = 0.0;          ///< gravity, buoyancy and constant external forces
  double elastic_j = 0.0;            ///< Hertz normal and Mindlin tangential springs
  double bond_elastic_j = 0.0;       ///< stored in freeze bonds (secant, with damage)
  double bond_dissipated_j = 0.0;    ///< released by bond damage and failure
  double damping_dissipated_j = 0.0; ///< viscous contact damping
  double friction_dissipated_j = 0.0;  ///< Coulomb sliding
  double rolling_dissipated_j = 0.0;   ///< rolling friction
  double drag_dissipated_j = 0.0;      ///< water drag
  double boundary_work_j = 0.0;        ///< work done on the particles by moving walls and kinematic bodies

  /// Stored plus dissipated minus work put in.
  double balanceJ() const
  {
    return kinetic_j + potential_j + elastic_j + bond_elastic_j + bond_dissipated_j + damping_dissipated_j +
           friction_dissipated_j +
           rolling_dissipated_j + drag_dissipated_j - boundary_work_j;
  }
};
}  // namespace ice_ridge_dem
