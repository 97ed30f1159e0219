#include "dem/particles.h"

namespace screwdem {

void Particles::resize(std::size_t n) {
  for_each_field(*this, [n](const char*, const char*, bool, auto& v) { v.resize(n); });
}

void Particles::reserve(std::size_t n) {
  for_each_field(*this, [n](const char*, const char*, bool, auto& v) { v.reserve(n); });
}

void Particles::permute(const std::vector<std::size_t>& order) {
  for_each_field(*this, [&order](const char*, const char*, bool, auto& v) {
    std::remove_reference_t<decltype(v)> sorted(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) sorted[k] = v[order[k]];
    v.swap(sorted);
  });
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
