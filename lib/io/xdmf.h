// XDMF 3 files that let ParaView read particle snapshots out of the run's
// HDF5 file (rows of concatenated datasets, selected by hyperslabs).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace screwdem {

struct XdmfField {
  std::string name;  ///< dataset under /snapshots
  int width;         ///< 1 (scalar) or 3 (vector)
};

struct XdmfSnapshots {
  std::string h5_file;  ///< relative to the .xmf file
  std::vector<double> times;
  std::vector<std::uint64_t> offsets, counts;
  std::uint64_t total_rows = 0;
  std::vector<XdmfField> fields;  ///< must include "position" (width 3)
};

/// Write (atomically: temporary file, then rename) the temporal collection.
void write_xdmf_file(const std::string& path, const XdmfSnapshots& s);

}  // namespace screwdem
