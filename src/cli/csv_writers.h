#pragma once

#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dir_lock.h"
#include "ice_ridge_dem/engine/world.h"

namespace ice_ridge_dem
{
/// A file opened for writing; throws std::runtime_error naming the path when it cannot be
/// opened, and from close() when any write failed (a full disk, a file size limit).
class OutputFile
{
public:
  explicit OutputFile(const std::string& path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  std::FILE* get() const { return file_; }
  /// Flushes and closes; throws std::runtime_error naming the path if anything was not written.
  void close();

private:
  std::string path_;
  std::FILE* file_;
};

/// The outputs of one run in DIR. Each is written under a temporary name (DIR/.NAME.partial) and
/// commit() renames them all into place, so that DIR holds one run's outputs or, after a failure
/// or an interruption, the previous run's untouched. commit() also removes the outputs of
/// `all_names` that this run did not write, so no file of an older run is left beside them.
class OutputSet
{
public:
  /// Creates DIR if needed and locks it for this run (DirectoryLock: a second writer is refused,
  /// DirectoryInUse, naming this one's pid and `command`); throws std::runtime_error naming DIR
  /// when it cannot be created or written.
  OutputSet(std::string dir, std::vector<std::string> all_names, const std::string& command = "ridge_dem");
  ~OutputSet();  ///< removes temporary files of outputs that were not committed
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  /// The outputs a run of this set may write (commit removes the others' older files).
  void setNames(std::vector<std::string> all_names) { all_names_ = std::move(all_names); }
  /// The temporary path output `name` (a file, or a directory such as vtk/) is written to until
  /// commit().
  std::string stagedPath(const std::string& name);
  /// Renames every staged output into place (one never written is skipped, and an older file of
  /// its name removed). The older outputs go aside first (DIR/.NAME.old) and are removed last;
  /// when a rename fails, every file goes back where it was and std::runtime_error names it.
  void commit();

private:
  std::string dir_;
  std::vector<std::string> all_names_, staged_;
  std::unique_ptr<DirectoryLock> lock_;
};

/// Throws std::runtime_error naming `path` when a file cannot be written there (a directory, a
/// missing or read-only directory), so that a run can refuse it before it starts; an existing file
/// is left as it is.
void checkWritable(const std::string& path);
/// Writes `text` to `path` through an OutputFile (errors checked).
void writeTextFile(const std::string& path, const std::string& text);
/// Writes `text` to PATH.partial and renames it to `path`: `path` holds its old contents or the
/// whole new text, never a part. On an error (a full disk) the partial file is removed and
/// std::runtime_error names it.
void replaceFile(const std::string& path, const std::string& text);
/// The JSON document in `path` (a regular file of at most file_bounds::kSmallJson), or nothing
/// when it is missing, not such a file, or not JSON; `why` (optional) then says which.
std::optional<nlohmann::json> readJsonFile(const std::string& path, std::string* why = nullptr);

/// particles.csv rows: one per particle, contact-plus-bond force and torque (body loads excluded).
void writeParticlesHeader(std::FILE* out);
void writeParticlesRows(std::FILE* out, const World& world);
/// clumps.csv: a row per clump and output time, the centre of mass, its velocity, the input
/// frame's orientation (w, x, y, z) and the angular velocity (world frame).
void writeClumpsHeader(std::FILE* out);
void writeClumpsRows(std::FILE* out, const World& world);
/// particle_properties.csv: id,radius_m,mass_kg,kinematic, written once.
void writeParticleProperties(std::FILE* out, const World& world);
/// walls.csv rows: one per wall, its displacement and the resultant load the particles exert on it.
void writeWallsHeader(std::FILE* out);
void writeWallsRows(std::FILE* out, const World& world);
/// One bond formed, as bonds.csv and the VTK output show it: `a` and `b` are World indices (b
/// the wall's for a geometry bond), the earlier-added particle first; loads as bonds.csv's.
struct BondRow
{
  std::size_t a = 0, b = 0;
  bool to_wall = false;
  BondStatus state = BondStatus::Intact;
  double damage = 0.0;
  double normal_force_n = 0.0, shear_force_n = 0.0, normal_moment_nm = 0.0, shear_moment_nm = 0.0;
};
/// Every bond formed, in bonds.csv's order: the tables' bonds by the user's order of their
/// particles (pairs, then geometry bonds), then the broken ones in the order they failed.
std::vector<BondRow> bondRows(const World& world);
/// bonds.csv rows: every bond formed, with its state and the loads it transmits now (normal force
/// tension positive, the others magnitudes); broken bonds as `broken` with zero loads.
void writeBondsHeader(std::FILE* out);
void writeBondsRows(std::FILE* out, const World& world);
/// energy.csv rows: the energy ledger (see EnergyReport).
void writeEnergyHeader(std::FILE* out);
void writeEnergyRow(std::FILE* out, const World& world);
/// The energy ledger as JSON (every EnergyReport term and the balance), for summary.json.
nlohmann::json energyJson(const EnergyReport& e);
}  // namespace ice_ridge_dem
