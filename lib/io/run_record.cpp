#include "io/run_record.h"

#include "core/error.h"
#include "io/hdf5_file.h"

namespace screwdem {

namespace {

std::vector<Vec3> rows_of_vec3(const std::vector<double>& flat, std::size_t from, std::size_t n) {
  std::vector<Vec3> v(n);
  for (std::size_t i = 0; i < n; ++i)
    v[i] = Vec3(flat[3 * (from + i)], flat[3 * (from + i) + 1], flat[3 * (from + i) + 2]);
  return v;
}

}  // namespace

RunRecord::RunRecord(const std::string& h5_path) : path_(h5_path) {
  const h5::Handle f = h5::open_file(h5_path);
  for (const char* group : {"discharges", "snapshots", "series"})
    if (!h5::exists(f.id(), group))
      throw Error(h5_path + ": not a run's output (no /" + std::string(group) + ")");
  discharge_time_ = h5::read_doubles(f.id(), "discharges/time");
  discharge_mass_ = h5::read_doubles(f.id(), "discharges/mass");
  snapshot_time_ = h5::read_doubles(f.id(), "snapshots/time");
  offset_ = h5::read_u64(f.id(), "snapshots/offset");
  count_ = h5::read_u64(f.id(), "snapshots/count");
  if (discharge_mass_.size() != discharge_time_.size() || offset_.size() != snapshot_time_.size() ||
      count_.size() != snapshot_time_.size())
    throw Error(h5_path + ": the discharge or snapshot index datasets differ in length");
}

RunRecord::Fields RunRecord::read_fields() const {
  const h5::Handle f = h5::open_file(path_);
  Fields fields;
  fields.position = h5::read_doubles(f.id(), "snapshots/position");
  fields.velocity = h5::read_doubles(f.id(), "snapshots/velocity");
  fields.radius = h5::read_doubles(f.id(), "snapshots/radius");
  return fields;
}

SnapshotParticles RunRecord::slice(const Fields& f, std::size_t k) const {
  const std::size_t from = offset_[k], n = count_[k];
  if (from + n > f.radius.size() || 3 * (from + n) > f.position.size() ||
      3 * (from + n) > f.velocity.size())
    throw Error(path_ + ": snapshot " + std::to_string(k) + " lies past the end of its fields");
  SnapshotParticles s;
  s.time = snapshot_time_[k];
  s.position = rows_of_vec3(f.position, from, n);
  s.velocity = rows_of_vec3(f.velocity, from, n);
  s.radius.assign(f.radius.begin() + static_cast<std::ptrdiff_t>(from),
                  f.radius.begin() + static_cast<std::ptrdiff_t>(from + n));
  return s;
}

SnapshotParticles RunRecord::snapshot(std::size_t k) const {
  if (k >= snapshot_time_.size())
    throw Error(path_ + ": no snapshot " + std::to_string(k) + " (it has " +
                std::to_string(snapshot_time_.size()) + ")");
  return slice(read_fields(), k);
}

std::vector<double> RunRecord::series(const std::string& name) const {
  const h5::Handle f = h5::open_file(path_);
  const std::string path = "series/" + name;
  return h5::exists(f.id(), path) ? h5::read_doubles(f.id(), path) : std::vector<double>{};
}

}  // namespace screwdem
