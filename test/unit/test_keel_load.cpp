// The design-code keel load (keel_load.h) against values worked out by hand.
#include <cmath>

#include <gtest/gtest.h>

#include "ice_ridge_dem/engine/keel_load.h"
#include "ice_ridge_dem/engine/sphere.h"

namespace ice_ridge_dem
{
namespace
{

/// tan phi = 3/4 gives tan(phi/2) = 1/3 and mu = tan(45 deg + phi/2) = (1 + 1/3)/(1 - 1/3) = 2.
KeelLoadInputs roundNumbers()
{
  KeelLoadInputs in;
  in.keel_thickness_m = 6.0;
  in.width_m = 3.0;
  in.cohesion_pa = 1000.0;
  in.friction_angle_deg = std::atan(0.75) * 180.0 / kPi;
  in.porosity = 0.5;
  in.water_density_kgpm3 = 1020.0;
  in.ice_density_kgpm3 = 920.0;
  in.gravity_mps2 = 10.0;  // gamma_e = (1 - 0.5)(1020 - 920) 10 = 500 N/m^3
  return in;
}

TEST(KeelLoad, DolgopolovMatchesAHandComputedValue)
{
  // F = mu h w (h mu gamma_e / 2 + 2 c)(1 + h / (6 w))
  //   = 2 * 6 * 3 * (6 * 2 * 500 / 2 + 2 * 1000) * (1 + 6 / 18) = 36 * 5000 * 4/3 = 240 000 N.
  const KeelLoad load = dolgopolovKeelLoad(roundNumbers());
  EXPECT_NEAR(load.passive_factor, 2.0, 1e-12);
  EXPECT_NEAR(load.effective_buoyancy_npm3, 500.0, 1e-9);
  EXPECT_NEAR(load.load_n, 240000.0, 1e-6);
}

TEST(KeelLoad, TheTermsAreRankinesPassivePressureWithCohesion)
{
  // Without cohesion the load is K_p gamma_e h^2 / 2 (K_p = mu^2) over the width, times the
  // spread factor; with cohesion alone, 2 c sqrt(K_p) h.
  KeelLoadInputs in = roundNumbers();
  in.cohesion_pa = 0.0;
  EXPECT_NEAR(dolgopolovKeelLoad(in).load_n, 4.0 * 500.0 * 36.0 / 2.0 * 3.0 * (4.0 / 3.0), 1e-6);
  in = roundNumbers();
  in.porosity = 1.0;  // gamma_e = 0
  EXPECT_NEAR(dolgopolovKeelLoad(in).load_n, 2.0 * 1000.0 * 2.0 * 6.0 * 3.0 * (4.0 / 3.0), 1e-6);
  // phi = 0: mu = 1, the cohesive undrained case.
  in = roundNumbers();
  in.friction_angle_deg = 0.0;
  EXPECT_NEAR(dolgopolovKeelLoad(in).passive_factor, 1.0, 1e-15);
}

TEST(KeelLoad, ThePapersKeelAgainstA3mStructure)
{
  // phi = atan(0.5): t = tan(phi/2) = sqrt(5) - 2, so mu = (1 + t)/(1 - t) = (1 + sqrt 5)/2, the golden ratio.
  KeelLoadInputs in;
  in.keel_thickness_m = 4.6;
  in.width_m = 3.0;
  in.cohesion_pa = 17900.0;
  in.friction_angle_deg = std::atan(0.5) * 180.0 / kPi;
  in.porosity = 0.415;
  const KeelLoad load = dolgopolovKeelLoad(in);
  const double mu = 0.5 * (1.0 + std::sqrt(5.0)), gamma = 0.585 * 108.0 * 9.81;
  EXPECT_NEAR(load.passive_factor, mu, 1e-12);
  EXPECT_NEAR(load.load_n, mu * 4.6 * 3.0 * (4.6 * mu * gamma / 2.0 + 2.0 * 17900.0) * (1.0 + 4.6 / 18.0), 1e-6);
  EXPECT_NEAR(load.load_n, 1.0683e6, 0.0001e6);  // by hand: 22.329 m^2 x 38 106.6 Pa x 1.2556
}

TEST(KeelLoad, NoKeelOrNoStructureMeansNoLoad)
{
  KeelLoadInputs in = roundNumbers();
  in.width_m = 0.0;
  EXPECT_EQ(dolgopolovKeelLoad(in).load_n, 0.0);
  in = roundNumbers();
  in.keel_thickness_m = 0.0;
  EXPECT_EQ(dolgopolovKeelLoad(in).load_n, 0.0);
}
}  // namespace
}  // namespace ice_ridge_dem
