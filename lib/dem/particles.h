// Particles as a structure of arrays, generated from particle_fields.h.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/particle_fields.h"
#include "dem/thread_ranges.h"

namespace screwdem {

/// All particles of a run, one std::vector per field, every vector of size().
/// Index i is a slot that changes when particles are sorted or removed; `id`
/// is the particle's name for its whole life.
struct Particles {
#define SCREWDEM_DECLARE_FIELD(type, name, unit, writer, snapshot) std::vector<type> name;
  SCREWDEM_PARTICLE_FIELDS(SCREWDEM_DECLARE_FIELD)
#undef SCREWDEM_DECLARE_FIELD

  std::size_t size() const { return id.size(); }
  bool empty() const { return id.empty(); }

  /// Resize every field to n (new slots value-initialised).
  void resize(std::size_t n);
  /// Reserve capacity in every field.
  void reserve(std::size_t n);
  /// Reorder every field so that new slot k holds old slot order[k].
  /// `order` must be a permutation of 0..size()-1. Thread t of
  /// owners.threads() writes the new slots of owners' range t (the force
  /// stage's ranges: each core then holds the particles it steps next).
  void permute(const std::vector<std::uint32_t>& order, const ThreadRanges& owners);
  /// Remove the slots flagged in `remove` (size() flags), keeping the order
  /// of the others.
  void remove_flagged(const std::vector<char>& remove);
};

/// Visit every field as (name, unit, vector&); used by I/O code.
template <typename Visitor>
void for_each_field(Particles& p, Visitor&& visit) {
#define SCREWDEM_VISIT_FIELD(type, name, unit, writer, snapshot) \
  visit(#name, unit, snapshot, p.name);
  SCREWDEM_PARTICLE_FIELDS(SCREWDEM_VISIT_FIELD)
#undef SCREWDEM_VISIT_FIELD
}
template <typename Visitor>
void for_each_field(const Particles& p, Visitor&& visit) {
#define SCREWDEM_VISIT_FIELD(type, name, unit, writer, snapshot) \
  visit(#name, unit, snapshot, p.name);
  SCREWDEM_PARTICLE_FIELDS(SCREWDEM_VISIT_FIELD)
#undef SCREWDEM_VISIT_FIELD
}

}  // namespace screwdem
