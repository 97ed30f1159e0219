#include "geometry/level_set_shape.h"

#include <openvdb/openvdb.h>

#include <array>
#include <atomic>
#include <cmath>
#include <sstream>

namespace screwdem {
namespace {

using openvdb::Index;
using Tree = openvdb::FloatTree;
using Leaf = Tree::LeafNodeType;                                 // 8^3 voxels
using Node1 = Tree::RootNodeType::ChildNodeType::ChildNodeType;  // 16^3 leaves, 128^3 voxels
constexpr int kLeafMask = ~int(Leaf::DIM - 1);
constexpr int kLocal = int(Leaf::DIM - 1);
static_assert(Leaf::DIM == 8, "the stencil code below assumes 8^3 leaves");
constexpr int kNode1Mask = ~int(Node1::DIM - 1);

// what one thread remembers of one shape: the 2 x 2 x 2 leaves from the one
// holding the last stencil base (a stencil crossing a leaf face reads its
// neighbours), filled as they are needed, and the internal node above them.
// Plain data, so the thread_local needs no constructor or guard.
struct Slot {
  std::uint64_t id;      // shape id, 0 = empty
  int origin[3];         // first voxel of leaf 0
  unsigned filled;       // bit l: leaf l looked up
  const float* data[8];  // leaf l = 4 dx + 2 dy + dz, inactive values too; null: a tile
  float tile[8];         // the tile's value where there is no leaf
  int node1_origin[3];
  const Node1* node1;
};

// a few shapes per thread; the last one used is looked at first
struct SlotCache {
  std::array<Slot, 8> slots;
  unsigned last, next;
};
thread_local SlotCache tls_cache;

std::atomic<std::uint64_t> next_shape_id{1};

Slot& slot_for(std::uint64_t id) {
  SlotCache& c = tls_cache;
  if (c.slots[c.last].id == id) return c.slots[c.last];
  for (unsigned k = 0; k < c.slots.size(); ++k) {
    if (c.slots[k].id == id) {
      c.last = k;
      return c.slots[k];
    }
  }
  // evict round robin; ids are never reused, so a stale slot is never read
  const unsigned k = c.next;
  c.next = (c.next + 1) % c.slots.size();
  c.last = k;
  Slot& s = c.slots[k];
  s.id = id;
  s.filled = 0;
  s.node1 = nullptr;
  return s;
}

// look up leaf l of the slot's block through the tree
void fill_leaf(Slot& s, const Tree& tree, unsigned l) {
  const int dim = int(Leaf::DIM);
  const openvdb::Coord ijk(s.origin[0] + dim * int(l >> 2), s.origin[1] + dim * int((l >> 1) & 1),
                           s.origin[2] + dim * int(l & 1));
  s.filled |= 1u << l;
  s.data[l] = nullptr;
  if (!(s.node1 && (ijk.x() & kNode1Mask) == s.node1_origin[0] &&
        (ijk.y() & kNode1Mask) == s.node1_origin[1] &&
        (ijk.z() & kNode1Mask) == s.node1_origin[2])) {
    s.node1 = tree.root().probeConstNode<Node1>(ijk);
    if (!s.node1) {
      s.tile[l] = tree.root().getValue(ijk);  // a tile above the node level
      return;
    }
    s.node1_origin[0] = ijk.x() & kNode1Mask;
    s.node1_origin[1] = ijk.y() & kNode1Mask;
    s.node1_origin[2] = ijk.z() & kNode1Mask;
  }
  const Index n = Node1::coordToOffset(ijk);
  if (s.node1->isChildMaskOn(n)) {
    s.data[l] = s.node1->getTable()[n].getChild()->buffer().data();
  } else {
    s.tile[l] = s.node1->getTable()[n].getValue();  // a tile of leaf size
  }
}

}  // namespace

LevelSetShape::LevelSetShape(LevelSet level_set, std::string name)
    : level_set_(std::move(level_set)),
      name_(std::move(name)),
      grid_(level_set_.vdb_grid()),
      id_(next_shape_id.fetch_add(1)) {
  const auto& grid = *static_cast<const openvdb::FloatGrid*>(grid_.get());
  tree_ = &grid.tree();
  const auto o = grid.transform().indexToWorld(openvdb::Vec3d(0, 0, 0));
  origin_ = Vec3(o.x(), o.y(), o.z());
  voxel_ = grid.transform().voxelSize()[0];
  inv_voxel_ = 1.0 / voxel_;
  exterior_ = grid.background();
  // a stencil based at (i, j, k) reads i..i+1: bases from lo-1 to hi touch the band
  const openvdb::CoordBBox box = grid.evalActiveVoxelBoundingBox();
  for (int a = 0; a < 3; ++a) {
    index_lo_[a] = double(box.min()[a]) - 1.0;
    index_hi_[a] = double(box.max()[a]) + 1.0;
  }
  bounds_ = level_set_.active_bounds();
}

bool LevelSetShape::sample(const Vec3& p, double reach, SurfaceSample& out) const {
  // index space; outside the active box is outside the band (NaN lands here too)
  const double x = (p.x() - origin_.x()) * inv_voxel_;
  const double y = (p.y() - origin_.y()) * inv_voxel_;
  const double z = (p.z() - origin_.z()) * inv_voxel_;
  if (!(x >= index_lo_[0] && x < index_hi_[0] && y >= index_lo_[1] && y < index_hi_[1] &&
        z >= index_lo_[2] && z < index_hi_[2]))
    return false;
  const double fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
  const int i = int(fx), j = int(fy), k = int(fz);
  const double u = x - fx, v = y - fy, w = z - fz;

  // the 8 corners: from one leaf when the stencil fits in it, else from
  // its neighbours in the slot's block
  Slot& s = slot_for(id_);
  const Tree& tree = *static_cast<const Tree*>(tree_);
  const int oi = i & kLeafMask, oj = j & kLeafMask, ok = k & kLeafMask;
  if (oi != s.origin[0] || oj != s.origin[1] || ok != s.origin[2]) {
    s.origin[0] = oi;
    s.origin[1] = oj;
    s.origin[2] = ok;
    s.filled = 0;
  }
  const unsigned li = unsigned(i & kLocal), lj = unsigned(j & kLocal), lk = unsigned(k & kLocal);
  constexpr unsigned dx = Leaf::DIM * Leaf::DIM, dy = Leaf::DIM;
  float c[2][2][2];
  if (li != kLocal && lj != kLocal && lk != kLocal) {
    if (!(s.filled & 1u)) fill_leaf(s, tree, 0);
    if (const float* d = s.data[0]) {
      d += li * dx + lj * dy + lk;
      c[0][0][0] = d[0];
      c[0][0][1] = d[1];
      c[0][1][0] = d[dy];
      c[0][1][1] = d[dy + 1];
      c[1][0][0] = d[dx];
      c[1][0][1] = d[dx + 1];
      c[1][1][0] = d[dx + dy];
      c[1][1][1] = d[dx + dy + 1];
    } else {
      // a tile: flat, no leaf below
      for (auto& plane : c)
        for (auto& row : plane) row[0] = row[1] = s.tile[0];
    }
  } else {
    // the leaves it crosses into, then each corner from its leaf
    const unsigned ax = li == kLocal, ay = lj == kLocal, az = lk == kLocal;
    for (unsigned a = 0; a <= ax; ++a)
      for (unsigned b = 0; b <= ay; ++b)
        for (unsigned e = 0; e <= az; ++e)
          if (!(s.filled >> (4 * a + 2 * b + e) & 1u)) fill_leaf(s, tree, 4 * a + 2 * b + e);
    const unsigned xo[2] = {li * dx, ((li + 1) & kLocal) * dx}, xl[2] = {0, 4 * ax};
    const unsigned yo[2] = {lj * dy, ((lj + 1) & kLocal) * dy}, yl[2] = {0, 2 * ay};
    const unsigned zo[2] = {lk, (lk + 1) & kLocal}, zl[2] = {0, az};
    for (unsigned a = 0; a < 2; ++a) {
      for (unsigned b = 0; b < 2; ++b) {
        for (unsigned e = 0; e < 2; ++e) {
          const unsigned l = xl[a] | yl[b] | zl[e];
          const float* d = s.data[l];
          c[a][b][e] = d ? d[xo[a] + yo[b] + zo[e]] : s.tile[l];
        }
      }
    }
  }

  // trilinear value: along z, then y, then x
  const double a00 = c[0][0][0] + w * (c[0][0][1] - c[0][0][0]);
  const double a01 = c[0][1][0] + w * (c[0][1][1] - c[0][1][0]);
  const double a10 = c[1][0][0] + w * (c[1][0][1] - c[1][0][0]);
  const double a11 = c[1][1][0] + w * (c[1][1][1] - c[1][1][0]);
  const double b0 = a00 + v * (a01 - a00);
  const double b1 = a10 + v * (a11 - a10);
  const double value = b0 + u * (b1 - b0);
  // beyond reach, or beyond the band where the field holds only a bound
  if (value >= reach || value >= exterior_) return false;

  // gradient of that interpolant, m per voxel
  const double gx = b1 - b0;
  const double gy = (a01 - a00) + u * ((a11 - a10) - (a01 - a00));
  const double e0 =
      (c[0][0][1] - c[0][0][0]) + v * ((c[0][1][1] - c[0][1][0]) - (c[0][0][1] - c[0][0][0]));
  const double e1 =
      (c[1][0][1] - c[1][0][0]) + v * ((c[1][1][1] - c[1][1][0]) - (c[1][0][1] - c[1][0][0]));
  const double gz = e0 + u * (e1 - e0);
  const double g2 = gx * gx + gy * gy + gz * gz;

  out.distance = value;
  // a flat field (deep inside, beyond the interior band) has no direction
  const double tiny = 1e-6 * voxel_;
  if (g2 > tiny * tiny) {
    const double inv = 1.0 / std::sqrt(g2);
    out.normal = Vec3(gx * inv, gy * inv, gz * inv);
  } else {
    out.normal = Vec3::UnitZ();
  }
  return true;
}

Aabb LevelSetShape::bounds() const { return bounds_; }

double LevelSetShape::reach_limit() const { return exterior_ - 2 * voxel_; }

std::string LevelSetShape::describe() const { return name_ + ": " + level_set_.describe(); }

}  // namespace screwdem
