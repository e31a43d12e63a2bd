#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "ice_ridge_dem/engine/world.h"

namespace ice_ridge_dem
{
/// ParaView output (`--vtk`): a time series of VTK XML PolyData files, one set per output
/// sample, and a `run.pvd` collection of them, in one directory:
///   blocks_NNNNNN.vtp    the blocks as points (Verts), with id, radius_m, velocity_mps,
///                        angular_velocity_radps (the user's order, as particles.csv)
///   bonds_NNNNNN.vtp     every bond formed as a line between its blocks' centres (a geometry
///                        bond to the centre's foot on the wall), with state (0 intact,
///                        1 softening, 2 broken), damage, the loads of bonds.csv and id_a, id_b
///                        (bonds.csv's rows, in its order)
///   geometry_NNNNNN.vtp  the walls where they are now, as surfaces: rings (the layer, the
///                        indenter, the structure) as their caps and sides, cylinders as their
///                        sides, planes as a patch over the blocks; cell data `wall` (index)
/// The files are VTK's XML format with raw appended binary data, written here rather than through
/// libvtk (a 300 MB dependency for three arrays of points and cells); test_vtk_output reads every
/// file back with VTK's own readers (python3-vtk9).
class VtkSeries
{
public:
  /// Files go into `dir` (created when missing); throws std::runtime_error naming it when it
  /// cannot be.
  explicit VtkSeries(std::string dir);
  /// Removes the files of an earlier series from the directory (a new run starts).
  void clear() const;
  /// Writes sample `index` (the files' number) of `world` at its time now; throws
  /// std::runtime_error naming the file on a write error (a full disk).
  void write(std::size_t index, const World& world);
  /// Writes run.pvd listing samples 0 .. times_s.size() - 1 at those times: those this series
  /// wrote, and of the earlier ones (a resumed run's, by the process before) those whose files
  /// exist; returns how many were missing.
  std::size_t writeCollection(const std::vector<double>& times_s) const;
  /// True when the three files of sample `index` exist in the directory.
  bool hasSample(std::size_t index) const;
  const std::string& directory() const { return dir_; }

private:
  std::string dir_;
  std::size_t first_written_ = static_cast<std::size_t>(-1);  ///< the first sample write() wrote
};

/// The walls of `world` as triangles and polygons (the geometry file's surfaces): vertices and,
/// per face, its vertex indices and its wall. Planes cover the blocks' extent (plus their largest
/// radius), cylinders span it along their axis; rings are clipped to an inside cylinder's radius
/// (the domain), as the engine's layer reaches beyond the domain wall.
struct GeometrySurfaces
{
  std::vector<Vec3> vertices_m;
  std::vector<std::vector<std::size_t>> faces;
  std::vector<int> face_wall;
};
GeometrySurfaces geometrySurfaces(const World& world, int segments = 64);
}  // namespace ice_ridge_dem
