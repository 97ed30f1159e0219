// A finished run's record read back from its HDF5 file: the discharges,
// the snapshots' particles and the time series, for judging a run after it
// ended (the working-range protocol) or from another program.
#pragma once

#include <string>
#include <vector>

#include "core/vec3.h"

namespace screwdem {

/// The particles of one snapshot.
struct SnapshotParticles {
  double time = 0;  ///< s
  std::vector<Vec3> position, velocity;  ///< m, m/s
  std::vector<double> radius;            ///< m
};

/// What a run's HDF5 file holds, read whole (snapshots on demand).
class RunRecord {
 public:
  /// Read `h5_path`; throws Error naming the file when it is not a run's output.
  explicit RunRecord(const std::string& h5_path);

  const std::vector<double>& discharge_times() const { return discharge_time_; }   ///< s
  const std::vector<double>& discharge_masses() const { return discharge_mass_; }  ///< kg
  const std::vector<double>& snapshot_times() const { return snapshot_time_; }     ///< s
  /// Snapshot k's particles (0 <= k < snapshot_times().size()).
  SnapshotParticles snapshot(std::size_t k) const;
  /// Every snapshot in turn, the fields read once (whole: a record of
  /// millions of rows needs that much memory).
  template <class Visit>
  void for_each_snapshot(Visit visit) const {
    const Fields f = read_fields();
    for (std::size_t k = 0; k < snapshot_time_.size(); ++k) visit(slice(f, k));
  }
  /// A series column ("time", "drive_power", ...); empty when the run has none.
  std::vector<double> series(const std::string& name) const;

 private:
  struct Fields {
    std::vector<double> position, velocity, radius;
  };
  Fields read_fields() const;
  SnapshotParticles slice(const Fields& f, std::size_t k) const;

  std::string path_;
  std::vector<double> discharge_time_, discharge_mass_, snapshot_time_;
  std::vector<std::uint64_t> offset_, count_;
};

}  // namespace screwdem
