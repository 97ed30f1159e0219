// Level sets of meshes: conversion settings and stats, errors, .vdb files
// (round trip, truncated and foreign files) and the cache keyed by mesh and
// settings (hit, rebuild on change, rebuild with a warning on a bad file).
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <thread>

#include "core/error.h"
#include "geometry/level_set.h"
#include "geometry/level_set_shape.h"
#include "disk_support.h"
#include "level_set_support.h"

using namespace screwdem;
namespace fs = std::filesystem;

namespace {

// OpenVDB reads a block size from a truncated file and asks for that much
// memory. A release build gets std::bad_alloc, which LevelSet::load turns
// into an Error naming the file. AddressSanitizer instead aborts on any
// allocation over 1 TiB, so the truncated-file cases run only without it.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kHugeAllocationsThrow = false;
#else
constexpr bool kHugeAllocationsThrow = true;
#endif

constexpr double kH = 2e-4;  // m, voxel of most tests here (fast to build)

// a 5 mm radius, 20 mm long closed cylinder: small enough to build in a second
TriangleMesh small_cylinder() { return test::capped_cylinder_mesh(-0.01, 0.01, 0.005, 256); }

LevelSetSettings small_settings() {
  LevelSetSettings s;
  s.voxel_size = kH;
  s.exterior_band = 1e-3;
  s.interior_band = 6e-4;
  return s;
}

// a clean folder of its own for one test case under the build tree
std::string scratch(const std::string& name) {
  const fs::path dir = fs::path(SCREWDEM_BINARY_DIR) / "test-level-set" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

// points in and around a box, fixed seed
std::vector<Vec3> points_in(const Aabb& box, int n) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> p(n);
  for (auto& q : p) q = box.lo + Vec3(u(rng), u(rng), u(rng)).cwiseProduct(box.size());
  return p;
}

// every sample of two shapes identical, bit for bit, and how many were hits
int same_samples(const Shape& a, const Shape& b, const std::vector<Vec3>& points) {
  int hits = 0;
  for (const Vec3& p : points) {
    SurfaceSample sa, sb;
    const bool ha = a.sample(p, 1.0, sa), hb = b.sample(p, 1.0, sb);
    REQUIRE(ha == hb);
    if (!ha) continue;
    ++hits;
    REQUIRE(sa.distance == sb.distance);
    REQUIRE(sa.normal == sb.normal);
  }
  return hits;
}

void truncate_file(const std::string& path, std::uintmax_t size) { fs::resize_file(path, size); }

}  // namespace

TEST_CASE("a closed mesh becomes a level set with the requested voxel and bands", "[level_set]") {
  const LevelSetSettings s = small_settings();
  const LevelSet ls = LevelSet::from_mesh(small_cylinder(), s);
  const LevelSetStats& st = ls.stats();
  CHECK(st.source == LevelSetStats::Source::built);
  CHECK(st.build_seconds > 0);
  CHECK(st.memory_bytes > 0);
  CHECK(st.file.empty());
  // the band: (surface area) x (both widths) / voxel volume, within 25 %
  const double area = 2 * M_PI * 0.005 * 0.02 + 2 * M_PI * 0.005 * 0.005;
  const double expected = area * (s.exterior_band + s.interior_band) / std::pow(kH, 3);
  CHECK(double(st.active_voxels) == Approx(expected).epsilon(0.25));
  CHECK(ls.settings().voxel_size == s.voxel_size);
  CHECK(ls.key() == level_set_key(small_cylinder(), s));
  CHECK(ls.key().size() == 16);
  // the active voxels reach the exterior band beyond the surface, to a voxel
  const Aabb b = ls.active_bounds();
  CHECK(b.hi.x() == Approx(0.01 + s.exterior_band).margin(kH));
  CHECK(b.lo.y() == Approx(-0.005 - s.exterior_band).margin(kH));
  CHECK(ls.describe().find("exterior_band = 0.001 m") != std::string::npos);
}

TEST_CASE("bad meshes and settings are refused with the setting named", "[level_set]") {
  const TriangleMesh mesh = small_cylinder();
  LevelSetSettings s = small_settings();
  SECTION("voxel size") {
    s.voxel_size = 0;
    CHECK_THROWS_WITH(LevelSet::from_mesh(mesh, s), Catch::Contains("voxel_size"));
  }
  SECTION("exterior band narrower than the stencil") {
    s.exterior_band = kH;
    CHECK_THROWS_WITH(LevelSet::from_mesh(mesh, s), Catch::Contains("exterior_band"));
  }
  SECTION("empty mesh") {
    CHECK_THROWS_WITH(LevelSet::from_mesh(TriangleMesh{}, s), Catch::Contains("no triangles"));
  }
  SECTION("index out of range") {
    TriangleMesh bad = mesh;
    bad.triangles[3][1] = std::uint32_t(bad.vertices.size());
    CHECK_THROWS_WITH(LevelSet::from_mesh(bad, s), Catch::Contains("triangle 3"));
  }
  SECTION("vertex not finite") {
    TriangleMesh bad = mesh;
    bad.vertices[5].y() = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH(LevelSet::from_mesh(bad, s), Catch::Contains("vertex 5"));
  }
  SECTION("millimetres instead of metres: refused before it fills the memory") {
    TriangleMesh mm = mesh;
    for (auto& v : mm.vertices) v *= 1e3;
    CHECK_THROWS_WITH(LevelSet::from_mesh(mm, s), Catch::Contains("metres"));
  }
}

TEST_CASE("the cache key follows the mesh bytes and every setting", "[level_set]") {
  const TriangleMesh mesh = small_cylinder();
  const LevelSetSettings s = small_settings();
  const std::string key = level_set_key(mesh, s);
  CHECK(level_set_key(mesh, s) == key);
  TriangleMesh moved = mesh;
  moved.vertices[7].x() += 1e-12;
  CHECK(level_set_key(moved, s) != key);
  TriangleMesh turned = mesh;
  std::swap(turned.triangles[0][1], turned.triangles[0][2]);
  CHECK(level_set_key(turned, s) != key);
  LevelSetSettings t = s;
  t.voxel_size *= 1.0000001;
  CHECK(level_set_key(mesh, t) != key);
  t = s;
  t.exterior_band += 1e-9;
  CHECK(level_set_key(mesh, t) != key);
  t = s;
  t.interior_band = std::numeric_limits<double>::infinity();
  CHECK(level_set_key(mesh, t) != key);
  t = s;
  t.renormalize = !t.renormalize;
  CHECK(level_set_key(mesh, t) != key);
  t = s;
  t.exact_band = !t.exact_band;
  CHECK(level_set_key(mesh, t) != key);
}

TEST_CASE("a saved level set loads back with identical values and settings", "[level_set]") {
  const std::string dir = scratch("round-trip");
  const LevelSet built = LevelSet::from_mesh(small_cylinder(), small_settings());
  const std::string path = dir + "/cylinder.vdb";
  built.save(path);
  const LevelSet read = LevelSet::load(path);
  CHECK(read.stats().source == LevelSetStats::Source::file);
  CHECK(read.stats().file == path);
  CHECK(read.stats().active_voxels == built.stats().active_voxels);
  CHECK(read.key() == built.key());
  CHECK(read.settings().voxel_size == built.settings().voxel_size);
  CHECK(read.settings().exterior_band == built.settings().exterior_band);
  CHECK(read.settings().interior_band == built.settings().interior_band);
  CHECK(read.settings().renormalize == built.settings().renormalize);
  CHECK(read.settings().exact_band == built.settings().exact_band);
  const LevelSetShape a(built), b(read);
  const int hits = same_samples(a, b, points_in(a.bounds().grown(1e-3), 20000));
  CHECK(hits > 5000);
}

TEST_CASE("missing, truncated and foreign .vdb files give an Error naming the file",
          "[level_set]") {
  const std::string dir = scratch("bad-files");
  const std::string good = dir + "/good.vdb";
  LevelSet::from_mesh(small_cylinder(), small_settings()).save(good);
  const auto size = fs::file_size(good);

  SECTION("missing") {
    CHECK_THROWS_WITH(LevelSet::load(dir + "/none.vdb"), Catch::Contains("none.vdb"));
  }
  SECTION("truncated at several places") {
    if (!kHugeAllocationsThrow) WARN("skipped under AddressSanitizer (see kHugeAllocationsThrow)");
    for (double keep : {0.9, 0.5, 0.1, 0.01}) {
      if (!kHugeAllocationsThrow) break;
      const std::string cut = dir + "/cut.vdb";
      fs::copy_file(good, cut, fs::copy_options::overwrite_existing);
      truncate_file(cut, std::uintmax_t(keep * double(size)));
      INFO("kept " << keep << " of " << size << " bytes");
      CHECK_THROWS_AS(LevelSet::load(cut), Error);
      CHECK_THROWS_WITH(LevelSet::load(cut), Catch::Contains("cut.vdb"));
    }
  }
  SECTION("not a .vdb file") {
    const std::string text = dir + "/text.vdb";
    std::ofstream(text) << "solid cylinder\nfacet normal 0 0 1\n";
    CHECK_THROWS_WITH(LevelSet::load(text), Catch::Contains("text.vdb"));
  }
  SECTION("bytes flipped inside the tree") {
    const std::string flipped = dir + "/flipped.vdb";
    fs::copy_file(good, flipped, fs::copy_options::overwrite_existing);
    {
      std::fstream f(flipped, std::ios::in | std::ios::out | std::ios::binary);
      f.seekp(std::streamoff(size / 2));
      const std::string junk(64, '\xff');
      f.write(junk.data(), std::streamsize(junk.size()));
    }
    // blosc or the active-voxel count notices; a file that still reads must read as a level set
    try {
      const LevelSet ls = LevelSet::load(flipped);
      CHECK(ls.stats().active_voxels > 0);
    } catch (const Error& e) {
      CHECK(std::string(e.what()).find("flipped.vdb") != std::string::npos);
    }
  }
}

TEST_CASE("the cache reuses an unchanged grid and rebuilds when the settings change",
          "[level_set]") {
  const std::string dir = scratch("cache");
  const TriangleMesh mesh = small_cylinder();
  const LevelSetSettings s = small_settings();

  const LevelSet first = load_or_build(mesh, s, dir);
  CHECK(first.stats().source == LevelSetStats::Source::built);
  CHECK(first.stats().warning.empty());
  CHECK(first.stats().file.find(first.key()) != std::string::npos);
  CHECK(fs::exists(first.stats().file));

  // same mesh and settings: read, not built, same values
  const LevelSet second = load_or_build(mesh, s, dir);
  CHECK(second.stats().source == LevelSetStats::Source::cache);
  CHECK(second.stats().build_seconds == 0);
  CHECK(second.stats().file == first.stats().file);
  CHECK(second.stats().warning.empty());
  const LevelSetShape a(first), b(second);
  CHECK(same_samples(a, b, points_in(a.bounds(), 5000)) > 1000);

  // another voxel size: a new grid in a file of its own
  LevelSetSettings finer = s;
  finer.voxel_size = 1.5e-4;
  const LevelSet third = load_or_build(mesh, finer, dir);
  CHECK(third.stats().source == LevelSetStats::Source::built);
  CHECK(third.stats().file != first.stats().file);
  CHECK(third.settings().voxel_size == finer.voxel_size);
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.path().extension() == ".vdb";
  CHECK(files == 2);

  // a moved vertex is another mesh
  TriangleMesh moved = mesh;
  moved.vertices[0].x() += 1e-4;
  CHECK(load_or_build(moved, s, dir).stats().source == LevelSetStats::Source::built);
}

TEST_CASE("a corrupt or mismatched cache file is rebuilt with a warning, never trusted",
          "[level_set]") {
  const std::string dir = scratch("cache-bad");
  const TriangleMesh mesh = small_cylinder();
  const LevelSetSettings s = small_settings();
  const LevelSet good = load_or_build(mesh, s, dir);
  const std::string path = good.stats().file;
  const LevelSetShape reference(good);
  const auto points = points_in(reference.bounds(), 3000);

  SECTION("truncated") {
    if (!kHugeAllocationsThrow) {
      WARN("skipped under AddressSanitizer (see kHugeAllocationsThrow)");
      return;
    }
    truncate_file(path, fs::file_size(path) / 3);
    const LevelSet again = load_or_build(mesh, s, dir);
    CHECK(again.stats().source == LevelSetStats::Source::built);
    CHECK(again.stats().warning.find("rebuilding") != std::string::npos);
    CHECK(same_samples(reference, LevelSetShape(again), points) > 500);
    // and the rewritten file is good again
    CHECK(load_or_build(mesh, s, dir).stats().source == LevelSetStats::Source::cache);
  }
  SECTION("another grid under this key's name") {
    LevelSetSettings other = s;
    other.exterior_band = 8e-4;
    LevelSet::from_mesh(mesh, other).save(path);
    const LevelSet again = load_or_build(mesh, s, dir);
    CHECK(again.stats().source == LevelSetStats::Source::built);
    CHECK(again.stats().warning.find("does not match") != std::string::npos);
    CHECK(again.settings().exterior_band == s.exterior_band);
  }
  SECTION("a grid of another shape, without a mesh key") {
    LevelSet::sphere(Vec3::Zero(), 0.005, s).save(path);
    const LevelSet again = load_or_build(mesh, s, dir);
    CHECK(again.stats().source == LevelSetStats::Source::built);
    CHECK_FALSE(again.stats().warning.empty());
  }
  SECTION("a cache folder that cannot be written only warns") {
    const std::string blocked = dir + "/not-a-folder";
    std::ofstream(blocked) << "a file where the cache folder should be\n";
    const LevelSet built = load_or_build(mesh, s, blocked + "/cache");
    CHECK(built.stats().source == LevelSetStats::Source::built);
    CHECK(built.stats().file.empty());
  }
}

TEST_CASE("renormalisation and the exact band are options of the conversion", "[level_set]") {
  // OpenVDB alone leaves distance errors of a tenth of a voxel a few voxels
  // out; the exact band brings them to float rounding. Each variant against
  // the exact distance to the mesh's circle (the 256-gon is 3.8e-7 m inside
  // it at most) on the cylinder's side, away from its rims, a voxel and more
  // inside both bands (nearer their ends the clamped values dominate).
  const TriangleMesh mesh = small_cylinder();
  LevelSetSettings s = small_settings();
  s.exact_band = false;
  const LevelSet raw = LevelSet::from_mesh(mesh, s);
  s.renormalize = true;
  const LevelSet renormalised = LevelSet::from_mesh(mesh, s);
  CHECK(renormalised.settings().renormalize);
  s.renormalize = false;
  s.exact_band = true;
  const LevelSet exact = LevelSet::from_mesh(mesh, s);
  const LevelSetShape a(raw), b(renormalised), e(exact);
  double raw_error = 0, renormalised_error = 0, exact_error = 0, largest_change = 0;
  int sampled = 0, differ = 0;
  for (const Vec3& p : points_in(a.bounds(), 20000)) {
    if (std::abs(p.x()) > 0.008) continue;  // the side only
    const double truth = test::cylinder_sdf(p, -0.01, 0.01, 0.005);
    if (std::abs(truth) > 0.3e-3) continue;  // a voxel and more inside both bands
    SurfaceSample sa, sb, se;
    REQUIRE(a.sample(p, 1, sa));
    REQUIRE(b.sample(p, 1, sb));
    REQUIRE(e.sample(p, 1, se));
    ++sampled;
    raw_error = std::max(raw_error, std::abs(sa.distance - truth));
    renormalised_error = std::max(renormalised_error, std::abs(sb.distance - truth));
    exact_error = std::max(exact_error, std::abs(se.distance - truth));
    largest_change = std::max(largest_change, std::abs(sa.distance - sb.distance));
    differ += sa.distance != sb.distance;
  }
  INFO(sampled << " points within 0.3 mm of the side: largest errors raw " << raw_error / kH
                << ", renormalised " << renormalised_error / kH << ", exact band " << exact_error / kH
                << " voxel");
  REQUIRE(sampled > 1000);
  // measured: 0.018, 0.019 and 0.007 voxel (the exact band's is the
  // trilinear interpolation's, h^2 / (8 R) = 0.005 voxel, and the polygon's)
  CHECK(raw_error < 0.05 * kH);
  CHECK(renormalised_error < 0.05 * kH);
  CHECK(exact_error < 0.01 * kH);
  CHECK(exact_error < 0.5 * raw_error);
  // renormalisation moves the values, but not by more than a voxel
  CHECK(differ > 0);
  CHECK(largest_change < kH);
}

TEST_CASE("a level set sampled from a function matches OpenVDB's sphere", "[level_set]") {
  LevelSetSettings s;
  s.voxel_size = 2e-4;
  s.exterior_band = 1e-3;
  s.interior_band = 1e-3;
  const Vec3 c(0.0004, -0.0002, 0.0001);
  const double radius = 0.004;
  auto sdf = [&](const Vec3& p) { return (p - c).norm() - radius; };
  const LevelSet sampled = LevelSet::from_function(sdf, Aabb::from(c, c).grown(radius + 1.5e-3), s);
  const LevelSet sphere = LevelSet::sphere(c, radius, s);
  CHECK(sampled.key().empty());
  // the same voxels hold the same distances, to float rounding
  const LevelSetShape a(sampled), b(sphere);
  int hits = 0;
  for (const Vec3& p : points_in(b.bounds(), 20000)) {
    SurfaceSample sa, sb;
    const bool ha = a.sample(p, 1.0, sa), hb = b.sample(p, 1.0, sb);
    if (!ha || !hb) continue;
    ++hits;
    CHECK(sa.distance == Approx(sb.distance).margin(1e-8));
  }
  CHECK(hits > 2000);
  CHECK_THROWS_AS(LevelSet::from_function(sdf, Aabb{}, s), Error);
}

TEST_CASE("several threads asking the cache for one grid all get it", "[level_set]") {
  // each builds or reads; files are written under a temporary name and
  // renamed, so no reader sees half a file
  const std::string dir = scratch("cache-threads");
  const TriangleMesh mesh = small_cylinder();
  const LevelSetSettings s = small_settings();
  std::vector<std::uint64_t> voxels(3, 0);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < voxels.size(); ++t)
    threads.emplace_back([&, t] { voxels[t] = load_or_build(mesh, s, dir).stats().active_voxels; });
  for (auto& t : threads) t.join();
  CHECK(voxels[0] > 0);
  CHECK(voxels[1] == voxels[0]);
  CHECK(voxels[2] == voxels[0]);
  CHECK(load_or_build(mesh, s, dir).stats().source == LevelSetStats::Source::cache);
  int leftovers = 0;
  for (const auto& e : fs::directory_iterator(dir)) leftovers += e.path().extension() != ".vdb";
  CHECK(leftovers == 0);
}

TEST_CASE("a level set saved to a full disk fails naming the file and leaves none", "[level_set]") {
  const std::string dir = scratch("full-disk");
  test::SmallDisk disk(fs::path(dir) / "disk", 64 * 1024);
  if (!disk.mounted()) {
    WARN("skipped: " << disk.why());
    return;
  }
  const LevelSet built = LevelSet::from_mesh(small_cylinder(), small_settings());
  const std::string path = (disk.folder() / "cylinder.vdb").string();
  disk.fill();
  CHECK_THROWS_WITH(built.save(path), Catch::Contains("cannot write level-set file " + path) &&
                                          Catch::Contains("No space left on device"));
  CHECK_FALSE(fs::exists(path));
  for (const auto& entry : fs::directory_iterator(disk.folder()))
    CHECK(entry.path().filename() == "filler");
}
