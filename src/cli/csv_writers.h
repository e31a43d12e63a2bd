#pragma once

#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "ice_ridge_dem/engine/world.h"

namespace ice_ridge_dem
{
/// A file opened for writing; throws std::runtime_error naming the path when it cannot be.
class OutputFile
{
public:
  explicit OutputFile(const std::string& path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  std::FILE* get() const { return file_; }

private:
  std::FILE* file_;
};

/// particles.csv rows: one per particle, contact-plus-bond force and torque (body loads excluded).
void writeParticlesHeader(std::FILE* out);
void writeParticlesRows(std::FILE* out, const World& world);
/// particle_properties.csv: id,radius_m,mass_kg,kinematic, written once.
void writeParticleProperties(std::FILE* out, const World& world);
/// walls.csv rows: one per wall, its displacement and the resultant load the particles exert on it.
void writeWallsHeader(std::FILE* out);
void writeWallsRows(std::FILE* out, const World& world);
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
