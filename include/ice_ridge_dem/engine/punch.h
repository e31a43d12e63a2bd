#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ice_ridge_dem/engine/bond_law.h"
#include "ice_ridge_dem/engine/body_forces.h"
#include "ice_ridge_dem/engine/drive.h"
#include "ice_ridge_dem/engine/driven_run.h"
#include "ice_ridge_dem/engine/material.h"
#include "ice_ridge_dem/engine/packing.h"
#include "ice_ridge_dem/engine/particles.h"
#include "ice_ridge_dem/engine/world.h"

namespace ice_ridge_dem
{
/// The punch-through test of docs/model.md section 4 (paper Table 1 defaults).
struct PunchGeometry
{
  double domain_radius_m = 10.0;
  /// A rectangular domain instead of the cylinder of domain_radius_m: the keel of the structure
  /// scenario (structure.h), packed by the same generator. The punch itself runs in the cylinder.
  std::optional<PlanBox> domain_box;
  double keel_thickness_m = 4.6;        ///< target effective keel thickness below the layer
  double block_radius_min_m = 0.2275;
  double block_radius_max_m = 0.4725;
  double layer_thickness_m = 0.85;      ///< consolidated layer, floating at its freeboard
  double indenter_diameter_m = 3.0;     ///< the cut plug filling the layer's central hole
};

struct PunchSpec
{
  Material material;
  Water water;                          ///< drag during the punch: water.drag_coefficient
  PunchGeometry geometry;
  double porosity_guess = 0.4;          ///< sets the block count from the target thickness
  double packing_drag_coefficient = 1.0;
  double packing_friction = 0.0;        ///< friction while packing; 0 packs densely (field keels: 0.3-0.4)
  double packing_max_time_s = 60.0;
  /// Slab blocks (rigid clumps, slab_blocks.h) instead of spheres of the keel's radius range.
  std::optional<SlabShape> slab_blocks;
  bool form_bonds = true;
  double bond_gap_m = 0.005;
  BondParams bond;
  bool bond_to_layer = true, bond_to_indenter = true, bond_to_wall = true;
  double time_step_fraction = 0.7;      ///< of the Rayleigh step of the smallest block (docs/time_step_study.md)
  double time_step_bond_fraction = 0.6; ///< of the bonded stability bound (docs/time_step_study.md)
  double indenter_velocity_mps = 0.03;  ///< downward
  double final_displacement_m = 1.0;
  /// How the driven body moves (the indenter here, the structure in a structure run): the
  /// schedule of the velocity and travel above (the default), commands, or a compliant body.
  DriveSettings drive;
  std::uint64_t seed = 1;
  double output_interval_s = 0.05;      ///< force history sampling
  int threads = 2;
  int work_chunks = 16;  ///< chunks of the step (WorldSettings::work_chunks): part of the run, not of the machine
  double skin_m = 0.05;
  double resort_gap_factor = kDefaultResortGapFactor;  ///< WorldSettings::resort_gap_factor: when the step sorts its particles again
};

/// Freeboard of a floating slab: t (1 - rho_i / rho_w), m.
double layerFreeboardM(const PunchSpec& spec);
/// z of the layer's underside (the keel packs up against it), m.
double layerUndersideZM(const PunchSpec& spec);
/// Plan area of the keel's domain: pi R^2, or the box's length x width, m^2.
double keelDomainAreaM2(const PunchGeometry& geometry);
/// Blocks needed for the target thickness at the guessed porosity.
int keelBlockCount(const PunchSpec& spec);
int keelBlockCount(const PunchSpec& spec, double porosity);

/// A packed keel: the blocks at rest under the layer, and what they achieved.
struct Keel
{
  std::vector<ParticleSpec> blocks;   ///< sphere blocks (none in a keel of slabs)
  std::vector<ClumpSpec> slabs;       ///< slab blocks, with their mass properties
  std::size_t blockCount() const { return blocks.size() + slabs.size(); }
  std::size_t sphereCount() const;    ///< the spheres, slab members included
  double thickness_m = 0.0;  ///< from the layer's underside to the block bottoms (the deepest 2 % left out)
  double porosity = 0.0;     ///< 1 - block volume / (pi R^2 thickness)
  double pack_sim_time_s = 0.0;
  bool settled = false;
};

/// Seeds and packs the keel by buoyancy against the layer (plug in place), from spec.seed; when
/// the thickness misses the target by more than 5 %, packs once more with the count corrected.
/// `progress` (optional) sees the packing time over both packings and may cancel (packing.h).
Keel packKeel(const PunchSpec& spec, const PackingProgress& progress = {});
/// Why loaded blocks cannot be the keel of this spec ("" when they can): none, duplicate ids, a
/// radius outside the keel's range, or a block outside the domain or above the layer's underside.
std::string checkKeelBlocks(const PunchSpec& spec, const std::vector<ParticleSpec>& blocks);
/// Thickness and porosity of given blocks (a loaded packing) in the spec's geometry.
Keel describeKeel(const PunchSpec& spec, std::vector<ParticleSpec> blocks, std::vector<ClumpSpec> slabs = {});
/// The mean volume of the spec's blocks, spheres or slabs, m^3.
double meanKeelBlockVolumeM3(const PunchSpec& spec);

/// The settings of a World that runs a scenario on a keel: the spec's material, water, skin,
/// threads and chunks, and time_step_fraction of the Rayleigh step of the smallest block.
WorldSettings keelWorldSettings(const PunchSpec& spec, const std::vector<ParticleSpec>& blocks,
                                const std::vector<ClumpSpec>& slabs = {});
/// Adds the blocks to `world` in slabs along x (orderedInSlabs: the step's chunks are slabs of the keel),
/// forms the freeze bonds when spec.form_bonds (to the walls marked bonded too) and bounds the
/// time step by them (time_step_bond_fraction); returns the number of bonds formed.
std::size_t addKeelAndBonds(World& world, const PunchSpec& spec, const std::vector<ParticleSpec>& blocks,
                            const std::vector<ClumpSpec>& slabs = {});

enum class FailureMode
{
  Continuous,  ///< bonds break steadily; the force stays near the cohesionless level
  Critical,    ///< the force rises until many bonds break at once: a sudden drop
  Minimal,     ///< few bonds break; the force rises quasi-linearly
};
const char* failureModeName(FailureMode mode);

/// Thresholds of the failure-mode rule (see classifyFailure).
struct FailureRule
{
  double drop_fraction = 0.3;        ///< a sudden drop loses at least this share of the peak ...
  double drop_window_fraction = 0.05;  ///< ... within this share of the final displacement (at least 2 cm)
  double burst_fraction = 0.03;      ///< ... while at least this share of the bonds break,
  double burst_rate_factor = 3.0;    ///< ... at least this many times the run's mean breaking rate
  double minimal_broken_fraction = 0.1;  ///< fewer broken bonds than this share: minimal breakage
};

/// Classifies a punch history (paper Figure 3): critical when, after the peak, the force falls by
/// drop_fraction of the peak within the drop window while a burst of bonds breaks (a share of all
/// bonds, and a multiple of the run's mean breaking rate over the window); otherwise
/// minimal when fewer than minimal_broken_fraction of the bonds broke; otherwise continuous.
/// A run without bonds is continuous (the cohesionless level).
FailureMode classifyFailure(const std::vector<DrivenSample>& history, std::size_t bonds_formed,
                            const FailureRule& rule = FailureRule());

/// The punch run on a packed keel: the world with the layer, the indenter and the domain wall,
/// bonds formed; its driven body is the indenter, travelling down (its samples' displacement is
/// the indenter's, downward positive, and their force the vertical resultant of the blocks'
/// contact and bond loads on it, up positive), by spec.drive: the schedule of
/// run.indenter_velocity_mps to run.final_displacement_m by default.
DrivenRun makePunchRun(const PunchSpec& spec, const Keel& keel);
}  // namespace ice_ridge_dem
