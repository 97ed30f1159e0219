#include "dem/particles.h"

#include <omp.h>

#include <algorithm>
#include <memory>

namespace screwdem {

void Particles::resize(std::size_t n) {
  for_each_field(*this, [n](const char*, const char*, bool, auto& v) { v.resize(n); });
}

void Particles::reserve(std::size_t n) {
  for_each_field(*this, [n](const char*, const char*, bool, auto& v) { v.reserve(n); });
}

void Particles::permute(const std::vector<std::uint32_t>& order, const ThreadRanges& owners) {
  const std::size_t n = order.size();
  const bool fits = owners.fit(n, owners.threads());
  const ThreadRanges all = even_ranges(n, 1);
  const ThreadRanges& r = fits ? owners : all;
  const int nt = r.threads();
  if (nt == 1) {
    // one thread: one pass into new arrays (the cache they are zeroed in is
    // the one that reads them)
    for_each_field(*this, [&order](const char*, const char*, bool, auto& v) {
      std::remove_reference_t<decltype(v)> sorted(order.size());
      for (std::size_t k = 0; k < order.size(); ++k) sorted[k] = v[order[k]];
      v.swap(sorted);
    });
    return;
  }
  // several threads: gathered into buffers left uninitialised, then copied
  // back in place (a new std::vector would first be zeroed, all of it by one
  // core, whose cache the other threads would then take its lines from)
#define SCREWDEM_SORTED_BUFFER(type, name, unit, writer, snapshot) \
  std::unique_ptr<type[]> sorted_##name(new type[n]);
  SCREWDEM_PARTICLE_FIELDS(SCREWDEM_SORTED_BUFFER)
#undef SCREWDEM_SORTED_BUFFER
#pragma omp parallel num_threads(nt)
  {
    const int team = omp_get_num_threads();
    for (int t = omp_get_thread_num(); t < r.threads(); t += team) {
#define SCREWDEM_GATHER_FIELD(type, name, unit, writer, snapshot) \
  for (std::size_t k = r.lo(t); k < r.hi(t); ++k) sorted_##name[k] = name[order[k]];
      SCREWDEM_PARTICLE_FIELDS(SCREWDEM_GATHER_FIELD)
#undef SCREWDEM_GATHER_FIELD
    }
    // every old slot is read before any is overwritten
#pragma omp barrier
    for (int t = omp_get_thread_num(); t < r.threads(); t += team) {
      const auto lo = static_cast<std::ptrdiff_t>(r.lo(t)),
                 hi = static_cast<std::ptrdiff_t>(r.hi(t));
#define SCREWDEM_COPY_BACK_FIELD(type, name, unit, writer, snapshot) \
  std::copy(sorted_##name.get() + lo, sorted_##name.get() + hi, name.begin() + lo);
      SCREWDEM_PARTICLE_FIELDS(SCREWDEM_COPY_BACK_FIELD)
#undef SCREWDEM_COPY_BACK_FIELD
    }
  }
}

void Particles::remove_flagged(const std::vector<char>& remove) {
  for_each_field(*this, [&remove](const char*, const char*, bool, auto& v) {
    std::size_t kept = 0;
    for (std::size_t k = 0; k < v.size(); ++k)
      if (!remove[k]) v[kept++] = v[k];
    v.resize(kept);
  });
}

}  // namespace screwdem
