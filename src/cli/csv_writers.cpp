#include "csv_writers.h"

#include "ice_ridge_dem/engine/file_read.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <unordered_map>

namespace ice_ridge_dem
{
OutputFile::OutputFile(const std::string& path) : path_(path), file_(std::fopen(path.c_str(), "w"))
{
  if (!file_)
    throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
}

OutputFile::~OutputFile()
{
  if (file_)
    std::fclose(file_);
}

void OutputFile::close()
{
  if (!file_)
    return;
  errno = 0;
  const bool failed = std::fflush(file_) != 0 || std::ferror(file_) != 0;
  const int error = errno;
  const bool close_failed = std::fclose(file_) != 0;
  file_ = nullptr;
  if (failed || close_failed)
  {
    const int reason = failed ? error : errno;
    throw std::runtime_error("cannot write " + path_ + ": " + (reason != 0 ? std::strerror(reason) : "write error"));
  }
}

OutputSet::OutputSet(std::string dir, std::vector<std::string> all_names, const std::string& command)
  : dir_(std::move(dir)), all_names_(std::move(all_names))
{
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec || !std::filesystem::is_directory(dir_))
    throw std::runtime_error("cannot create the output directory " + dir_ + ": " +
                             (ec ? ec.message() : std::string("a file of that name exists")));
  // A directory that exists but takes no files (read-only, immutable, another owner's) fails
  // here, before the run, not when its first output is written after minutes of packing.
  const std::string probe = dir_ + "/.ridge_dem_probe.partial";
  std::FILE* file = std::fopen(probe.c_str(), "w");
  if (!file)
    throw std::runtime_error("cannot write in the output directory " + dir_ + ": " + std::strerror(errno));
  std::fclose(file);
  std::remove(probe.c_str());
  lock_ = std::make_unique<DirectoryLock>(dir_, command);
}

OutputSet::~OutputSet()
{
  std::error_code ec;
  for (const std::string& name : staged_)
    std::filesystem::remove_all(dir_ + "/." + name + ".partial", ec);
}

std::string OutputSet::stagedPath(const std::string& name)
{
  if (std::find(staged_.begin(), staged_.end(), name) == staged_.end())
    staged_.push_back(name);
  return dir_ + "/." + name + ".partial";
}

void OutputSet::commit()
{
  // In three passes, so that DIR holds the older run's outputs as they were, or this run's whole:
  // every output of the set that DIR holds goes aside (DIR/.NAME.old), then the staged ones into
  // place; when a rename fails, what moved goes back before the error is thrown. Only once all
  // are in place are the older ones removed.
  std::error_code ec;
  std::vector<std::string> names = all_names_;
  for (const std::string& name : staged_)
    if (std::find(names.begin(), names.end(), name) == names.end())
      names.push_back(name);
  const auto path = [&](const std::string& name) { return dir_ + "/" + name; };
  const auto older = [&](const std::string& name) { return dir_ + "/." + name + ".old"; };
  const auto staged = [&](const std::string& name) { return dir_ + "/." + name + ".partial"; };
  std::vector<std::string> aside, placed;
  const auto fail = [&](const std::string& what, int error) {
    const std::string reason = std::strerror(error);
    for (const std::string& name : placed)
      std::rename(path(name).c_str(), staged(name).c_str());  // staged again: the destructor removes it
    for (const std::string& name : aside)
      std::rename(older(name).c_str(), path(name).c_str());
    throw std::runtime_error(what + ": " + reason + "; " + dir_ + " keeps the older outputs");
  };
  for (const std::string& name : names)
  {
    std::filesystem::remove_all(older(name), ec);  // left by a process killed in a commit
    if (!std::filesystem::exists(std::filesystem::symlink_status(path(name), ec)))
      continue;
    if (std::rename(path(name).c_str(), older(name).c_str()) != 0)
    {
      const int error = errno;  // before the message's strings are formed
      fail("cannot move the older " + path(name) + " aside", error);
    }
    aside.push_back(name);
  }
  for (const std::string& name : staged_)
  {
    // A staged output that was never written (a plot without matplotlib) is not this run's: the
    // older run's file of that name goes too.
    if (!std::filesystem::exists(staged(name), ec))
      continue;
    if (std::rename(staged(name).c_str(), path(name).c_str()) != 0)
    {
      const int error = errno;
      fail("cannot rename " + staged(name) + " to " + path(name), error);
    }
    placed.push_back(name);
  }
  for (const std::string& name : aside)
    std::filesystem::remove_all(older(name), ec);
  staged_.clear();
}

void checkWritable(const std::string& path)
{
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw std::runtime_error("cannot write " + path + ": it is a directory");
  const bool existed = std::filesystem::exists(path, ec);
  std::FILE* file = std::fopen(path.c_str(), "a");  // "a": an existing file keeps its content
  if (!file)
    throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  std::fclose(file);
  if (!existed)
    std::filesystem::remove(path, ec);
}

void writeTextFile(const std::string& path, const std::string& text)
{
  OutputFile out(path);
  std::fputs(text.c_str(), out.get());
  out.close();
}

void replaceFile(const std::string& path, const std::string& text)
{
  const std::string partial = path + ".partial";
  try
  {
    writeTextFile(partial, text);
    std::filesystem::rename(partial, path);
  }
  catch (...)
  {
    std::error_code ec;
    std::filesystem::remove(partial, ec);
    throw;
  }
}

std::optional<nlohmann::json> readJsonFile(const std::string& path, std::string* why)
{
  std::string text;
  try
  {
    text = readRegularFile(path, file_bounds::kSmallJson);
  }
  catch (const FileReadError& e)
  {
    if (why)
      *why = e.what();
    return std::nullopt;
  }
  nlohmann::json json = nlohmann::json::parse(text, nullptr, false);
  if (json.is_discarded())
  {
    if (why)
      *why = path + ": not JSON";
    return std::nullopt;
  }
  return json;
}

void writeParticlesHeader(std::FILE* out)
{
  std::fputs("time_s,id,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,wx_radps,wy_radps,wz_radps,fx_n,fy_n,fz_n,tx_nm,ty_nm,tz_nm\n",
             out);
}

void writeParticlesRows(std::FILE* out, const World& world)
{
  const ParticleStore& p = world.particles();
  for (const std::size_t i : world.addedOrder())  // the user's order, not the World's
  {
    const Vec3 &x = p.x_m[i], &v = p.v_mps[i], &w = p.omega_radps[i], &f = p.force_n[i], &t = p.torque_nm[i];
    std::fprintf(out,
                 "%.9g,%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
                 world.timeS(), p.id[i], x.x(), x.y(), x.z(), v.x(), v.y(), v.z(), w.x(), w.y(), w.z(), f.x(), f.y(),
                 f.z(), t.x(), t.y(), t.z());
  }
}

void writeClumpsHeader(std::FILE* out)
{
  std::fputs("time_s,id,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,qw,qx,qy,qz,wx_radps,wy_radps,wz_radps\n", out);
}

void writeClumpsRows(std::FILE* out, const World& world)
{
  for (const Clump& clump : world.clumps().clumps)
  {
    const Vec3 &x = clump.x_m, &v = clump.v_mps, &w = clump.omega_radps;
    const Quat q = inputOrientation(clump);
    std::fprintf(out, "%.9g,%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", world.timeS(),
                 clump.id, x.x(), x.y(), x.z(), v.x(), v.y(), v.z(), q.w(), q.x(), q.y(), q.z(), w.x(), w.y(),
                 w.z());
  }
}

void writeParticleProperties(std::FILE* out, const World& world)
{
  std::fputs("id,radius_m,mass_kg,kinematic\n", out);
  const ParticleStore& p = world.particles();
  for (const std::size_t i : world.addedOrder())
    std::fprintf(out, "%d,%.9g,%.9g,%d\n", p.id[i], p.radius_m[i], p.mass_kg[i], p.kinematic[i] ? 1 : 0);
}

void writeWallsHeader(std::FILE* out)
{
  std::fputs("time_s,wall,name,dx_m,dy_m,dz_m,fx_n,fy_n,fz_n,tx_nm,ty_nm,tz_nm\n", out);
}

void writeWallsRows(std::FILE* out, const World& world)
{
  for (std::size_t k = 0; k < world.walls().size(); ++k)
  {
    const Vec3 &d = world.wallOffsetM(k), &f = world.wallForceN(k), &t = world.wallTorqueNm(k);
    std::fprintf(out, "%.9g,%zu,%s,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", world.timeS(), k,
                 world.walls()[k].name.c_str(), d.x(), d.y(), d.z(), f.x(), f.y(), f.z(), t.x(), t.y(), t.z());
  }
}

void writeBondsHeader(std::FILE* out)
{
  std::fputs("time_s,id_a,id_b,state,damage,normal_force_n,shear_force_n,normal_moment_nm,shear_moment_nm\n", out);
}

std::vector<BondRow> bondRows(const World& world)
{
  const ParticleStore& p = world.particles();
  const std::vector<std::size_t>& added = world.addedPosition();
  std::vector<BondRow> rows;
  // The rows in the user's order: by the pair's places in the order the particles were added,
  // the earlier one first, as the bonds would stand had the World kept that order.
  const auto add = [&](const BondTable& table, bool pairs) {
    const std::size_t first = rows.size();
    for (std::size_t k = 0; k < table.size(); ++k)
    {
      BondRow row;
      row.a = table.i[k];
      row.b = table.j[k];
      row.to_wall = !pairs;
      if (pairs && added[row.a] > added[row.b])
        std::swap(row.a, row.b);
      row.state = table.state[k];
      row.damage = table.damage[k];
      const BondTrial t = table.trial(k);
      const double intact = 1.0 - table.damage[k];
      row.normal_force_n = intact * t.normal_force_n;
      row.shear_force_n = intact * t.shear_force_n.norm();
      row.normal_moment_nm = intact * std::abs(t.twist_moment_nm);
      row.shear_moment_nm = intact * t.bending_moment_nm.norm();
      rows.push_back(row);
    }
    std::sort(rows.begin() + static_cast<std::ptrdiff_t>(first), rows.end(), [&](const BondRow& x, const BondRow& y) {
      if (added[x.a] != added[y.a])
        return added[x.a] < added[y.a];
      return pairs ? added[x.b] < added[y.b] : x.b < y.b;
    });
  };
  add(world.pairBonds(), true);
  add(world.wallBonds(), false);
  if (!world.brokenBonds().empty())
  {
    std::unordered_map<int, std::size_t> index_of_id;
    for (std::size_t i = 0; i < p.size(); ++i)
      index_of_id.emplace(p.id[i], i);
    for (const BrokenBond& b : world.brokenBonds())
    {
      BondRow row;
      row.a = index_of_id.at(b.id_a);
      row.to_wall = b.id_b < 0;
      row.b = row.to_wall ? static_cast<std::size_t>(b.wall) : index_of_id.at(b.id_b);
      row.state = BondStatus::Broken;
      row.damage = 1.0;
      rows.push_back(row);
    }
  }
  return rows;
}

void writeBondsRows(std::FILE* out, const World& world)
{
  const ParticleStore& p = world.particles();
  for (const BondRow& r : bondRows(world))
    std::fprintf(out, "%.9g,%d,%d,%s,%.9g,%.9g,%.9g,%.9g,%.9g\n", world.timeS(), p.id[r.a], r.to_wall ? -1 : p.id[r.b],
                 bondStatusName(r.state), r.damage, r.normal_force_n, r.shear_force_n, r.normal_moment_nm,
                 r.shear_moment_nm);
}

void writeEnergyHeader(std::FILE* out)
{
  std::fputs("time_s,kinetic_j,potential_j,elastic_j,bond_elastic_j,bond_dissipated_j,damping_dissipated_j,"
             "friction_dissipated_j,rolling_dissipated_j,drag_dissipated_j,boundary_work_j,balance_j\n",
             out);
}

void writeEnergyRow(std::FILE* out, const World& world)
{
  const EnergyReport e = world.energy();
  std::fprintf(out, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", world.timeS(), e.kinetic_j,
               e.potential_j, e.elastic_j, e.bond_elastic_j, e.bond_dissipated_j, e.damping_dissipated_j, e.friction_dissipated_j, e.rolling_dissipated_j,
               e.drag_dissipated_j, e.boundary_work_j, e.balanceJ());
}

nlohmann::json energyJson(const EnergyReport& e)
{
  return { { "kinetic_j", e.kinetic_j },
           { "potential_j", e.potential_j },
           { "elastic_j", e.elastic_j },
           { "damping_dissipated_j", e.damping_dissipated_j },
           { "friction_dissipated_j", e.friction_dissipated_j },
           { "rolling_dissipated_j", e.rolling_dissipated_j },
           { "drag_dissipated_j", e.drag_dissipated_j },
           { "boundary_work_j", e.boundary_work_j },
           { "bond_elastic_j", e.bond_elastic_j },
           { "bond_dissipated_j", e.bond_dissipated_j },
           { "balance_j", e.balanceJ() } };
}
}  // namespace ice_ridge_dem
