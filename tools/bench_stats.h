// The statistic every benchmark reports: the median of its timings, which a
// busy moment on a shared machine does not move.
#pragma once

#include <algorithm>
#include <vector>

namespace screwdem::cli {

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace screwdem::cli
