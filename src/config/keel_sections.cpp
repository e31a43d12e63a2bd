#include "ice_ridge_dem/config/keel_sections.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <vector>

#include "ice_ridge_dem/config/command_file.h"
#include "ice_ridge_dem/config/limits.h"
#include "ice_ridge_dem/config/material_config.h"
#include "ice_ridge_dem/config/scene_config.h"
#include "ice_ridge_dem/config/solver_config.h"
#include "ice_ridge_dem/engine/bond_law.h"
#include "ice_ridge_dem/engine/parallel.h"
#include "ice_ridge_dem/engine/sphere.h"

namespace ice_ridge_dem
{
namespace
{
/// Blocks that fill the keel at the guessed porosity, as a real number (keelBlockCount rounds it to
/// an int, which a keel of tiny blocks would overflow).
double keelBlockEstimate(const PunchSpec& spec)
{
  const PunchGeometry& g = spec.geometry;
  return (1.0 - spec.porosity_guess) * keelDomainAreaM2(g) * g.keel_thickness_m / meanKeelBlockVolumeM3(spec);
}

/// Rejects a keel of more spheres than `max_blocks` (a slab keel counts its slabs' members: the
/// cost, and the members' ids, grow with them), saying where the number comes from.
void checkKeelSize(const YamlMap& top, const PunchSpec& spec, long max_blocks)
{
  const double members = spec.slab_blocks ? spec.slab_blocks->membersPerSlab() : 1.0;
  const double blocks = keelBlockEstimate(spec), spheres = blocks * members;
  if (spheres <= static_cast<double>(max_blocks))
    return;
  std::ostringstream what;
  what << "a keel of " << blocks << " blocks (the domain's plan area x keel.thickness_m x (1 - packing.porosity_guess) "
       << "over the mean volume of a block, of keel.radius_min_m to radius_max_m or of packing.slab)";
  if (spec.slab_blocks)
    what << " of " << members << " spheres each, " << spheres << " spheres,";
  what << " is more than packing.max_blocks = " << max_blocks << "; the paper's keel has about 4300 blocks, packed in "
       << "about 30 s on two cores, and the time grows at least in proportion: raise packing.max_blocks (at most "
       << limits::kMaxKeelBlocks << ") to pack it anyway";
  top.fail("geometry.keel", what.str());
}
}  // namespace

std::string yamlReal(double value)
{
  std::string out = shortestNumber(value);
  if (out.find_first_of(".en") == std::string::npos)  // no point, exponent, inf or nan
    out += ".0";
  return out;
}

void readMaterialAndWater(const YamlMap& top, PunchSpec& s)
{
  s.material = readMaterial(top.map("material"), Material(), false);
  if (s.material.youngs_modulus_pa < limits::kMinKeelYoungsModulusPa)
  {
    std::ostringstream what;
    what << s.material.youngs_modulus_pa << " is outside the allowed range [" << limits::kMinKeelYoungsModulusPa
         << ", " << limits::kMaxYoungsModulusPa << "] of a keel (a softer keel goes unstable while it is "
         << "packed: the packing's first stage is 100 times softer still)";
    top.fail("material.youngs_modulus_pa", what.str());
  }
  s.water = readWater(top.map("water"));
  if (!(s.water.density_kgpm3 > s.material.density_kgpm3))
    top.fail("water.density_kgpm3", std::to_string(s.water.density_kgpm3) + " must exceed the ice density " +
                                        std::to_string(s.material.density_kgpm3) + " so that the keel floats up");
}

bool slabBlocksRequested(const YamlMap& top)
{
  // Read before the geometry: a misspelt packing or block_shape would otherwise show as the
  // sphere blocks' radius keys missing, so it is named here.
  if (!top.has("packing"))
  {
    if (const std::string hint = top.misspellingHint("packing"); !hint.empty())
      top.fail("packing", "not found" + hint);
    return false;
  }
  const YamlMap packing = top.map("packing");
  if (!packing.has("block_shape"))
  {
    if (const std::string hint = packing.misspellingHint("block_shape"); !hint.empty())
      packing.fail("block_shape", "not found" + hint);
    return false;
  }
  return packing.choice("block_shape", { "sphere", "slab" }, "sphere") == "slab";
}

void readKeelAndLayer(const YamlMap& geometry, PunchGeometry& g, double max_block_radius_m,
                      const std::string& max_block_radius_from, bool slab_blocks)
{
  const YamlMap keel = geometry.map("keel");
  g.keel_thickness_m = keel.number("thickness_m", Range{ 0.0, 50.0, true, false, false });
  if (slab_blocks)
  {
    // The sizes of slab blocks are packing.slab's (readPackingSection sets the members' radius range).
    for (const char* key : { "radius_min_m", "radius_max_m" })
      if (keel.has(key))
        keel.fail(key, "sphere blocks' radius; with packing.block_shape: slab the blocks' sizes are packing.slab's: "
                       "leave it out");
  }
  else
  {
    g.block_radius_min_m = keel.number("radius_min_m", Range::closed(limits::kMinRadiusM, 10.0));
    // The domain bounds it too: a domain too small even for radius_min_m read as an empty range
    // ([0.2275, 0.125]) naming only the block; it is the domain's to say.
    if (max_block_radius_m < g.block_radius_min_m)
      keel.fail("radius_max_m", "the domain allows blocks of at most " + shortestNumber(max_block_radius_m) + " m (" +
                                    max_block_radius_from + "), less than radius_min_m " +
                                    shortestNumber(g.block_radius_min_m) +
                                    ": make the domain larger or the blocks smaller");
    g.block_radius_max_m =
        keel.number("radius_max_m", Range{ g.block_radius_min_m, max_block_radius_m, false, false, false });
  }
  keel.finish();
  const YamlMap layer = geometry.map("consolidated_layer");
  g.layer_thickness_m = layer.number("thickness_m", Range{ 0.0, 20.0, true, false, false });
  layer.finish();
}

namespace
{
/// packing.slab: the slabs' thickness range, aspect ratios and members (slab_blocks.h). A side
/// of n members with ratio r spaces them (r - 1) t / (n - 1) apart: at most t (r at most n),
/// so that neighbours touch and the slab is one body; width at most length.
SlabShape readSlabShape(const YamlMap& slab, double max_thickness_m)
{
  SlabShape shape;
  shape.thickness_min_m = slab.number("thickness_min_m", Range::closed(0.05, max_thickness_m));
  shape.thickness_max_m = slab.number("thickness_max_m", Range::closed(shape.thickness_min_m, max_thickness_m));
  shape.members_along_length = static_cast<int>(slab.integer("members_along_length", 1, 16));
  shape.members_along_width = static_cast<int>(slab.integer("members_along_width", 1, shape.members_along_length));
  const double length_hi = shape.members_along_length;
  shape.length_ratio_min = slab.number("length_ratio_min", Range::closed(1.0, length_hi));
  shape.length_ratio_max = slab.number("length_ratio_max", Range::closed(shape.length_ratio_min, length_hi));
  const double width_hi = std::min<double>(shape.members_along_width, shape.length_ratio_min);
  shape.width_ratio_min = slab.number("width_ratio_min", Range::closed(1.0, width_hi));
  shape.width_ratio_max = slab.number("width_ratio_max", Range::closed(shape.width_ratio_min, width_hi));
  slab.finish();
  return shape;
}
}  // namespace

void readPackingSection(const YamlMap& top, PunchSpec& s, std::string& packing_file, long& max_blocks)
{
  const YamlMap packing = top.map("packing");
  s.porosity_guess = packing.number("porosity_guess", Range{ 0.05, 0.95, false, false, false }, s.porosity_guess);
  s.packing_drag_coefficient = packing.number("drag_coefficient", Range::closed(0.0, 100.0), s.packing_drag_coefficient);
  s.packing_friction = packing.number("friction", Range::closed(0.0, 10.0), s.packing_friction);
  s.packing_max_time_s = packing.number("max_time_s", Range{ 0.0, 1e4, true, false, false }, s.packing_max_time_s);
  packing_file = packing.text("file", "");
  max_blocks = packing.integer("max_blocks", 1, limits::kMaxKeelBlocks, limits::kDefaultMaxKeelBlocks);
  s.slab_blocks.reset();
  if (packing.choice("block_shape", { "sphere", "slab" }, "sphere") == "slab")
  {
    // A slab at most an eighth of the domain's width thick (a sphere block's radius is at most as
    // much) and half of it long.
    const PunchGeometry& g = s.geometry;
    const double domain_m = g.domain_box ? std::min(g.domain_box->length_m, g.domain_box->width_m) : 2.0 * g.domain_radius_m;
    const YamlMap slab = packing.map("slab");
    s.slab_blocks = readSlabShape(slab, 0.125 * domain_m);
    if (const double length_m = s.slab_blocks->largestLengthM(); length_m > 0.5 * domain_m)
      slab.fail("length_ratio_max", "the longest slab, length_ratio_max x thickness_max_m = " + shortestNumber(length_m) +
                                        " m, must be at most half the domain's width, " +
                                        shortestNumber(0.5 * domain_m) + " m");
    s.geometry.block_radius_min_m = 0.5 * s.slab_blocks->thickness_min_m;  // the members' radius range
    s.geometry.block_radius_max_m = 0.5 * s.slab_blocks->thickness_max_m;
  }
  else if (packing.has("slab"))
    packing.fail("slab", "read only with packing.block_shape: slab");
  packing.finish();
  checkKeelSize(top, s, max_blocks);
}

void readBondSection(const YamlMap& bond, PunchSpec& s)
{
  s.form_bonds = bond.choice("create", { "touching", "none" }, "touching") == "touching";
  s.bond_gap_m = bond.number("gap_m", Range::closed(0.0, 0.5), s.bond_gap_m);
  s.bond = readBondParams(bond, BondParams(), BondRanges::paper());
  s.bond_to_layer = bond.boolean("bond_to_layer", s.bond_to_layer);
  s.bond_to_wall = bond.boolean("bond_to_wall", s.bond_to_wall);
}

void readRunSection(const YamlMap& run, PunchSpec& s)
{
  const Range fraction = Range::closed(limits::kMinTimeStepFraction, 1.0);
  s.time_step_fraction = run.number("time_step_fraction", fraction, s.time_step_fraction);
  s.time_step_bond_fraction = run.number("time_step_bond_fraction", fraction, s.time_step_bond_fraction);
  s.seed = static_cast<std::uint64_t>(run.integer("seed", 0, 2147483647L));
  s.output_interval_s = run.number("output_interval_s", Range{ 0.0, 10.0, true, false, false });
  s.threads = static_cast<int>(run.integer("threads", 1, kMaxThreads, s.threads));
  s.work_chunks = static_cast<int>(run.integer("work_chunks", 1, kMaxWorkChunks, s.work_chunks));
  s.skin_m = run.number("skin_m", Range{ 0.0, 1.0, true, false, false }, s.skin_m);
  s.resort_gap_factor = readResortGapFactor(run, s.resort_gap_factor);
}

// The step is known only once the keel is packed and bonded; it is at most run.time_step_fraction
// of the Rayleigh step of the largest block, and with bonds at most run.time_step_bond_fraction of
// the bonds' stability bound 2/omega_max (World::bondStableTimeStepS) of the loosest bonded block:
// the heaviest block with one bond of the smallest disk, omega^2 = 2 (S_Bn + 3.5 beta S_Bn) pi
// (BDS radius_min_m)^2 / m.
double largestKeelTimeStepS(const PunchSpec& s)
{
  ParticleSpec largest;
  largest.radius_m = s.geometry.block_radius_max_m;
  return recommendedTimeStepS({ largest }, s.material, s.time_step_fraction);
}

void checkKeelRunLength(const YamlMap& top, const PunchSpec& s, const std::string& key, double run_time_s,
                        const std::string& length_from)
{
  const PunchGeometry& g = s.geometry;
  const double rayleigh_step_s = largestKeelTimeStepS(s);
  double bond_step_s = std::numeric_limits<double>::infinity();
  if (s.form_bonds)
  {
    const double stiffness_npm =
        bondStabilityStiffnessNpm(s.bond, bondSection(s.bond.disk_scale * g.block_radius_min_m).area_m2);
    const double mass_kg = sphereMassKg(g.block_radius_max_m, s.material.density_kgpm3);
    bond_step_s = s.time_step_bond_fraction * 2.0 / std::sqrt(bondedOmegaSqPerS2(1.0 / mass_kg, stiffness_npm));
  }
  const bool bonds_set_it = bond_step_s < rayleigh_step_s;
  const std::string step_origin =
      bonds_set_it ? std::string("at most, run.time_step_bond_fraction of the stability bound of a bond of "
                                 "bond.disk_scale times geometry.keel.radius_min_m on a block of radius_max_m; ")
                   : std::string("at most, run.time_step_fraction of the Rayleigh step of a block of "
                                 "geometry.keel.radius_max_m, from material.density_kgpm3, youngs_modulus_pa and "
                                 "poisson_ratio; ");
  const double step_s = std::min(rayleigh_step_s, bond_step_s);
  checkStepCount(top.file(), bonds_set_it ? "run.time_step_bond_fraction" : key, run_time_s, step_s,
                 step_origin + length_from + " is the run's length");
  // A replayed run goes on until its last command has been taken and the watchdog holds the body
  // (or its travel ends first): the file's last time_s plus drive.command_timeout_s bounds it.
  if (const std::vector<VelocityCommand>& replay = s.drive.replay; !replay.empty())
    checkStepCount(top.file(), "drive.command_file", replay.back().time_s + s.drive.command_timeout_s, step_s,
                   step_origin + "the file's last time_s plus drive.command_timeout_s bounds the run's length");
}

namespace
{
/// Refuses `key` of the drive section when the mode does not use it (`used_by` says which does).
void refuseUnused(const YamlMap& drive, const std::string& key, bool used, const std::string& used_by)
{
  drive.accept(key);
  if (!used && drive.has(key))
    drive.fail(key, "applies only " + used_by + " (drive.mode is " + drive.text("mode", "schedule") + ")");
}
}  // namespace

void readDriveSection(const YamlMap& top, PunchSpec& s, std::string& command_file)
{
  DriveSettings& d = s.drive;
  d = DriveSettings();
  d.max_command_speed_mps = limits::kMaxIndenterVelocityMps;
  command_file.clear();
  if (!top.has("drive"))
  {
    top.accept("drive");
    return;
  }
  const YamlMap drive = top.map("drive");
  const std::string mode = drive.choice("mode", { "schedule", "command", "compliant" }, "schedule");
  d.mode = mode == "command" ? DriveMode::Command : mode == "compliant" ? DriveMode::Compliant : DriveMode::Schedule;
  const bool compliant = d.mode == DriveMode::Compliant;
  refuseUnused(drive, "support", compliant, "to drive.mode: compliant");
  if (compliant)
    d.support = drive.choice("support", { "schedule", "command" }, "schedule") == "command" ? SupportDrive::Command
                                                                                            : SupportDrive::Schedule;
  const bool commanded = takesCommands(d);
  const std::string by_commands = "when commands move the body (drive.mode: command, or compliant with support: command)";
  refuseUnused(drive, "command_timeout_s", commanded, by_commands);
  refuseUnused(drive, "command_file", commanded, by_commands);
  for (const char* key : { "mass_kg", "stiffness_npm", "damping_ratio" })
    refuseUnused(drive, key, compliant, "to drive.mode: compliant");
  if (commanded)
  {
    d.command_timeout_s = drive.number("command_timeout_s", Range{ 0.0, 3600.0, true, false, false }, d.command_timeout_s);
    const std::string file = drive.text("command_file", "");
    if (!file.empty())
    {
      std::error_code ec;
      const std::filesystem::path absolute = std::filesystem::absolute(file, ec);
      command_file = ec ? file : absolute.lexically_normal().string();
      try
      {
        d.replay = readCommandCsv(command_file, d.max_command_speed_mps);
      }
      catch (const std::runtime_error& e)
      {
        drive.fail("command_file", e.what());
      }
    }
  }
  if (compliant)
  {
    d.mass_kg = drive.number("mass_kg", Range{ 0.0, 1e10, true, false, false });
    d.stiffness_npm = drive.number("stiffness_npm", Range{ 0.0, 1e13, true, false, false });
    d.damping_ratio = drive.number("damping_ratio", Range::closed(0.0, 1.0), 0.0);
    // Ten steps a radian of the body's own period (63 a period) at the largest step the keel can
    // have: velocity Verlet then keeps its frequency within 0.1 %.
    const double step_s = largestKeelTimeStepS(s), omega_radps = naturalAngularFrequencyRadps(d);
    if (omega_radps * step_s > 0.1)
    {
      std::ostringstream what;
      what << d.stiffness_npm << " with drive.mass_kg " << d.mass_kg << " gives the body " << omega_radps / (2.0 * kPi)
           << " Hz, too fast for a step of up to " << step_s << " s (run.time_step_fraction of the Rayleigh step of "
           << "a block of geometry.keel.radius_max_m): at most " << 0.01 * d.mass_kg / (step_s * step_s)
           << " N/m for this mass (ten steps a radian)";
      drive.fail("stiffness_npm", what.str());
    }
  }
  drive.finish();
}

void driveSectionToYaml(YAML::Node& n, const DriveSettings& d, const std::string& command_file)
{
  n["drive"]["mode"] = driveModeName(d.mode);
  const bool compliant = d.mode == DriveMode::Compliant;
  if (compliant)
    n["drive"]["support"] = supportDriveName(d.support);
  if (d.mode == DriveMode::Command || (compliant && d.support == SupportDrive::Command))
  {
    n["drive"]["command_timeout_s"] = yamlReal(d.command_timeout_s);
    n["drive"]["command_file"] = command_file;
  }
  if (compliant)
  {
    n["drive"]["mass_kg"] = yamlReal(d.mass_kg);
    n["drive"]["stiffness_npm"] = yamlReal(d.stiffness_npm);
    n["drive"]["damping_ratio"] = yamlReal(d.damping_ratio);
  }
}

void keelSectionsToYaml(YAML::Node& n, const PunchSpec& s, const std::string& packing_file, long max_blocks)
{
  n["material"]["density_kgpm3"] = yamlReal(s.material.density_kgpm3);
  n["material"]["youngs_modulus_pa"] = yamlReal(s.material.youngs_modulus_pa);
  n["material"]["poisson_ratio"] = yamlReal(s.material.poisson_ratio);
  n["material"]["restitution"] = yamlReal(s.material.restitution);
  n["material"]["friction"] = yamlReal(s.material.friction);
  n["material"]["rolling_friction"] = yamlReal(s.material.rolling_friction);
  n["water"]["level_m"] = yamlReal(s.water.level_m);
  n["water"]["density_kgpm3"] = yamlReal(s.water.density_kgpm3);
  n["water"]["drag_coefficient"] = yamlReal(s.water.drag_coefficient);
  n["geometry"]["keel"]["thickness_m"] = yamlReal(s.geometry.keel_thickness_m);
  if (s.slab_blocks)
  {
    const SlabShape& slab = *s.slab_blocks;
    n["packing"]["block_shape"] = "slab";
    n["packing"]["slab"]["thickness_min_m"] = yamlReal(slab.thickness_min_m);
    n["packing"]["slab"]["thickness_max_m"] = yamlReal(slab.thickness_max_m);
    n["packing"]["slab"]["length_ratio_min"] = yamlReal(slab.length_ratio_min);
    n["packing"]["slab"]["length_ratio_max"] = yamlReal(slab.length_ratio_max);
    n["packing"]["slab"]["width_ratio_min"] = yamlReal(slab.width_ratio_min);
    n["packing"]["slab"]["width_ratio_max"] = yamlReal(slab.width_ratio_max);
    n["packing"]["slab"]["members_along_length"] = slab.members_along_length;
    n["packing"]["slab"]["members_along_width"] = slab.members_along_width;
  }
  else
  {
    n["packing"]["block_shape"] = "sphere";
    n["geometry"]["keel"]["radius_min_m"] = yamlReal(s.geometry.block_radius_min_m);
    n["geometry"]["keel"]["radius_max_m"] = yamlReal(s.geometry.block_radius_max_m);
  }
  n["geometry"]["consolidated_layer"]["thickness_m"] = yamlReal(s.geometry.layer_thickness_m);
  n["packing"]["porosity_guess"] = yamlReal(s.porosity_guess);
  n["packing"]["drag_coefficient"] = yamlReal(s.packing_drag_coefficient);
  n["packing"]["friction"] = yamlReal(s.packing_friction);
  n["packing"]["max_time_s"] = yamlReal(s.packing_max_time_s);
  n["packing"]["file"] = packing_file;
  n["packing"]["max_blocks"] = max_blocks;
  n["bond"]["create"] = s.form_bonds ? "touching" : "none";
  n["bond"]["gap_m"] = yamlReal(s.bond_gap_m);
  n["bond"]["normal_stiffness_npm3"] = yamlReal(s.bond.normal_stiffness_npm3);
  n["bond"]["shear_factor"] = yamlReal(s.bond.shear_factor);
  n["bond"]["strength_pa"] = yamlReal(s.bond.strength_pa);
  n["bond"]["geometry_strength_factor"] = yamlReal(s.bond.geometry_strength_factor);
  n["bond"]["disk_scale"] = yamlReal(s.bond.disk_scale);
  n["bond"]["dissipation_distance_m"] = yamlReal(s.bond.dissipation_distance_m);
  n["bond"]["compression_counts"] = s.bond.compression_counts;
  n["bond"]["bond_to_layer"] = s.bond_to_layer;
  n["bond"]["bond_to_wall"] = s.bond_to_wall;
  n["run"]["time_step_fraction"] = yamlReal(s.time_step_fraction);
  n["run"]["time_step_bond_fraction"] = yamlReal(s.time_step_bond_fraction);
  n["run"]["seed"] = s.seed;
  n["run"]["output_interval_s"] = yamlReal(s.output_interval_s);
  n["run"]["threads"] = s.threads;
  n["run"]["work_chunks"] = s.work_chunks;
  n["run"]["skin_m"] = yamlReal(s.skin_m);
  n["run"]["resort_gap_factor"] = yamlReal(s.resort_gap_factor);
}
}  // namespace ice_ridge_dem
