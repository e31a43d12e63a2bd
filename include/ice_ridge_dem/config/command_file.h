#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "ice_ridge_dem/engine/drive.h"

namespace ice_ridge_dem
{
/// The header of a command file (drive.command_file): one velocity command per row.
constexpr const char* kCommandCsvHeader = "time_s,velocity_mps";
/// The largest command file read, bytes (64 MiB: about three million rows, hours of commands at
/// 100 Hz).
constexpr std::size_t kMaxCommandFileBytes = 64u << 20;

/// Reads a command file: the header, then rows `time_s,velocity_mps` of finite numbers, times
/// from 0 on and never decreasing, speeds at most `max_speed_mps`, each row ending in a newline.
/// Throws std::runtime_error naming the file and line (or why it cannot be read: not a regular
/// file, larger than kMaxCommandFileBytes).
std::vector<VelocityCommand> readCommandCsv(const std::string& path, double max_speed_mps);
/// Writes the header and `commands` as rows that read back to the same doubles (17 digits).
void writeCommandCsv(std::FILE* out, const std::vector<VelocityCommand>& commands);
/// One row of a command file, with its newline.
std::string commandCsvRow(const VelocityCommand& command);
}  // namespace ice_ridge_dem
