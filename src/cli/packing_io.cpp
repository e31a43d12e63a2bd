#include "packing_io.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "csv_writers.h"

namespace ice_ridge_dem
{
void writePackingCsv(const std::string& path, const std::vector<ParticleSpec>& particles)
{
  OutputFile out(path);
  std::fputs("id,radius_m,x_m,y_m,z_m\n", out.get());
  for (const ParticleSpec& p : particles)
    std::fprintf(out.get(), "%d,%.17g,%.17g,%.17g,%.17g\n", p.id, p.radius_m, p.position_m.x(), p.position_m.y(),
                 p.position_m.z());
}

std::vector<ParticleSpec> readPackingCsv(const std::string& path)
{
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error("cannot read packing file " + path);
  std::string line;
  std::getline(in, line);
  if (line != "id,radius_m,x_m,y_m,z_m")
    throw std::runtime_error(path + ": line 1: expected the header id,radius_m,x_m,y_m,z_m");
  std::vector<ParticleSpec> particles;
  for (int number = 2; std::getline(in, line); ++number)
  {
    ParticleSpec p;
    char c1 = 0, c2 = 0, c3 = 0, c4 = 0;
    std::istringstream row(line);
    double x = 0, y = 0, z = 0;
    if (!(row >> p.id >> c1 >> p.radius_m >> c2 >> x >> c3 >> y >> c4 >> z) || c1 != ',' || c2 != ',' || c3 != ',' ||
        c4 != ',' || !(p.radius_m > 0.0) || !std::isfinite(x + y + z))
      throw std::runtime_error(path + ": line " + std::to_string(number) + ": expected id,radius_m,x_m,y_m,z_m");
    p.position_m = Vec3(x, y, z);
    particles.push_back(p);
  }
  return particles;
}
}  // namespace ice_ridge_dem
