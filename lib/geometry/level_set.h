// Narrow-band signed distance fields of wall meshes (OpenVDB level sets):
// build from a TriangleMesh, save and load .vdb files, and a cache keyed by a
// hash of the mesh and the settings so a scene does not rebuild an unchanged
// grid. OpenVDB stays inside geometry/*.cpp: this header only names it.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "core/aabb.h"
#include "core/vec3.h"
#include "core/triangle_mesh.h"

namespace screwdem {

/// How a mesh becomes a level set. Band widths are in metres and are turned
/// into voxel units (band / voxel_size) for OpenVDB.
struct LevelSetSettings {
  /// Edge of a voxel, world units (m). A blade must be well thicker than
  /// this or its inside reads as outside (0.1 mm for the 2 mm blades).
  double voxel_size = 1e-4;
  /// Width of the band outside the surface where distances are kept, world
  /// units (m). A contact reads the field at the sphere centre, so this must
  /// reach particle radius + neighbour skin + largest overlap plus two voxels
  /// for the interpolation stencil (2 + 0.4 + 0.1 mm + 0.2 mm in the study),
  /// or contacts vanish; beyond it the field holds +exterior_band.
  double exterior_band = 3e-3;
  /// Width of the band inside the solid, world units (m); deeper points read
  /// -interior_band (inside, depth unknown). Infinity fills the interior.
  double interior_band = 1e-3;
  /// OpenVDB's final renormalisation pass, which smooths bumps of
  /// overlapping or self-intersecting parts but also moves the values near
  /// the surface and sharp edges by a fraction of a voxel. False passes
  /// DISABLE_RENORMALIZATION (the right choice for clean, watertight meshes
  /// such as the generated screws).
  bool renormalize = false;
  /// Recompute every band voxel as the exact distance to its nearest
  /// triangle, found by walking across triangle edges from OpenVDB's guess.
  /// OpenVDB widens the band by taking the nearest triangle of a neighbouring
  /// voxel, which is off by up to 0.2 voxel (normals by up to 10 degrees) a
  /// few voxels from the surface; the walk leaves only float rounding, for
  /// about half the conversion time again. Applies only without renormalize.
  bool exact_band = true;
};

/// Where a level set came from and what it costs.
struct LevelSetStats {
  enum class Source { built, file, cache };
  Source source = Source::built;
  double build_seconds = 0;         ///< wall time of the conversion, s (0 when read from a file)
  double read_seconds = 0;          ///< wall time of reading the .vdb file, s (0 when built)
  std::uint64_t memory_bytes = 0;   ///< memory of the grid's tree (OpenVDB memUsage), bytes
  std::uint64_t active_voxels = 0;  ///< voxels holding a distance (the narrow band)
  std::string file;                 ///< .vdb file read or written, empty if none
  std::string warning;  ///< why a cache file was not used, empty if it was or none existed
};

/// An immutable narrow-band signed distance field: negative inside the solid,
/// world units (m), voxel centres at integer multiples of the voxel size.
/// Copies share the grid; all const functions are thread-safe.
class LevelSet {
 public:
  /// Converts a closed mesh (m) with OpenVDB meshToVolume. The sign comes
  /// from flood filling the exterior, so the mesh must be watertight; the
  /// orientation of its triangles does not matter. Throws Error for an empty
  /// mesh, bad indices, non-finite vertices or bad settings.
  static LevelSet from_mesh(const TriangleMesh& mesh, const LevelSetSettings& settings);
  /// An exact sphere (OpenVDB createLevelSetSphere) of `radius` (m) about
  /// `centre` (m), with a band of max(exterior_band, interior_band) (m) on
  /// both sides; `renormalize` is ignored. For tests and references.
  static LevelSet sphere(const Vec3& centre, double radius, const LevelSetSettings& settings);
  /// Samples a signed distance function (m -> m, negative inside) at every
  /// voxel centre of `box` (m) and keeps the narrow band. The box must contain
  /// the surface plus the bands; cost grows with the box volume. For tests.
  static LevelSet from_function(const std::function<double(const Vec3&)>& sdf, const Aabb& box,
                                const LevelSetSettings& settings);
  /// Reads a grid written by save(). Throws Error naming the file if it is
  /// missing, truncated, corrupt or holds no level set.
  static LevelSet load(const std::string& path);
  /// Writes the grid with its settings and key as metadata to `path` (.vdb),
  /// atomically (a temporary file renamed). Throws Error if that fails.
  void save(const std::string& path) const;

  const LevelSetSettings& settings() const;
  const LevelSetStats& stats() const;
  /// Hash of the mesh and settings it was built from, 16 hex digits (empty
  /// for spheres and functions); the cache file name contains it.
  const std::string& key() const;
  /// Box of the active voxels (the surface and its bands), world units (m).
  Aabb active_bounds() const;
  /// A one-line summary: voxel size, bands, voxels, memory, source.
  std::string describe() const;

  /// The grid, an `openvdb::FloatGrid` behind an opaque pointer, for the
  /// geometry/*.cpp files that include OpenVDB (level_set_shape.cpp).
  std::shared_ptr<const void> vdb_grid() const;

  struct Impl;

 private:
  explicit LevelSet(std::shared_ptr<const Impl> impl);
  friend LevelSet load_or_build(const TriangleMesh&, const LevelSetSettings&, const std::string&);
  std::shared_ptr<const Impl> impl_;
};

/// The cache key of a mesh and settings: FNV-1a (64 bit) over the raw vertex
/// and triangle arrays, the settings and a format version, 16 hex digits.
std::string level_set_key(const TriangleMesh& mesh, const LevelSetSettings& settings);

/// The level set of `mesh` from `cache_dir`/levelset-<key>.vdb when that file
/// exists and its metadata (key, settings, mesh size) match; otherwise built
/// and written there (the folder is created). A file that cannot be read or
/// does not match is rebuilt with a warning on stderr, also kept in
/// stats().warning; stats().source tells which happened. A cache that cannot
/// be written only warns. Safe to call from several threads or processes.
LevelSet load_or_build(const TriangleMesh& mesh, const LevelSetSettings& settings,
                       const std::string& cache_dir);

}  // namespace screwdem
