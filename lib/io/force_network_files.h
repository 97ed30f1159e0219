// The force network of a run as legacy VTK files, one per time, with a
// ParaView collection (force_network.pvd) that plays them as one series.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "feeder/measurements.h"

namespace screwdem {

class ForceNetworkFiles {
 public:
  /// Files go to `out_dir`/force_network/ (created), the index to
  /// `out_dir`/force_network.pvd. Throws Error when the folder cannot be made.
  explicit ForceNetworkFiles(const std::string& out_dir);
  /// Write network_NNNNN.vtk and rewrite the index. Throws Error naming the file.
  void write(const ForceNetwork& network);

 private:
  std::string out_dir_;
  std::vector<std::pair<double, std::string>> index_;  // time, file relative to out_dir
};

}  // namespace screwdem
