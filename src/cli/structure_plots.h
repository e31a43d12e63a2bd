#pragma once

#include <string>

namespace ice_ridge_dem
{
/// What the pictures of a structure run show besides their data files.
struct StructurePlotInfo
{
  double peak_n = 0.0, displacement_at_peak_m = 0.0;
  double mean_n = 0.0, steady_from_m = 0.0;  ///< the steady part's mean and where it begins
  double iso_n = 0.0;                        ///< the ISO 19906 keel load
  double diameter_m = 0.0, start_x_m = 0.0, velocity_mps = 0.0;
  double layer_underside_z_m = 0.0, structure_bottom_z_m = 0.0, layer_top_z_m = 0.0;
};

/// force.png from force.csv (matplotlib, runPlotScript): the horizontal force against the
/// displacement with the peak, the steady mean over its part and the ISO 19906 load marked, the
/// vertical force beside it, broken bonds on the right axis. Returns "" or why not; throws when
/// the picture cannot be written (runPlotScript).
std::string plotStructureForce(const std::string& force_csv, const std::string& png, const StructurePlotInfo& info);

/// bonds_plan.png (every bond seen from above) and bonds_side.png (the bonds in the vertical
/// slab |y| < D/2 through the structure's path) at the peak, from the peak snapshot: green
/// intact, yellow softening, red broken; the structure where it was. Returns "" or why not;
/// throws when a picture cannot be written (runPlotScript).
std::string plotStructureBonds(const std::string& bonds_csv, const std::string& particles_csv,
                               const std::string& properties_csv, const std::string& plan_png,
                               const std::string& side_png, const StructurePlotInfo& info);
}  // namespace ice_ridge_dem
