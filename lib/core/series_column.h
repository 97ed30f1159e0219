// One named column of a run's time series (written by io/run_output.h,
// filled by the run driver and the feeder's measurements).
#pragma once

#include <string>

namespace screwdem {

struct SeriesColumn {
  std::string name;
  std::string unit;
  std::string meaning;
};

}  // namespace screwdem
