#include "geometry/level_set.h"

#include <openvdb/io/File.h>
#include <openvdb/math/Proximity.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetSphere.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <openvdb/tree/LeafManager.h>
#include <tbb/parallel_for.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"

namespace screwdem {

struct LevelSet::Impl {
  openvdb::FloatGrid::Ptr grid;
  LevelSetSettings settings;
  LevelSetStats stats;
  std::string key;
};

namespace {

using Clock = std::chrono::steady_clock;

// bump when the meaning of a cached grid changes (settings, conversion)
constexpr std::int64_t kFormatVersion = 1;
constexpr const char* kGridName = "level_set";
// about 5 GB of float voxels: a bigger band is a mistake (units, voxel size)
constexpr double kMaxVoxels = 1e9;

// metadata names stored on every grid screwdem writes
constexpr const char* kMetaFormat = "screwdem.format";
constexpr const char* kMetaKey = "screwdem.key";
constexpr const char* kMetaVoxel = "screwdem.voxel_size";
constexpr const char* kMetaExterior = "screwdem.exterior_band";
constexpr const char* kMetaInterior = "screwdem.interior_band";
constexpr const char* kMetaRenormalize = "screwdem.renormalize";
constexpr const char* kMetaExact = "screwdem.exact_band";
constexpr const char* kMetaVertices = "screwdem.vertices";
constexpr const char* kMetaTriangles = "screwdem.triangles";
constexpr const char* kMetaActive = "screwdem.active_voxels";
constexpr const char* kMetaBuildSeconds = "screwdem.build_seconds";

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// openvdb::initialize registers grid and map types; once per process
void ensure_openvdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

std::string format_settings(const LevelSetSettings& s) {
  std::ostringstream o;
  o << "voxel_size = " << s.voxel_size << " m, exterior_band = " << s.exterior_band
    << " m, interior_band = " << s.interior_band
    << " m, renormalize = " << (s.renormalize ? "true" : "false")
    << ", exact_band = " << (s.exact_band ? "true" : "false");
  return o.str();
}

void check_settings(const LevelSetSettings& s, const char* what) {
  const double h = s.voxel_size;
  if (!(h > 0.0) || !std::isfinite(h))
    throw Error(std::string(what) + ": voxel_size must be a positive number of metres, got " +
                std::to_string(h));
  // two voxels is the least a trilinear stencil needs on each side
  if (!(s.exterior_band >= 2 * h) || !std::isfinite(s.exterior_band))
    throw Error(std::string(what) + ": exterior_band must be finite and at least two voxels (" +
                std::to_string(2 * h) + " m), got " + std::to_string(s.exterior_band) +
                " m; it must reach particle radius + skin + overlap");
  if (!(s.interior_band >= 2 * h))
    throw Error(std::string(what) + ": interior_band must be at least two voxels (" +
                std::to_string(2 * h) + " m) or infinite, got " + std::to_string(s.interior_band) +
                " m");
}

// band width in voxel units for OpenVDB; infinity fills the interior
float band_voxels(double band, double voxel_size) {
  if (!std::isfinite(band)) return std::numeric_limits<float>::max();
  return static_cast<float>(band / voxel_size);
}

// the triangle list as OpenVDB's MeshDataAdapter, in index space (voxels)
struct MeshAdapter {
  const TriangleMesh& mesh;
  double inv_voxel;
  std::size_t polygonCount() const { return mesh.triangles.size(); }
  std::size_t pointCount() const { return mesh.vertices.size(); }
  std::size_t vertexCount(std::size_t) const { return 3; }
  void getIndexSpacePoint(std::size_t n, std::size_t v, openvdb::Vec3d& pos) const {
    const Vec3& p = mesh.vertices[mesh.triangles[n][v]];
    pos = openvdb::Vec3d(p.x() * inv_voxel, p.y() * inv_voxel, p.z() * inv_voxel);
  }
};

// triangles sharing an edge with each triangle (CSR), from a sorted edge list
struct EdgeNeighbours {
  std::vector<std::uint32_t> start, list;
  explicit EdgeNeighbours(const TriangleMesh& mesh) {
    // (lower vertex, upper vertex, triangle) for every edge, grouped by sorting
    std::vector<std::array<std::uint32_t, 3>> edges;
    edges.reserve(3 * mesh.size());
    for (std::uint32_t t = 0; t < mesh.size(); ++t) {
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
        edges.push_back({std::min(a, b), std::max(a, b), t});
      }
    }
    std::sort(edges.begin(), edges.end());
    std::vector<std::uint32_t> count(mesh.size() + 1, 0);
    auto for_pairs = [&](auto&& visit) {
      for (std::size_t g = 0; g < edges.size();) {
        std::size_t e = g;
        while (e < edges.size() && edges[e][0] == edges[g][0] && edges[e][1] == edges[g][1]) ++e;
        for (std::size_t x = g; x < e; ++x)
          for (std::size_t y = g; y < e; ++y)
            if (edges[x][2] != edges[y][2]) visit(edges[x][2], edges[y][2]);
        g = e;
      }
    };
    for_pairs([&](std::uint32_t t, std::uint32_t) { ++count[t + 1]; });
    for (std::size_t t = 0; t < mesh.size(); ++t) count[t + 1] += count[t];
    start = count;
    list.resize(count.back());
    for_pairs([&](std::uint32_t t, std::uint32_t u) { list[count[t]++] = u; });
  }
};

// exact distances for the band: from OpenVDB's nearest-triangle guesses of a
// voxel and its six neighbours, walk across edges while a triangle is nearer
void exact_band_distances(openvdb::FloatGrid& grid, const openvdb::Int32Grid& index,
                          const MeshAdapter& mesh) {
  const EdgeNeighbours neighbours(mesh.mesh);
  const double h = grid.transform().voxelSize()[0];
  using LeafManager = openvdb::tree::LeafManager<openvdb::FloatTree>;
  LeafManager leaves(grid.tree());
  tbb::parallel_for(leaves.leafRange(), [&](const LeafManager::LeafRange& range) {
    auto guesses = index.getConstAccessor();
    std::vector<std::int32_t> start;
    for (auto leaf = range.begin(); leaf; ++leaf) {
      for (auto it = leaf->beginValueOn(); it; ++it) {
        const openvdb::Coord ijk = it.getCoord();
        const openvdb::Vec3d q(ijk.x(), ijk.y(), ijk.z());
        auto dist2 = [&](std::uint32_t t) {
          openvdb::Vec3d a, b, c, uvw;
          mesh.getIndexSpacePoint(t, 0, a);
          mesh.getIndexSpacePoint(t, 1, b);
          mesh.getIndexSpacePoint(t, 2, c);
          return (q - openvdb::math::closestPointOnTriangleToPoint(a, c, b, q, uvw)).lengthSqr();
        };
        // the guesses here and at the face neighbours
        double best = std::numeric_limits<double>::max();
        std::uint32_t nearest = 0;
        for (int n = -1; n < 6; ++n) {
          std::int32_t t = -1;
          const openvdb::Coord at = n < 0 ? ijk : ijk + openvdb::util::COORD_OFFSETS[n];
          if (!guesses.probeValue(at, t) || t < 0 || std::size_t(t) >= mesh.polygonCount())
            continue;
          const double d = dist2(std::uint32_t(t));
          if (d < best) best = d, nearest = std::uint32_t(t);
        }
        if (best == std::numeric_limits<double>::max()) continue;
        // downhill across edges
        for (bool moved = true; moved;) {
          moved = false;
          const std::uint32_t from = nearest;
          for (std::uint32_t k = neighbours.start[from]; k < neighbours.start[from + 1]; ++k) {
            const double d = dist2(neighbours.list[k]);
            if (d < best) best = d, nearest = neighbours.list[k], moved = true;
          }
        }
        // an exact distance is never larger than OpenVDB's; keep its sign
        const auto exact = static_cast<float>(std::sqrt(best) * h);
        const float old = it.getValue();
        if (exact < std::abs(old)) it.setValue(old < 0 ? -exact : exact);
      }
    }
  });
}

void check_mesh(const TriangleMesh& mesh, double voxel_size) {
  if (mesh.triangles.empty() || mesh.vertices.empty())
    throw Error("level set: the mesh has no triangles; a wall mesh must be a closed surface");
  Aabb box;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3& v = mesh.vertices[i];
    if (!v.allFinite())
      throw Error("level set: mesh vertex " + std::to_string(i) + " is not finite");
    box.include(v);
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      if (mesh.triangles[t][k] >= mesh.vertices.size())
        throw Error("level set: triangle " + std::to_string(t) + " indexes vertex " +
                    std::to_string(mesh.triangles[t][k]) + " of " +
                    std::to_string(mesh.vertices.size()));
    }
  }
  // index coordinates are 32-bit integers
  const double extent = std::max(box.lo.cwiseAbs().maxCoeff(), box.hi.cwiseAbs().maxCoeff());
  if (extent / voxel_size > 1e9) {
    char why[160];
    std::snprintf(why, sizeof why,
                  "level set: the mesh reaches %.4g m from the origin, too far for voxels of "
                  "%.4g m; is the mesh in metres?",
                  extent, voxel_size);
    throw Error(why);
  }
}

// refuse a band that would not fit in memory before OpenVDB tries
void check_voxel_count(double area, double band, double voxel_size, const char* what) {
  const double voxels = area * band / (voxel_size * voxel_size * voxel_size);
  if (voxels > kMaxVoxels) {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "%s: the band would hold about %.3g voxels (%.3g GB), more than %.3g: use a "
                  "coarser voxel_size, narrower bands, or check that the mesh is in metres "
                  "(surface %.3g m^2)",
                  what, voxels, voxels * 5e-9, kMaxVoxels, area);
    throw Error(buf);
  }
}

double surface_area(const TriangleMesh& mesh) {
  double area = 0;
  for (std::size_t t = 0; t < mesh.size(); ++t)
    area +=
        0.5 *
        (mesh.corner(t, 1) - mesh.corner(t, 0)).cross(mesh.corner(t, 2) - mesh.corner(t, 0)).norm();
  return area;
}

// the width of band the voxel estimate counts: both sides, a filled interior as the box
double counted_band(const LevelSetSettings& s, const Aabb& box, double area) {
  if (std::isfinite(s.interior_band)) return s.exterior_band + s.interior_band;
  return s.exterior_band + box.volume() / std::max(area, 1e-300);
}

void put_settings_meta(openvdb::FloatGrid& grid, const LevelSetSettings& s) {
  grid.insertMeta(kMetaFormat, openvdb::Int64Metadata(kFormatVersion));
  grid.insertMeta(kMetaVoxel, openvdb::DoubleMetadata(s.voxel_size));
  grid.insertMeta(kMetaExterior, openvdb::DoubleMetadata(s.exterior_band));
  grid.insertMeta(kMetaInterior, openvdb::DoubleMetadata(s.interior_band));
  grid.insertMeta(kMetaRenormalize, openvdb::BoolMetadata(s.renormalize));
  grid.insertMeta(kMetaExact, openvdb::BoolMetadata(s.exact_band));
}

// finish a new grid: name, metadata, stats
std::shared_ptr<LevelSet::Impl> wrap_built(openvdb::FloatGrid::Ptr grid, const LevelSetSettings& s,
                                           double seconds) {
  grid->setName(kGridName);
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  put_settings_meta(*grid, s);
  grid->insertMeta(kMetaActive, openvdb::Int64Metadata(std::int64_t(grid->activeVoxelCount())));
  grid->insertMeta(kMetaBuildSeconds, openvdb::DoubleMetadata(seconds));
  auto impl = std::make_shared<LevelSet::Impl>();
  impl->grid = std::move(grid);
  impl->settings = s;
  impl->stats.source = LevelSetStats::Source::built;
  impl->stats.build_seconds = seconds;
  impl->stats.memory_bytes = impl->grid->memUsage();
  impl->stats.active_voxels = impl->grid->activeVoxelCount();
  return impl;
}

template <typename T, typename Meta>
bool read_meta(const openvdb::GridBase& grid, const char* name, T& out) {
  const auto meta = grid.getMetadata<Meta>(name);
  if (!meta) return false;
  out = meta->value();
  return true;
}

// the grid of a .vdb file, checked to be a level set screwdem can sample
std::shared_ptr<LevelSet::Impl> read_grid(const std::string& path) {
  ensure_openvdb();
  const auto start = Clock::now();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw Error("level-set file " + path + " does not exist or is not a file");
  openvdb::GridPtrVecPtr grids;
  try {
    openvdb::io::File file(path);
    file.open(/*delayLoad=*/false);  // delayed loading would read leaves lazily, unsafely
    grids = file.getGrids();
    file.close();
  } catch (const std::exception& e) {
    throw Error("level-set file " + path + " cannot be read (" + e.what() +
                "): it is truncated or not a .vdb file; delete it so it is rebuilt");
  }
  openvdb::FloatGrid::Ptr grid;
  for (const auto& g : *grids) {
    if (auto f = openvdb::gridPtrCast<openvdb::FloatGrid>(g);
        f && f->getGridClass() == openvdb::GRID_LEVEL_SET) {
      grid = f;
      break;
    }
  }
  if (!grid)
    throw Error("level-set file " + path + " holds no float level-set grid (" +
                std::to_string(grids->size()) + " grids)");

  // screwdem samples uniform, axis-aligned voxels only
  const auto& xform = grid->transform();
  if (xform.mapType() != openvdb::math::UniformScaleMap::mapType() &&
      xform.mapType() != openvdb::math::UniformScaleTranslateMap::mapType())
    throw Error("level-set file " + path + ": grid transform is " + xform.mapType() +
                ", expected uniform axis-aligned voxels");

  // a tree cut short on disk must not pass as a smaller band
  std::int64_t active = -1;
  if (read_meta<std::int64_t, openvdb::Int64Metadata>(*grid, kMetaActive, active) &&
      active != std::int64_t(grid->activeVoxelCount()))
    throw Error(
        "level-set file " + path + " is corrupt: " + std::to_string(grid->activeVoxelCount()) +
        " active voxels, metadata says " + std::to_string(active) + "; delete it so it is rebuilt");

  // settings from metadata; files from elsewhere get them from the grid
  auto impl = std::make_shared<LevelSet::Impl>();
  LevelSetSettings& s = impl->settings;
  s.voxel_size = xform.voxelSize()[0];
  s.exterior_band = grid->background();
  s.interior_band = grid->background();
  s.renormalize = true;
  double voxel = 0;
  if (read_meta<double, openvdb::DoubleMetadata>(*grid, kMetaVoxel, voxel) &&
      std::abs(voxel - s.voxel_size) > 1e-6 * voxel)
    throw Error("level-set file " + path + ": voxel size metadata " + std::to_string(voxel) +
                " m does not match the grid transform " + std::to_string(s.voxel_size) + " m");
  read_meta<double, openvdb::DoubleMetadata>(*grid, kMetaExterior, s.exterior_band);
  read_meta<double, openvdb::DoubleMetadata>(*grid, kMetaInterior, s.interior_band);
  read_meta<bool, openvdb::BoolMetadata>(*grid, kMetaRenormalize, s.renormalize);
  if (!read_meta<bool, openvdb::BoolMetadata>(*grid, kMetaExact, s.exact_band))
    s.exact_band = false;
  read_meta<std::string, openvdb::StringMetadata>(*grid, kMetaKey, impl->key);
  impl->grid = grid;
  impl->stats.source = LevelSetStats::Source::file;
  impl->stats.read_seconds = seconds_since(start);
  impl->stats.memory_bytes = grid->memUsage();
  impl->stats.active_voxels = grid->activeVoxelCount();
  impl->stats.file = path;
  return impl;
}

// openvdb::io::File::write does not look at its stream after writing, so a
// full disk would leave a cut file to be renamed into place. The same
// archive (Archive::write, seekable, as File::write does), to a stream whose
// failure is seen.
class CheckedVdbFile : public openvdb::io::File {
 public:
  using openvdb::io::File::File;
  void write_checked(const openvdb::GridCPtrVec& grids) const {
    errno = 0;
    std::ofstream out(filename(), std::ios::binary | std::ios::trunc);
    if (out) openvdb::io::Archive::write(out, grids, /*seekable=*/true);
    if (out) out.flush();
    const int code = errno;
    if (out) out.close();
    if (!out)
      throw Error(filename() + ": cannot write: " +
                  (code != 0 ? system_reason(code) : std::string("the write failed")));
  }
};

void write_grid(const openvdb::FloatGrid& grid, const std::string& path) {
  ensure_openvdb();
  // write beside the target, sync, then rename: readers never see half a file
  static std::atomic<unsigned> counter{0};
  const std::string tmp =
      path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter.fetch_add(1));
  try {
    CheckedVdbFile file(tmp);
    // active-mask compression drops the inactive values; blosc is fast where present
    std::uint32_t compression = openvdb::io::COMPRESS_ACTIVE_MASK;
    if (openvdb::io::Archive::hasBloscCompression()) compression |= openvdb::io::COMPRESS_BLOSC;
    file.setCompression(compression);
    openvdb::GridCPtrVec grids{grid.copyGrid()};
    file.write_checked(grids);
    sync_and_rename(tmp, path);
  } catch (const std::exception& e) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw Error("cannot write level-set file " + path + " (" + e.what() +
                "); check that the folder exists and is writable, and the free space");
  }
}

// FNV-1a, 64 bit, over raw bytes
struct Fnv1a {
  std::uint64_t h = 1469598103934665603ull;
  void add(const void* data, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= b[i];
      h *= 1099511628211ull;
    }
  }
  template <typename T>
  void add_value(const T& v) {
    add(&v, sizeof v);
  }
};

std::string hex16(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

// why a cache file cannot stand for this mesh and these settings; empty if it can
std::string cache_mismatch(const LevelSet::Impl& got, const std::string& key,
                           const TriangleMesh& mesh, const LevelSetSettings& s) {
  const openvdb::FloatGrid& g = *got.grid;
  std::int64_t format = 0, vertices = -1, triangles = -1;
  read_meta<std::int64_t, openvdb::Int64Metadata>(g, kMetaFormat, format);
  read_meta<std::int64_t, openvdb::Int64Metadata>(g, kMetaVertices, vertices);
  read_meta<std::int64_t, openvdb::Int64Metadata>(g, kMetaTriangles, triangles);
  if (format != kFormatVersion)
    return "format " + std::to_string(format) + ", expected " + std::to_string(kFormatVersion);
  if (got.key != key) return "key " + got.key + ", expected " + key;
  if (vertices != std::int64_t(mesh.vertices.size()) ||
      triangles != std::int64_t(mesh.triangles.size()))
    return "mesh of " + std::to_string(vertices) + " vertices and " + std::to_string(triangles) +
           " triangles, expected " + std::to_string(mesh.vertices.size()) + " and " +
           std::to_string(mesh.triangles.size());
  const LevelSetSettings& c = got.settings;
  if (c.voxel_size != s.voxel_size || c.exterior_band != s.exterior_band ||
      c.interior_band != s.interior_band || c.renormalize != s.renormalize ||
      c.exact_band != s.exact_band)
    return "settings " + format_settings(c) + ", expected " + format_settings(s);
  return {};
}

}  // namespace

// ---- building ----

LevelSet::LevelSet(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

LevelSet LevelSet::from_mesh(const TriangleMesh& mesh, const LevelSetSettings& settings) {
  check_settings(settings, "level set");
  check_mesh(mesh, settings.voxel_size);
  {
    Aabb box;
    for (const Vec3& v : mesh.vertices) box.include(v);
    const double area = surface_area(mesh);
    check_voxel_count(area, counted_band(settings, box, area), settings.voxel_size, "level set");
  }
  ensure_openvdb();
  const auto start = Clock::now();
  const double h = settings.voxel_size;
  const auto xform = openvdb::math::Transform::createLinearTransform(h);
  const int flags = settings.renormalize ? 0 : openvdb::tools::DISABLE_RENORMALIZATION;
  const bool exact = settings.exact_band && !settings.renormalize;
  const MeshAdapter adapter{mesh, 1.0 / h};
  openvdb::Int32Grid nearest_triangle;
  auto grid = openvdb::tools::meshToVolume<openvdb::FloatGrid>(
      adapter, *xform, band_voxels(settings.exterior_band, h),
      band_voxels(settings.interior_band, h), flags, exact ? &nearest_triangle : nullptr);
  if (exact) exact_band_distances(*grid, nearest_triangle, adapter);
  if (grid->activeVoxelCount() == 0)
    throw Error("level set: the mesh of " + std::to_string(mesh.size()) +
                " triangles gave no voxels at voxel_size = " + std::to_string(h) +
                " m; is it in metres and larger than a voxel?");
  auto impl = wrap_built(grid, settings, seconds_since(start));
  impl->key = level_set_key(mesh, settings);
  impl->grid->insertMeta(kMetaKey, openvdb::StringMetadata(impl->key));
  impl->grid->insertMeta(kMetaVertices, openvdb::Int64Metadata(std::int64_t(mesh.vertices.size())));
  impl->grid->insertMeta(kMetaTriangles,
                         openvdb::Int64Metadata(std::int64_t(mesh.triangles.size())));
  return LevelSet(impl);
}

LevelSet LevelSet::sphere(const Vec3& centre, double radius, const LevelSetSettings& settings) {
  check_settings(settings, "level-set sphere");
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw Error("level-set sphere: radius must be positive, got " + std::to_string(radius));
  check_voxel_count(4 * M_PI * radius * radius, 2 * settings.exterior_band, settings.voxel_size,
                    "level-set sphere");
  ensure_openvdb();
  const auto start = Clock::now();
  LevelSetSettings s = settings;
  const double band =
      std::isfinite(s.interior_band) ? std::max(s.exterior_band, s.interior_band) : s.exterior_band;
  s.exterior_band = s.interior_band = band;
  s.renormalize = false;
  const auto half_width = static_cast<float>(band / s.voxel_size);
  auto grid = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(
      static_cast<float>(radius),
      openvdb::Vec3f(float(centre.x()), float(centre.y()), float(centre.z())),
      static_cast<float>(s.voxel_size), half_width);
  // createLevelSetSphere works in float: keep the voxel and band it holds
  s.voxel_size = grid->transform().voxelSize()[0];
  s.exterior_band = s.interior_band = grid->background();
  return LevelSet(wrap_built(grid, s, seconds_since(start)));
}

LevelSet LevelSet::from_function(const std::function<double(const Vec3&)>& sdf, const Aabb& box,
                                 const LevelSetSettings& settings) {
  check_settings(settings, "level set from a function");
  if (box.empty() || !box.lo.allFinite() || !box.hi.allFinite())
    throw Error("level set from a function: the box must be finite and not empty");
  if (!std::isfinite(settings.interior_band))
    throw Error("level set from a function: interior_band must be finite");
  if (box.volume() / std::pow(settings.voxel_size, 3) > kMaxVoxels)
    throw Error(
        "level set from a function: the box holds more than 1e9 voxels; use a smaller "
        "box or a coarser voxel_size");
  ensure_openvdb();
  const auto start = Clock::now();
  const double h = settings.voxel_size;
  const auto ext = static_cast<float>(settings.exterior_band);
  const auto in = static_cast<float>(settings.interior_band);
  auto grid = openvdb::FloatGrid::create(ext);
  grid->setTransform(openvdb::math::Transform::createLinearTransform(h));
  // keep the voxels whose distance lies inside the bands
  const openvdb::Coord lo(int(std::ceil(box.lo.x() / h)), int(std::ceil(box.lo.y() / h)),
                          int(std::ceil(box.lo.z() / h)));
  const openvdb::Coord hi(int(std::floor(box.hi.x() / h)), int(std::floor(box.hi.y() / h)),
                          int(std::floor(box.hi.z() / h)));
  auto acc = grid->getAccessor();
  for (int i = lo.x(); i <= hi.x(); ++i) {
    for (int j = lo.y(); j <= hi.y(); ++j) {
      for (int k = lo.z(); k <= hi.z(); ++k) {
        const auto d = static_cast<float>(sdf(Vec3(i * h, j * h, k * h)));
        if (d < ext && d > -in) acc.setValueOn(openvdb::Coord(i, j, k), d);
      }
    }
  }
  // signs of the tiles and inactive voxels from their active neighbours
  openvdb::tools::signedFloodFillWithValues(grid->tree(), ext, -in);
  if (grid->activeVoxelCount() == 0)
    throw Error("level set from a function: no voxel of the box lies within the bands");
  return LevelSet(wrap_built(grid, settings, seconds_since(start)));
}

// ---- files ----

LevelSet LevelSet::load(const std::string& path) { return LevelSet(read_grid(path)); }

void LevelSet::save(const std::string& path) const { write_grid(*impl_->grid, path); }

// ---- queries ----

const LevelSetSettings& LevelSet::settings() const { return impl_->settings; }
const LevelSetStats& LevelSet::stats() const { return impl_->stats; }
const std::string& LevelSet::key() const { return impl_->key; }
std::shared_ptr<const void> LevelSet::vdb_grid() const { return impl_->grid; }

Aabb LevelSet::active_bounds() const {
  const openvdb::CoordBBox b = impl_->grid->evalActiveVoxelBoundingBox();
  if (b.empty()) return Aabb{};
  const auto lo = impl_->grid->indexToWorld(b.min().asVec3d());
  const auto hi = impl_->grid->indexToWorld(b.max().asVec3d());
  return Aabb::from(Vec3(lo.x(), lo.y(), lo.z()), Vec3(hi.x(), hi.y(), hi.z()));
}

std::string LevelSet::describe() const {
  const auto& st = impl_->stats;
  const char* source = st.source == LevelSetStats::Source::built  ? "built"
                       : st.source == LevelSetStats::Source::file ? "read"
                                                                  : "cached";
  std::ostringstream o;
  o << "level set (" << format_settings(impl_->settings) << "): " << st.active_voxels << " voxels, "
    << double(st.memory_bytes) / (1 << 20) << " MiB, " << source;
  if (!st.file.empty()) o << " " << st.file;
  return o.str();
}

// ---- cache ----

std::string level_set_key(const TriangleMesh& mesh, const LevelSetSettings& settings) {
  Fnv1a f;
  const char tag[] = "screwdem level set";
  f.add(tag, sizeof tag);
  f.add_value(kFormatVersion);
  f.add_value(std::uint64_t(mesh.vertices.size()));
  f.add_value(std::uint64_t(mesh.triangles.size()));
  // Vec3 is three packed doubles, the triangles three packed uint32
  static_assert(sizeof(Vec3) == 3 * sizeof(double));
  static_assert(sizeof(mesh.triangles[0]) == 3 * sizeof(std::uint32_t));
  f.add(mesh.vertices.data(), mesh.vertices.size() * sizeof(Vec3));
  f.add(mesh.triangles.data(), mesh.triangles.size() * sizeof(mesh.triangles[0]));
  f.add_value(settings.voxel_size);
  f.add_value(settings.exterior_band);
  f.add_value(settings.interior_band);
  f.add_value(static_cast<unsigned char>(settings.renormalize));
  f.add_value(static_cast<unsigned char>(settings.exact_band));
  return hex16(f.h);
}

LevelSet load_or_build(const TriangleMesh& mesh, const LevelSetSettings& settings,
                       const std::string& cache_dir) {
  check_settings(settings, "level-set cache");
  const std::string key = level_set_key(mesh, settings);
  const std::string path =
      (std::filesystem::path(cache_dir) / ("levelset-" + key + ".vdb")).string();

  // a file that exists is used only if it reads and matches
  std::string warning;
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) {
    try {
      auto impl = read_grid(path);
      const std::string why = cache_mismatch(*impl, key, mesh, settings);
      if (why.empty()) {
        impl->stats.source = LevelSetStats::Source::cache;
        return LevelSet(impl);
      }
      warning = "level-set cache " + path + " does not match (" + why + "); rebuilding it";
    } catch (const Error& e) {
      warning = std::string(e.what()) + "; rebuilding it";
    }
    std::fprintf(stderr, "warning: %s\n", warning.c_str());
  }

  // build, then keep it for next time
  LevelSet built = LevelSet::from_mesh(mesh, settings);
  auto impl = std::make_shared<LevelSet::Impl>(*built.impl_);
  impl->stats.warning = warning;
  try {
    std::filesystem::create_directories(cache_dir);
    write_grid(*impl->grid, path);
    impl->stats.file = path;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "warning: level-set cache not written: %s\n", e.what());
  }
  return LevelSet(impl);
}

}  // namespace screwdem
