#include "geometry/level_set_shape.h"

#include <openvdb/openvdb.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <vector>

namespace screwdem {
namespace {

using openvdb::Index;
using Tree = openvdb::FloatTree;
using Leaf = Tree::LeafNodeType;                                 // 8^3 voxels
using Node1 = Tree::RootNodeType::ChildNodeType::ChildNodeType;  // 16^3 leaves, 128^3 voxels
static_assert(Leaf::DIM == 8 && Node1::DIM == 128, "the lookups below assume OpenVDB's 5-4-3 tree");
constexpr int kLocal = 7;    // voxel within a leaf
constexpr int kBlock = 127;  // voxel within a node

// The largest |difference| between neighbouring voxels along x, y and z, in
// the grid's value units, over every edge that touches a leaf: inside each
// leaf from its buffer, across each of its six faces from the neighbouring
// leaf's buffer or the tile there. Edges between two tiles are not visited:
// in a narrow band they join equal values (the band always separates the
// exterior and interior tiles).
std::array<float, 3> largest_steps(const Tree& tree) {
  std::vector<const Leaf*> leaves;
  for (auto it = tree.cbeginLeaf(); it; ++it) leaves.push_back(&*it);
  using Steps = std::array<float, 3>;
  constexpr int stride[3] = {64, 8, 1};  // x, y, z within a leaf's buffer
  return tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, leaves.size()), Steps{0, 0, 0},
      [&](const tbb::blocked_range<std::size_t>& range, Steps steps) {
        openvdb::tree::ValueAccessor<const Tree> acc(tree);
        for (std::size_t n = range.begin(); n != range.end(); ++n) {
          const Leaf& leaf = *leaves[n];
          const float* v = leaf.buffer().data();
          for (int a = 0; a < 3; ++a) {
            const int b = (a + 1) % 3, c = (a + 2) % 3;  // the face's two axes
            float worst = steps[a];
            // inside the leaf
            for (int i = 0; i < 7; ++i)
              for (int j = 0; j < 8; ++j)
                for (int k = 0; k < 8; ++k) {
                  const int at = i * stride[a] + j * stride[b] + k * stride[c];
                  worst = std::max(worst, std::abs(v[at + stride[a]] - v[at]));
                }
            // across the faces, to the neighbour below and above along a
            for (int side = -1; side <= 1; side += 2) {
              openvdb::Coord next = leaf.origin();
              next[a] += 8 * side;
              const Leaf* other = acc.probeConstLeaf(next);
              const float tile = other ? 0.0f : acc.getValue(next);
              const int mine = side > 0 ? 7 : 0, theirs = side > 0 ? 0 : 7;
              for (int j = 0; j < 8; ++j)
                for (int k = 0; k < 8; ++k) {
                  const int face = j * stride[b] + k * stride[c];
                  const float there =
                      other ? other->buffer().data()[theirs * stride[a] + face] : tile;
                  worst = std::max(worst, std::abs(there - v[mine * stride[a] + face]));
                }
            }
            steps[a] = worst;
          }
        }
        return steps;
      },
      [](const Steps& a, const Steps& b) {
        return Steps{std::max(a[0], b[0]), std::max(a[1], b[1]), std::max(a[2], b[2])};
      });
}

}  // namespace

// The tree flattened for reading: a dense table over the active box, one
// entry per 128^3 node, each a block of 16^3 pointers to leaf values.
// Leaves that are tiles point at a constant block of the tile's value, so
// every voxel is two table loads and one value load, with no branch.
struct LevelSetShape::Table {
  std::vector<const float* const*> nodes;                        // nx * ny * nz blocks
  std::vector<std::unique_ptr<const float*[]>> blocks;           // 4096 leaf pointers each
  std::map<float, std::unique_ptr<float[]>> tile_values;         // 512 copies of a tile value
  std::map<float, std::unique_ptr<const float*[]>> tile_blocks;  // 4096 pointers to those

  const float* tile_leaf(float value) {
    auto& v = tile_values[value];
    if (!v) {
      v.reset(new float[Leaf::SIZE]);
      std::fill(v.get(), v.get() + Leaf::SIZE, value);
    }
    return v.get();
  }
  const float* const* tile_block(float value) {
    auto& b = tile_blocks[value];
    if (!b) {
      b.reset(new const float*[Node1::NUM_VALUES]);
      std::fill(b.get(), b.get() + Node1::NUM_VALUES, tile_leaf(value));
    }
    return b.get();
  }
  std::size_t bytes() const {
    return nodes.size() * sizeof(nodes[0]) +
           (blocks.size() + tile_blocks.size()) * Node1::NUM_VALUES * sizeof(float*) +
           tile_values.size() * Leaf::SIZE * sizeof(float);
  }
};

LevelSetShape::LevelSetShape(LevelSet level_set, std::string name)
    : level_set_(std::move(level_set)), name_(std::move(name)), grid_(level_set_.vdb_grid()) {
  const auto& grid = *static_cast<const openvdb::FloatGrid*>(grid_.get());
  const Tree& tree = grid.tree();
  const auto o = grid.transform().indexToWorld(openvdb::Vec3d(0, 0, 0));
  origin_ = Vec3(o.x(), o.y(), o.z());
  voxel_ = grid.transform().voxelSize()[0];
  inv_voxel_ = 1.0 / voxel_;
  exterior_ = grid.background();
  bounds_ = level_set_.active_bounds();

  // a stencil based at (i, j, k) reads i..i+1: bases from lo-1 to hi touch the band
  const openvdb::CoordBBox box = grid.evalActiveVoxelBoundingBox();
  auto table = std::make_unique<Table>();
  for (int a = 0; a < 3; ++a) {
    index_lo_[a] = double(box.min()[a]) - 1.0;
    index_hi_[a] = double(box.max()[a]) + 1.0;
    table_origin_[a] = (box.min()[a] - 1) & ~kBlock;
    table_dims_[a] = ((box.max()[a] + 1 - table_origin_[a]) >> 7) + 1;
  }

  // one block per node of the tree, a constant block where a tile covers it
  table->nodes.resize(std::size_t(table_dims_[0]) * table_dims_[1] * table_dims_[2]);
  for (int a = 0; a < table_dims_[0]; ++a) {
    for (int b = 0; b < table_dims_[1]; ++b) {
      for (int c = 0; c < table_dims_[2]; ++c) {
        const openvdb::Coord at(table_origin_[0] + 128 * a, table_origin_[1] + 128 * b,
                                table_origin_[2] + 128 * c);
        const Node1* node = tree.root().probeConstNode<Node1>(at);
        const std::size_t n = (std::size_t(a) * table_dims_[1] + b) * table_dims_[2] + c;
        if (!node) {
          table->nodes[n] = table->tile_block(tree.getValue(at));
          continue;
        }
        auto block = std::make_unique<const float*[]>(Node1::NUM_VALUES);
        for (Index e = 0; e < Node1::NUM_VALUES; ++e) {
          block[e] = node->isChildMaskOn(e) ? node->getTable()[e].getChild()->buffer().data()
                                            : table->tile_leaf(node->getTable()[e].getValue());
        }
        table->nodes[n] = block.get();
        table->blocks.push_back(std::move(block));
      }
    }
  }
  nodes_ = table->nodes.data();
  table_ = std::move(table);

  const std::array<float, 3> steps = largest_steps(tree);
  const double l = std::sqrt(double(steps[0]) * steps[0] + double(steps[1]) * steps[1] +
                             double(steps[2]) * steps[2]) *
                   inv_voxel_;
  // never below 1, the slope of any distance: a constant field is a broken one
  lipschitz_ = std::isfinite(l) ? std::max(1.0, l) : std::numeric_limits<double>::infinity();
}

LevelSetShape::~LevelSetShape() = default;

bool LevelSetShape::sample(const Vec3& p, double reach, SurfaceSample& out) const {
  return sample_impl<false>(p, reach, out, nullptr);
}

bool LevelSetShape::sample_or_free_travel(const Vec3& p, double reach, SurfaceSample& out,
                                          double& free_travel) const {
  return sample_impl<true>(p, reach, out, &free_travel);
}

template <bool kFreeTravel>
bool LevelSetShape::sample_impl(const Vec3& p, double reach, SurfaceSample& out,
                                double* free_travel) const {
  // index space; outside the active box is outside the band (NaN lands here too)
  const double x = (p.x() - origin_.x()) * inv_voxel_;
  const double y = (p.y() - origin_.y()) * inv_voxel_;
  const double z = (p.z() - origin_.z()) * inv_voxel_;
  if (!(x >= index_lo_[0] && x < index_hi_[0] && y >= index_lo_[1] && y < index_hi_[1] &&
        z >= index_lo_[2] && z < index_hi_[2])) {
    if constexpr (kFreeTravel) {
      // every point outside the box misses: free until the box is reached
      const double gx = std::max({0.0, index_lo_[0] - x, x - index_hi_[0]});
      const double gy = std::max({0.0, index_lo_[1] - y, y - index_hi_[1]});
      const double gz = std::max({0.0, index_lo_[2] - z, z - index_hi_[2]});
      const double gap = std::sqrt(gx * gx + gy * gy + gz * gz) * voxel_;
      *free_travel = std::isfinite(gap) ? gap : 0.0;  // NaN: ask again (and fail there)
    }
    return false;
  }
  const double fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
  const double u = x - fx, v = y - fy, w = z - fz;
  // voxel of the stencil base relative to the table, never negative
  const int i = int(fx) - table_origin_[0], j = int(fy) - table_origin_[1];
  const int k = int(fz) - table_origin_[2];

  // values of the leaf holding voxel (a, b, c)
  auto leaf = [this](int a, int b, int c) {
    const float* const* block =
        nodes_[(std::size_t(a >> 7) * unsigned(table_dims_[1]) + unsigned(b >> 7)) *
                   unsigned(table_dims_[2]) +
               unsigned(c >> 7)];
    return block[((a >> 3) & 15) << 8 | ((b >> 3) & 15) << 4 | ((c >> 3) & 15)];
  };
  constexpr int dx = 64, dy = 8;

  // the 8 corners: one leaf when the stencil fits in it, else each from its own
  float c[2][2][2];
  const int li = i & kLocal, lj = j & kLocal, lk = k & kLocal;
  if (li != kLocal && lj != kLocal && lk != kLocal) {
    const float* d = leaf(i, j, k) + (li * dx + lj * dy + lk);
    c[0][0][0] = d[0];
    c[0][0][1] = d[1];
    c[0][1][0] = d[dy];
    c[0][1][1] = d[dy + 1];
    c[1][0][0] = d[dx];
    c[1][0][1] = d[dx + 1];
    c[1][1][0] = d[dx + dy];
    c[1][1][1] = d[dx + dy + 1];
  } else {
    for (int a = 0; a < 2; ++a) {
      for (int b = 0; b < 2; ++b) {
        for (int e = 0; e < 2; ++e) {
          const int ci = i + a, cj = j + b, ck = k + e;
          c[a][b][e] = leaf(ci, cj, ck)[(ci & kLocal) * dx + (cj & kLocal) * dy + (ck & kLocal)];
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
  if (value >= reach || value >= exterior_) {
    if constexpr (kFreeTravel) *free_travel = std::max(0.0, (value - reach) / lipschitz_);
    return false;
  }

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

std::size_t LevelSetShape::table_bytes() const { return table_->bytes(); }

std::string LevelSetShape::describe() const {
  std::ostringstream o;
  o << name_ << ": " << level_set_.describe() << ", lookup table "
    << double(table_bytes()) / (1 << 20) << " MiB, Lipschitz bound " << lipschitz_;
  return o.str();
}

}  // namespace screwdem
