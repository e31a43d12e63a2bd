#include "packing_io.h"

#include "csv_writers.h"

namespace ice_ridge_dem
{
void writePackingCsv(const std::string& path, const std::vector<ParticleSpec>& particles)
{
  OutputFile out(path);
  std::fprintf(out.get(), "%s\n", kPackingCsvHeader);
  for (const ParticleSpec& p : particles)
    std::fprintf(out.get(), "%d,%.17g,%.17g,%.17g,%.17g\n", p.id, p.radius_m, p.position_m.x(), p.position_m.y(),
                 p.position_m.z());
  out.close();
}

void writeSlabsCsv(const std::string& path, const std::vector<ClumpSpec>& slabs)
{
  OutputFile out(path);
  std::fprintf(out.get(), "%s\n", kSlabsCsvHeader);
  for (const ClumpSpec& slab : slabs)
  {
    const std::vector<Vec3> centres = clumpMemberCentresM(slab);
    const Vec3& x = slab.position_m;
    const Quat& q = slab.orientation;
    for (std::size_t k = 0; k < centres.size(); ++k)
    {
      const ClumpMemberSpec& m = slab.members[k];
      std::fprintf(out.get(), "%d,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                   slab.id, m.id, m.radius_m, centres[k].x(), centres[k].y(), centres[k].z(), m.offset_m.x(),
                   m.offset_m.y(), m.offset_m.z(), x.x(), x.y(), x.z(), q.w(), q.x(), q.y(), q.z());
    }
  }
  out.close();
}
}  // namespace ice_ridge_dem
