// Verlet lists of possible contacts and the tangential history they carry.
#pragma once

#include <cstdint>
#include <vector>

#include "core/vec3.h"

namespace screwdem {

/// The half Verlet list of particle pairs: partners of i are
/// partner[offset[i] .. offset[i+1]), all with index > i. history holds the
/// tangential displacement of i relative to its partner, m (empty when the
/// scene has no friction). Written by the neighbours stage; history by forces.
struct PairList {
  std::vector<std::uint32_t> offset;   ///< size N + 1
  std::vector<std::uint32_t> partner;  ///< size P
  std::vector<Vec3> history;           ///< size P or 0, m
};

/// Wall parts each particle may touch: part[offset[i] .. offset[i+1]) index
/// Scene-wide part numbers (see WallPartTable), history as for PairList.
struct WallList {
  std::vector<std::uint32_t> offset;  ///< size N + 1
  std::vector<std::uint32_t> part;    ///< size W
  std::vector<Vec3> history;          ///< size W or 0, m
  /// Skipped wall queries ([neighbours] wall_free_travel): where the
  /// particle was in the part's body frame at its last miss (m) and how far
  /// it may move from there before it could touch the part (m; 0: query
  /// next step). Size W or 0: a rebuild carries them by particle and part
  /// (a room bounds the distance to the part, whatever the lists); a
  /// checkpoint does not keep them, and the forces then fill them again.
  std::vector<Vec3> anchor;
  std::vector<double> free_travel;
};

/// Tangential histories lifted out of the lists, keyed by particle ids, so
/// they survive reordering, removal and insertion of particles.
struct HistoryCarry {
  std::vector<std::uint64_t> pair_keys;  ///< (min id << 32) | max id, sorted
  /// pair_values: the history of the lower id's particle against the higher's
  std::vector<Vec3> pair_values;
  std::vector<std::uint64_t> wall_keys;  ///< (id << 32) | part, sorted
  std::vector<Vec3> wall_values;
  bool empty() const { return pair_keys.empty() && wall_keys.empty(); }
  void clear() {
    pair_keys.clear();
    pair_values.clear();
    wall_keys.clear();
    wall_values.clear();
  }
};

inline std::uint64_t pair_key(std::uint64_t id_a, std::uint64_t id_b) {
  return id_a < id_b ? (id_a << 32) | id_b : (id_b << 32) | id_a;
}
inline std::uint64_t wall_key(std::uint64_t id, std::uint32_t part) { return (id << 32) | part; }

}  // namespace screwdem
