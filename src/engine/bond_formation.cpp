// Freeze-bond formation (the formation instant) and the stability bound bonds set on the step.
#include <algorithm>
#include <cmath>
#include <limits>

#include "ice_ridge_dem/engine/world.h"

namespace ice_ridge_dem
{
namespace
{
/// omega_max^2 of docs/model.md section 2 over the bodies the bonds join: each bond's stiffness
/// k_n + 3.5 k_t goes to the body of each of its (pair) ends, a body being a free sphere or a
/// whole clump (the bonds of all its members load the one rigid body, and a member's
/// inv_mass_per_kg is its clump's), and each body's sum acts on its inverse mass. Free spheres
/// and clumps take this one path: without clumps every body is a sphere.
double bondedOmegaSqMaxPerS2(const BondParams& params, const BondTable& pair_bonds, const BondTable& wall_bonds,
                             const ParticleStore& p)
{
  const std::size_t n = p.size();
  std::size_t bodies = n;
  for (std::size_t i = 0; i < n; ++i)
    bodies = std::max(bodies, p.clump_index[i] >= 0 ? n + static_cast<std::size_t>(p.clump_index[i]) + 1 : 0);
  const auto body = [&](int i) {
    return p.clump_index[i] >= 0 ? n + static_cast<std::size_t>(p.clump_index[i]) : static_cast<std::size_t>(i);
  };
  std::vector<double> stiffness(bodies, 0.0), inv_mass(bodies, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    inv_mass[body(static_cast<int>(i))] = p.inv_mass_per_kg[i];  // a clump's members all carry its own
  const auto add = [&](const BondTable& table, bool pairs) {
    for (std::size_t k = 0; k < table.size(); ++k)
    {
      const double k_sum = bondStabilityStiffnessNpm(params, table.section(k).area_m2);
      stiffness[body(table.i[k])] += k_sum;
      if (pairs)
        stiffness[body(table.j[k])] += k_sum;
    }
  };
  add(pair_bonds, true);
  add(wall_bonds, false);
  double omega_sq_max = 0.0;
  for (std::size_t b = 0; b < bodies; ++b)
    omega_sq_max = std::max(omega_sq_max, bondedOmegaSqPerS2(inv_mass[b], stiffness[b]));
  return omega_sq_max;
}
}  // namespace

std::size_t World::formBonds(const BondParams& params, double gap_m)
{
  orderParticles();
  bond_params_ = params;
  // Bonds formed before go; linkBonds below marks the candidates of the new ones bonded and every
  // other one not (a candidate's contact state stays in its row throughout).
  pair_bonds_ = BondTable();
  wall_bonds_ = BondTable();
  const double tolerance_m = 1e-9;  // pairs placed exactly touching still bond despite round-off
  const ParticleStore& p = particles_;
  NeighborSearch search(gap_m + tolerance_m);
  std::vector<ParticlePair> pairs;
  search.proposePairs(p, pairs, true);
  if (!clumps_.empty())
    removeSameClumpPairs(pairs);  // a clump's members are one rigid body
  pair_bonds_.reserve(pairs.size());  // exactly: the table is most of a bonded world's memory
  for (const ParticlePair& pair : pairs)
  {
    const Vec3 d = p.x_m[pair.first] - p.x_m[pair.second];
    const double r_min = std::min(p.radius_m[pair.first], p.radius_m[pair.second]);
    pair_bonds_.add(pair.first, pair.second, bondSection(params.disk_scale * r_min), params.strength_pa, d.normalized());
  }
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    for (std::size_t w = 0; w < walls_.size(); ++w)
    {
      if (!walls_[w].bonded)
        continue;
      const WallProximity prox = wallProximity(walls_[w], wall_offset_m_[w], p.x_m[i]);
      if (prox.distance_m - p.radius_m[i] <= gap_m + tolerance_m)
        wall_bonds_.add(static_cast<int>(i), static_cast<int>(w), bondSection(params.disk_scale * p.radius_m[i]),
                        params.geometry_strength_factor * params.strength_pa, prox.normal);
    }
  }
  contacts_.linkBonds(pair_bonds_, wall_bonds_);
  balanceChunks(false);  // bonds add work, and may reach partners beyond the skin
  forces_current_ = false;
  return pair_bonds_.size() + wall_bonds_.size();
}

double World::bondStableTimeStepS() const
{
  const double omega_sq_max = bondedOmegaSqMaxPerS2(bond_params_, pair_bonds_, wall_bonds_, particles_);
  return omega_sq_max > 0.0 ? 2.0 / std::sqrt(omega_sq_max) : std::numeric_limits<double>::infinity();
}
}  // namespace ice_ridge_dem
