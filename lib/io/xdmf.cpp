#include "io/xdmf.h"

#include <cstdio>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"

namespace screwdem {
namespace {

// a hyperslab of rows [offset, offset + count) of a [total, width] dataset
void slab(std::ostream& o, const XdmfSnapshots& s, const XdmfField& f, std::uint64_t offset,
          std::uint64_t count) {
  const char* number = f.name == "id" ? "UInt" : (f.name == "type" ? "UInt" : "Float");
  const int precision = (f.name == "type") ? 4 : 8;
  if (f.width == 1) {
    o << "      <DataItem ItemType=\"HyperSlab\" Dimensions=\"" << count << "\">\n"
      << "       <DataItem Dimensions=\"3 1\" Format=\"XML\">" << offset << " 1 " << count
      << "</DataItem>\n"
      << "       <DataItem Dimensions=\"" << s.total_rows << "\" NumberType=\"" << number
      << "\" Precision=\"" << precision << "\" Format=\"HDF\">" << s.h5_file << ":/snapshots/"
      << f.name << "</DataItem>\n      </DataItem>\n";
  } else {
    o << "      <DataItem ItemType=\"HyperSlab\" Dimensions=\"" << count << " 3\">\n"
      << "       <DataItem Dimensions=\"3 2\" Format=\"XML\">" << offset << " 0 1 1 " << count
      << " 3</DataItem>\n"
      << "       <DataItem Dimensions=\"" << s.total_rows << " 3\" NumberType=\"Float\" "
      << "Precision=\"8\" Format=\"HDF\">" << s.h5_file << ":/snapshots/" << f.name
      << "</DataItem>\n      </DataItem>\n";
  }
}

}  // namespace

void write_xdmf_file(const std::string& path, const XdmfSnapshots& s) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\" ?>\n<!-- written by screwdem: particle snapshots of "
    << s.h5_file << " -->\n"
    << "<Xdmf Version=\"3.0\">\n <Domain>\n"
    << "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < s.times.size(); ++k) {
    const std::uint64_t n = s.counts[k];
    if (n == 0) continue;  // an empty grid confuses ParaView
    o << "   <Grid Name=\"snapshot_" << k << "\" GridType=\"Uniform\">\n"
      << "    <Time Value=\"" << s.times[k] << "\"/>\n"
      << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
      << "\" NodesPerElement=\"1\"/>\n"
      << "    <Geometry GeometryType=\"XYZ\">\n";
    for (const XdmfField& f : s.fields)
      if (f.name == "position") slab(o, s, f, s.offsets[k], n);
    o << "    </Geometry>\n";
    for (const XdmfField& f : s.fields) {
      if (f.name == "position") continue;
      o << "    <Attribute Name=\"" << f.name << "\" AttributeType=\""
        << (f.width == 3 ? "Vector" : "Scalar") << "\" Center=\"Node\">\n";
      slab(o, s, f, s.offsets[k], n);
      o << "    </Attribute>\n";
    }
    o << "   </Grid>\n";
  }
  o << "  </Grid>\n </Domain>\n</Xdmf>\n";

  write_file_atomically(path, o.str());
}

}  // namespace screwdem
