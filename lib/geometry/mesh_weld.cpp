// Exact-position weld: a hash of the coordinates' bits.
#include "geometry/mesh_weld.h"

#include <array>
#include <bit>
#include <string>
#include <unordered_map>

#include "core/error.h"

namespace screwdem {
namespace {

// a position as a hashable key; adding 0.0 turns -0 into +0
struct PositionKey {
  std::array<std::uint64_t, 3> bits;
  bool operator==(const PositionKey&) const = default;
};

struct PositionHash {
  std::size_t operator()(const PositionKey& k) const {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (std::uint64_t b : k.bits) {
      h ^= b + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
      h *= 0x100000001b3ull;
    }
    return static_cast<std::size_t>(h ^ (h >> 32));
  }
};

PositionKey key_of(const Vec3& v) {
  return {std::bit_cast<std::uint64_t>(v.x() + 0.0), std::bit_cast<std::uint64_t>(v.y() + 0.0),
          std::bit_cast<std::uint64_t>(v.z() + 0.0)};
}

}  // namespace

std::vector<std::uint32_t> position_ids(const std::vector<Vec3>& vertices, std::size_t& distinct) {
  std::unordered_map<PositionKey, std::uint32_t, PositionHash> ids;
  ids.reserve(vertices.size());
  std::vector<std::uint32_t> out(vertices.size());
  for (std::size_t v = 0; v < vertices.size(); ++v)
    out[v] =
        ids.try_emplace(key_of(vertices[v]), static_cast<std::uint32_t>(ids.size())).first->second;
  distinct = ids.size();
  return out;
}

TriangleMesh weld_exact(const TriangleMesh& mesh) {
  std::size_t distinct = 0;
  const std::vector<std::uint32_t> ids = position_ids(mesh.vertices, distinct);

  // the first vertex at each position stands for all of them
  TriangleMesh out;
  out.vertices.resize(distinct);
  std::vector<bool> seen(distinct, false);
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v)
    if (!seen[ids[v]]) seen[ids[v]] = true, out.vertices[ids[v]] = mesh.vertices[v];

  out.triangles.reserve(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    std::array<std::uint32_t, 3> tri{};
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t i = mesh.triangles[t][k];
      if (i >= mesh.vertices.size())
        throw Error("weld: triangle " + std::to_string(t) + " refers to vertex " +
                    std::to_string(i) + " but the mesh has " +
                    std::to_string(mesh.vertices.size()) + " vertices");
      tri[k] = ids[i];
    }
    out.triangles.push_back(tri);
  }
  return out;
}

}  // namespace screwdem
