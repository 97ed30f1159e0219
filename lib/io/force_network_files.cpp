#include "io/force_network_files.h"

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"

namespace screwdem {

ForceNetworkFiles::ForceNetworkFiles(const std::string& out_dir) : out_dir_(out_dir) {
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(out_dir_) / "force_network", ec);
  if (ec) throw Error(out_dir_ + "/force_network: cannot create the folder: " + ec.message());
}

void ForceNetworkFiles::write(const ForceNetwork& n) {
  char name[64];
  std::snprintf(name, sizeof name, "network_%05d.vtk", static_cast<int>(index_.size()));
  const std::string rel = std::string("force_network/") + name;
  const std::string path = (std::filesystem::path(out_dir_) / rel).string();
  {
    std::ostringstream o;
    const std::size_t lines = n.from.size();
    o << "# vtk DataFile Version 3.0\nscrewdem normal contact forces at t = " << n.time
      << " s (units of |mg|)\nASCII\nDATASET POLYDATA\nPOINTS " << 2 * lines << " double\n";
    for (std::size_t k = 0; k < lines; ++k)
      o << n.from[k].x() << " " << n.from[k].y() << " " << n.from[k].z() << "\n"
        << n.to[k].x() << " " << n.to[k].y() << " " << n.to[k].z() << "\n";
    o << "LINES " << lines << " " << 3 * lines << "\n";
    for (std::size_t k = 0; k < lines; ++k) o << "2 " << 2 * k << " " << 2 * k + 1 << "\n";
    o << "CELL_DATA " << lines << "\nSCALARS normal_force_mg double 1\nLOOKUP_TABLE default\n";
    for (double v : n.normal_force_mg) o << v << "\n";
    write_file_atomically(path, o.str());
  }
  index_.push_back({n.time, rel});
  // a ParaView collection, so the files play as one time series
  std::ostringstream pvd;
  pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n <Collection>\n";
  for (const auto& [t, f] : index_) pvd << "  <DataSet timestep=\"" << t << "\" file=\"" << f << "\"/>\n";
  pvd << " </Collection>\n</VTKFile>\n";
  write_file_atomically((std::filesystem::path(out_dir_) / "force_network.pvd").string(), pvd.str());
}

}  // namespace screwdem
