// A thin RAII layer over the HDF5 C API: files, groups and datasets that
// grow along their first dimension (time series, snapshots).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace screwdem::h5 {

/// An HDF5 handle closed on destruction (any kind: file, group, dataset...).
class Handle {
 public:
  Handle() = default;
  explicit Handle(std::int64_t id) : id_(id) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(o.id_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept;
  ~Handle();
  std::int64_t id() const { return id_; }
  bool valid() const { return id_ >= 0; }
  void close();

 private:
  std::int64_t id_ = -1;
};

enum class Type { f64, u64, u32, i32 };

/// A dataset of shape [rows, width] (width 1: [rows]) that grows by rows.
class Growing {
 public:
  Growing() = default;
  Growing(std::int64_t parent, const std::string& name, Type type, int width,
          std::size_t chunk_rows, const std::string& unit);
  /// Append `rows` rows from `data` (rows * width values of the dataset's type).
  void append(const void* data, std::size_t rows);
  std::size_t rows() const { return rows_; }

 private:
  Handle set_;
  Type type_ = Type::f64;
  int width_ = 1;
  std::size_t rows_ = 0;
};

/// Create (truncate) a file; throws Error naming the path on failure.
Handle create_file(const std::string& path);
/// Open a file read-only; throws Error naming the path on failure.
Handle open_file(const std::string& path);
Handle create_group(std::int64_t parent, const std::string& name);
/// Write a string as a scalar dataset `name` under `parent`.
void write_string(std::int64_t parent, const std::string& name, const std::string& text);
/// Write a string attribute on an object.
void write_attribute(std::int64_t object, const std::string& name, const std::string& text);
void write_attribute(std::int64_t object, const std::string& name, double value);
/// Flush everything of the file to disk (what is flushed survives a kill).
void flush(std::int64_t file);

/// Read a whole 1-D or 2-D dataset of doubles / uint64 (for tests and tools).
std::vector<double> read_doubles(std::int64_t file, const std::string& path,
                                 std::vector<std::size_t>* shape = nullptr);
std::vector<std::uint64_t> read_u64(std::int64_t file, const std::string& path);
std::string read_string(std::int64_t file, const std::string& path);
bool exists(std::int64_t file, const std::string& path);

}  // namespace screwdem::h5
