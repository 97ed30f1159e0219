#include "dem/cell_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace screwdem {

CellGrid::CellGrid(const Aabb& domain, double cell_size)
    : origin_(domain.lo), cell_size_(cell_size) {
  if (domain.empty() || !domain.lo.allFinite() || !domain.hi.allFinite())
    throw Error("cell grid: the domain must be a finite, non-empty box");
  if (!(cell_size > 0)) throw Error("cell grid: cell size must be > 0");
  for (int k = 0; k < 3; ++k) {
    const double n = std::max(1.0, std::floor(domain.size()[k] / cell_size));
    if (n > 4096) throw Error("cell grid: more than 4096 cells along an axis; enlarge the cells or shrink the domain");
    dims_[k] = static_cast<int>(n);
  }
  const double cells = double(dims_.x()) * dims_.y() * dims_.z();
  if (cells > 2e8) throw Error("cell grid: more than 2e8 cells; shrink the domain");
  // cells are at least cell_size wide: stretch them to cover the domain exactly
  for (int k = 0; k < 3; ++k) inv_width_[k] = dims_[k] / domain.size()[k];
  start_.assign(static_cast<std::size_t>(cells) + 1, 0);
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const bool forward = dz > 0 || (dz == 0 && (dy > 0 || (dy == 0 && dx > 0)));
        if (forward) forward_.push_back(Int3(dx, dy, dz));
      }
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
