#include "dem/cell_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/error.h"

namespace screwdem {

CellGrid::CellGrid(const Aabb& domain, double cell_size)
    : origin_(domain.lo), cell_size_(cell_size) {
  if (domain.empty() || !domain.lo.allFinite() || !domain.hi.allFinite())
    throw Error("cell grid: the domain must be a finite, non-empty box");
  if (!(cell_size > 0)) throw Error("cell grid: cell size must be > 0");
  for (int k = 0; k < 3; ++k) {
    const double n = std::max(1.0, std::floor(domain.size()[k] / cell_size));
    if (n > 4096) {
      std::ostringstream m;
      const Vec3 &lo = domain.lo, &hi = domain.hi;
      m << "the domain, from (" << lo.x() << ", " << lo.y() << ", " << lo.z() << ") to ("
        << hi.x() << ", " << hi.y() << ", " << hi.z() << ") m, is " << n << " neighbour cells of "
        << cell_size << " m along " << "xyz"[k] << ", more than 4096: give [domain] min and max around the particles' space (without "
           "it the domain spans every wall, fill and particle, and one far out makes it this "
           "large)";
      throw Error(m.str());
    }
    dims_[k] = static_cast<int>(n);
  }
  const double cells = double(dims_.x()) * dims_.y() * dims_.z();
  if (cells > 2e8) throw Error("cell grid: more than 2e8 cells; shrink the domain");
  // cells are at least cell_size wide: stretch them to cover the domain exactly
  for (int k = 0; k < 3; ++k) inv_width_[k] = dims_[k] / domain.size()[k];
  start_.assign(static_cast<std::size_t>(cells) + 1, 0);
}

int CellGrid::forward_runs(std::uint32_t c, Run (&runs)[5]) const {
  const Int3 cc = coords(c);
  int n = 0;
  // the next cell along x (dz = 0, dy = 0, dx = +1)
  if (cc.x() + 1 < dims_.x()) runs[n++] = {start_[c + 1], start_[c + 2]};
  // the rows dx = -1..1 of (dz, dy) = (0, +1), then (+1, -1), (+1, 0), (+1, +1):
  // the forward cells in increasing linear order, cut at the grid's faces
  constexpr int rows[4][2] = {{0, 1}, {1, -1}, {1, 0}, {1, 1}};
  const int x_lo = std::max(cc.x() - 1, 0), x_hi = std::min(cc.x() + 1, dims_.x() - 1);
  for (const auto& row : rows) {
    const int z = cc.z() + row[0], y = cc.y() + row[1];
    if (y < 0 || y >= dims_.y() || z >= dims_.z()) continue;
    runs[n++] = {start_[linear(Int3(x_lo, y, z))], start_[linear(Int3(x_hi, y, z)) + 1]};
  }
  return n;
}

std::uint32_t CellGrid::cell_of(const Vec3& p) const {
  Int3 c;
  for (int k = 0; k < 3; ++k) {
    const double f = (p[k] - origin_[k]) * inv_width_[k];
    // written so that NaN lands in cell 0 (an int cast of NaN is undefined)
    const int i = !(f >= 0) ? 0 : (f >= dims_[k] ? dims_[k] - 1 : static_cast<int>(f));
    c[k] = i;
  }
  return linear(c);
}

Aabb CellGrid::box() const {
  return Aabb{origin_, origin_ + Vec3(dims_.cast<double>().cwiseQuotient(inv_width_))};
}

Aabb CellGrid::cell_box(std::uint32_t c) const {
  const Vec3 width = Vec3::Ones().cwiseQuotient(inv_width_);
  const Vec3 lo = origin_ + coords(c).cast<double>().cwiseProduct(width);
  return Aabb{lo, lo + width};
}

void CellGrid::tag_cells(std::uint32_t tags,
                         const std::function<bool(const Aabb&, std::uint32_t)>& touches) {
  tag_start_.clear();
  tags_.clear();
  const std::size_t cells = cell_count();
  if (cells > kMaxTaggedCells) return;
  tag_start_.assign(cells + 1, 0);
  for (std::uint32_t c = 0; c < cells; ++c) {
    const Aabb b = cell_box(c);
    for (std::uint32_t t = 0; t < tags; ++t)
      if (touches(b, t)) tags_.push_back(t);
    if (tags_.size() > std::numeric_limits<std::uint32_t>::max())
      throw Error("cell grid: more than 2^32 cell tags; enlarge the cells");
    tag_start_[c + 1] = static_cast<std::uint32_t>(tags_.size());
  }
}

Int3 CellGrid::coords(std::uint32_t cell) const {
  const int x = static_cast<int>(cell % static_cast<std::uint32_t>(dims_.x()));
  const std::uint32_t rest = cell / static_cast<std::uint32_t>(dims_.x());
  const int y = static_cast<int>(rest % static_cast<std::uint32_t>(dims_.y()));
  const int z = static_cast<int>(rest / static_cast<std::uint32_t>(dims_.y()));
  return {x, y, z};
}

void CellGrid::bin(const std::vector<Vec3>& positions) {
  const std::size_t n = positions.size();
  if (n > std::numeric_limits<std::uint32_t>::max() / 2) throw Error("cell grid: too many particles");
  cell_.resize(n);
  std::fill(start_.begin(), start_.end(), 0u);
  // counting sort: count, prefix sum, scatter (stable, so deterministic)
  for (std::size_t i = 0; i < n; ++i) {
    cell_[i] = cell_of(positions[i]);
    ++start_[cell_[i] + 1];
  }
  for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  order_.resize(n);
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) order_[fill[cell_[i]]++] = static_cast<std::uint32_t>(i);
}

}  // namespace screwdem
