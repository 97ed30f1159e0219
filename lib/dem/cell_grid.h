// A uniform grid of cubic cells over the domain, for O(N) neighbour search.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/aabb.h"
#include "core/vec3.h"

namespace screwdem {

/// Cells of edge `cell_size` (m) covering `domain`; a particle belongs to the
/// cell holding its centre. After bin(), particles [start[c], start[c+1]) of
/// `order` are those of cell c, in increasing index.
class CellGrid {
 public:
  CellGrid() = default;
  /// `cell_size` must be at least the largest interaction distance
  /// (2 R_max + cohesion range + skin) so neighbours are in adjacent cells.
  CellGrid(const Aabb& domain, double cell_size);

  /// Linear index of the cell holding `p`, clamped to the grid.
  std::uint32_t cell_of(const Vec3& p) const;
  /// Sort `positions` into cells: fills order (particle indices by cell) and start.
  void bin(const std::vector<Vec3>& positions);

  const std::vector<std::uint32_t>& order() const { return order_; }
  const std::vector<std::uint32_t>& start() const { return start_; }
  const std::vector<std::uint32_t>& cell_of_particle() const { return cell_; }
  const Int3& dims() const { return dims_; }
  std::size_t cell_count() const { return start_.empty() ? 0 : start_.size() - 1; }
  double cell_size() const { return cell_size_; }
  /// Particles [from, to) of `order`: the particles of cells next to each
  /// other in linear order.
  struct Run {
    std::uint32_t from, to;
  };
  /// The particles of the neighbour cells that come after cell c in linear
  /// order (the half stencil: 13 cells, fewer at the grid's faces), in
  /// increasing order, as at most 5 runs: the cell after c along x, then
  /// four rows of up to three cells each, adjacent along x. Returns the
  /// number of runs. Particles in a row are one run, so a search loops
  /// over 5 spans instead of 13 cells.
  int forward_runs(std::uint32_t c, Run (&runs)[5]) const;

  /// The grid's box and cell c's box, m (cells are stretched to cover the domain).
  Aabb box() const;
  Aabb cell_box(std::uint32_t c) const;
  /// Lists, for each cell, the tags t < tags (small integers: the neighbour
  /// search tags the wall parts) for which touches(cell box, t) is true,
  /// once: the lists depend on the grid's cells only, not on bin(). Does
  /// nothing on grids of more than kMaxTaggedCells cells, where the lists
  /// would take more memory than they save time; tagged() tells.
  static constexpr std::size_t kMaxTaggedCells = std::size_t{1} << 23;  // 32 MB of offsets
  void tag_cells(std::uint32_t tags, const std::function<bool(const Aabb&, std::uint32_t)>& touches);
  bool tagged() const { return !tag_start_.empty(); }
  const std::uint32_t* tags_begin(std::uint32_t c) const { return tags_.data() + tag_start_[c]; }
  const std::uint32_t* tags_end(std::uint32_t c) const { return tags_.data() + tag_start_[c + 1]; }

  Int3 coords(std::uint32_t cell) const;
  std::uint32_t linear(const Int3& c) const {
    return static_cast<std::uint32_t>(c.x() + dims_.x() * (c.y() + dims_.y() * c.z()));
  }
  bool inside(const Int3& c) const {
    return (c.array() >= 0).all() && (c.array() < dims_.array()).all();
  }

 private:
  Vec3 origin_ = Vec3::Zero();
  double cell_size_ = 1;
  Vec3 inv_width_ = Vec3::Ones();  // cells per metre along each axis
  Int3 dims_ = Int3::Ones();
  std::vector<std::uint32_t> cell_, order_, start_;
  std::vector<std::uint32_t> tag_start_, tags_;  // per cell, as start_ and order_
};

}  // namespace screwdem
