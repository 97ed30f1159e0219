#include "io/hdf5_file.h"

#include <hdf5.h>

#include <algorithm>
#include <cstring>

#include "core/error.h"

namespace screwdem::h5 {
namespace {

hid_t native(Type t) {
  switch (t) {
    case Type::f64: return H5T_NATIVE_DOUBLE;
    case Type::u64: return H5T_NATIVE_UINT64;
    case Type::u32: return H5T_NATIVE_UINT32;
    case Type::i32: return H5T_NATIVE_INT32;
  }
  return H5T_NATIVE_DOUBLE;
}

void check(herr_t status, const std::string& what) {
  if (status < 0) throw Error("HDF5: " + what + " failed");
}

// HDF5 prints a stack on every failure; our errors say what went wrong
struct QuietErrors {
  QuietErrors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};
const QuietErrors quiet_errors;

}  // namespace

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    close();
    id_ = o.id_;
    o.id_ = -1;
  }
  return *this;
}

Handle::~Handle() { close(); }

void Handle::close() {
  if (id_ < 0) return;
  switch (H5Iget_type(id_)) {
    case H5I_FILE: H5Fclose(id_); break;
    case H5I_GROUP: H5Gclose(id_); break;
    case H5I_DATASET: H5Dclose(id_); break;
    case H5I_DATASPACE: H5Sclose(id_); break;
    case H5I_DATATYPE: H5Tclose(id_); break;
    case H5I_ATTR: H5Aclose(id_); break;
    case H5I_GENPROP_LST: H5Pclose(id_); break;
    default: break;
  }
  id_ = -1;
}

Growing::Growing(std::int64_t parent, const std::string& name, Type type, int width,
                 std::size_t chunk_rows, const std::string& unit)
    : type_(type), width_(width) {
  const int rank = width > 1 ? 2 : 1;
  hsize_t dims[2] = {0, static_cast<hsize_t>(width)};
  hsize_t max[2] = {H5S_UNLIMITED, static_cast<hsize_t>(width)};
  hsize_t chunk[2] = {static_cast<hsize_t>(chunk_rows), static_cast<hsize_t>(width)};
  Handle space(H5Screate_simple(rank, dims, max));
  Handle props(H5Pcreate(H5P_DATASET_CREATE));
  check(H5Pset_chunk(props.id(), rank, chunk), "chunking " + name);
  set_ = Handle(H5Dcreate2(parent, name.c_str(), native(type), space.id(), H5P_DEFAULT, props.id(),
                           H5P_DEFAULT));
  if (!set_.valid()) throw Error("HDF5: cannot create dataset " + name);
  if (!unit.empty()) write_attribute(set_.id(), "unit", unit);
}

Growing::Growing(std::int64_t parent, const std::string& name, Type type, int width)
    : type_(type), width_(width) {
  set_ = Handle(H5Dopen2(parent, name.c_str(), H5P_DEFAULT));
  if (!set_.valid()) throw Error("HDF5: no dataset " + name);
  Handle space(H5Dget_space(set_.id()));
  const int rank = H5Sget_simple_extent_ndims(space.id());
  hsize_t dims[2] = {0, 1};
  if (rank != (width > 1 ? 2 : 1) || H5Sget_simple_extent_dims(space.id(), dims, nullptr) < 0 ||
      (rank == 2 && dims[1] != static_cast<hsize_t>(width)))
    throw Error("HDF5: dataset " + name + " has an unexpected shape");
  Handle file_type(H5Dget_type(set_.id()));
  if (H5Tequal(file_type.id(), native(type)) <= 0)
    throw Error("HDF5: dataset " + name + " has an unexpected type");
  rows_ = static_cast<std::size_t>(dims[0]);
}

void Growing::truncate(std::size_t rows) {
  if (rows >= rows_) return;
  hsize_t size[2] = {static_cast<hsize_t>(rows), static_cast<hsize_t>(width_)};
  check(H5Dset_extent(set_.id(), size), "shrinking a dataset");
  rows_ = rows;
}

void Growing::append(const void* data, std::size_t rows) {
  if (rows == 0) return;
  const int rank = width_ > 1 ? 2 : 1;
  hsize_t size[2] = {static_cast<hsize_t>(rows_ + rows), static_cast<hsize_t>(width_)};
  check(H5Dset_extent(set_.id(), size), "extending a dataset");
  Handle file_space(H5Dget_space(set_.id()));
  hsize_t start[2] = {static_cast<hsize_t>(rows_), 0};
  hsize_t count[2] = {static_cast<hsize_t>(rows), static_cast<hsize_t>(width_)};
  check(H5Sselect_hyperslab(file_space.id(), H5S_SELECT_SET, start, nullptr, count, nullptr),
        "selecting rows");
  Handle mem_space(H5Screate_simple(rank, count, nullptr));
  check(H5Dwrite(set_.id(), native(type_), mem_space.id(), file_space.id(), H5P_DEFAULT, data),
        "writing rows");
  rows_ += rows;
}

Handle create_file(const std::string& path) {
  Handle f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  if (!f.valid()) throw Error(path + ": cannot create the HDF5 file (is the folder writable?)");
  return f;
}

Handle open_file(const std::string& path) {
  Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!f.valid()) throw Error(path + ": cannot open as an HDF5 file");
  return f;
}

Handle open_file_rw(const std::string& path) {
  Handle f(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
  if (!f.valid()) throw Error(path + ": cannot open as an HDF5 file to continue it");
  return f;
}

Handle open_group(std::int64_t parent, const std::string& name) {
  Handle g(H5Gopen2(parent, name.c_str(), H5P_DEFAULT));
  if (!g.valid()) throw Error("HDF5: no group " + name);
  return g;
}

void remove(std::int64_t parent, const std::string& name) {
  check(H5Ldelete(parent, name.c_str(), H5P_DEFAULT), "removing " + name);
}

namespace {
herr_t collect_name(hid_t, const char* name, const H5L_info_t*, void* out) {
  static_cast<std::vector<std::string>*>(out)->emplace_back(name);
  return 0;
}
}  // namespace

std::vector<std::string> children(std::int64_t parent) {
  std::vector<std::string> names;
  check(H5Literate(parent, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_name, &names),
        "listing a group");
  return names;
}

Handle create_group(std::int64_t parent, const std::string& name) {
  Handle g(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (!g.valid()) throw Error("HDF5: cannot create group " + name);
  return g;
}

void write_string(std::int64_t parent, const std::string& name, const std::string& text) {
  Handle type(H5Tcopy(H5T_C_S1));
  check(H5Tset_size(type.id(), std::max<std::size_t>(1, text.size())), "string type");
  Handle space(H5Screate(H5S_SCALAR));
  Handle set(H5Dcreate2(parent, name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT,
                        H5P_DEFAULT));
  if (!set.valid()) throw Error("HDF5: cannot create " + name);
  const std::string padded = text.empty() ? std::string(1, '\0') : text;
  check(H5Dwrite(set.id(), type.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, padded.data()), "writing " + name);
}

Handle open_dataset(std::int64_t parent, const std::string& name) {
  Handle set(H5Dopen2(parent, name.c_str(), H5P_DEFAULT));
  if (!set.valid()) throw Error("HDF5: no dataset " + name);
  return set;
}

void write_strings(std::int64_t parent, const std::string& name,
                   const std::vector<std::string>& texts) {
  std::size_t width = 1;
  for (const std::string& t : texts) width = std::max(width, t.size());
  std::string packed(width * texts.size(), '\0');
  for (std::size_t k = 0; k < texts.size(); ++k)
    packed.replace(k * width, texts[k].size(), texts[k]);
  Handle type(H5Tcopy(H5T_C_S1));
  check(H5Tset_size(type.id(), width), "string type");
  const hsize_t rows = texts.size();
  Handle space(H5Screate_simple(1, &rows, nullptr));
  Handle set(H5Dcreate2(parent, name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT,
                        H5P_DEFAULT));
  if (!set.valid()) throw Error("HDF5: cannot create " + name);
  if (!texts.empty())
    check(H5Dwrite(set.id(), type.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, packed.data()),
          "writing " + name);
}

void write_attribute(std::int64_t object, const std::string& name, const std::string& text) {
  Handle type(H5Tcopy(H5T_C_S1));
  check(H5Tset_size(type.id(), std::max<std::size_t>(1, text.size())), "string type");
  Handle space(H5Screate(H5S_SCALAR));
  Handle attr(H5Acreate2(object, name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT));
  if (!attr.valid()) throw Error("HDF5: cannot create attribute " + name);
  const std::string padded = text.empty() ? std::string(1, '\0') : text;
  check(H5Awrite(attr.id(), type.id(), padded.data()), "writing attribute " + name);
}

void write_attribute(std::int64_t object, const std::string& name, double value) {
  Handle space(H5Screate(H5S_SCALAR));
  Handle attr(H5Acreate2(object, name.c_str(), H5T_NATIVE_DOUBLE, space.id(), H5P_DEFAULT, H5P_DEFAULT));
  if (!attr.valid()) throw Error("HDF5: cannot create attribute " + name);
  check(H5Awrite(attr.id(), H5T_NATIVE_DOUBLE, &value), "writing attribute " + name);
}

std::string read_attribute(std::int64_t object, const std::string& name) {
  Handle attr(H5Aopen(object, name.c_str(), H5P_DEFAULT));
  if (!attr.valid()) throw Error("HDF5: no attribute " + name);
  Handle type(H5Aget_type(attr.id()));
  if (H5Tget_class(type.id()) != H5T_STRING)
    throw Error("HDF5: attribute " + name + " is not text");
  std::string out(H5Tget_size(type.id()), '\0');
  check(H5Aread(attr.id(), type.id(), out.data()), "reading attribute " + name);
  while (!out.empty() && out.back() == '\0') out.pop_back();
  return out;
}

void write_array(std::int64_t parent, const std::string& name, Type type, int width,
                 const void* data, std::size_t rows) {
  const int rank = width > 1 ? 2 : 1;
  hsize_t dims[2] = {static_cast<hsize_t>(rows), static_cast<hsize_t>(width)};
  Handle space(H5Screate_simple(rank, dims, nullptr));
  Handle set(H5Dcreate2(parent, name.c_str(), native(type), space.id(), H5P_DEFAULT, H5P_DEFAULT,
                        H5P_DEFAULT));
  if (!set.valid()) throw Error("HDF5: cannot create dataset " + name);
  if (rows)
    check(H5Dwrite(set.id(), native(type), H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "writing " + name);
}

void flush(std::int64_t file) { check(H5Fflush(file, H5F_SCOPE_GLOBAL), "flush"); }

bool exists(std::int64_t file, const std::string& path) {
  // check each link of the path in turn (H5Lexists needs the parents to exist)
  std::size_t pos = 0;
  while ((pos = path.find('/', pos + 1)) != std::string::npos)
    if (H5Lexists(file, path.substr(0, pos).c_str(), H5P_DEFAULT) <= 0) return false;
  return H5Lexists(file, path.c_str(), H5P_DEFAULT) > 0;
}

// A shape says nothing about the bytes behind it: a chunked dataset of
// 2^40 rows with no chunk written costs nothing on disk, and reading it
// would allocate terabytes. screwdem writes its datasets uncompressed, so
// a dataset must store at least as many bytes as its shape needs.
static void check_stored(std::int64_t set, const std::string& path, std::size_t elements) {
  if (elements == 0) return;
  Handle type(H5Dget_type(set));
  const std::size_t size = H5Tget_size(type.id());
  const auto stored = static_cast<std::size_t>(H5Dget_storage_size(set));
  if (size == 0 || elements > stored / size)
    throw Error("HDF5: dataset " + path + " has " + std::to_string(elements) + " elements of " +
                std::to_string(size) + " bytes but stores only " + std::to_string(stored) +
                " bytes (a damaged or foreign file)");
}

template <class T>
static std::vector<T> read_all(std::int64_t file, const std::string& path, hid_t type,
                               std::vector<std::size_t>* shape) {
  Handle set(H5Dopen2(file, path.c_str(), H5P_DEFAULT));
  if (!set.valid()) throw Error("HDF5: no dataset " + path);
  Handle space(H5Dget_space(set.id()));
  const int rank = H5Sget_simple_extent_ndims(space.id());
  if (rank < 0 || rank > 3) throw Error("HDF5: unexpected rank of " + path);
  hsize_t dims[3] = {0, 0, 0};
  H5Sget_simple_extent_dims(space.id(), dims, nullptr);
  std::size_t n = 1;
  if (shape) shape->clear();
  for (int k = 0; k < rank; ++k) {
    n *= dims[k];
    if (shape) shape->push_back(dims[k]);
  }
  check_stored(set.id(), path, n);
  std::vector<T> out(n);
  if (n) check(H5Dread(set.id(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "reading " + path);
  return out;
}

std::vector<double> read_doubles(std::int64_t file, const std::string& path,
                                 std::vector<std::size_t>* shape) {
  return read_all<double>(file, path, H5T_NATIVE_DOUBLE, shape);
}

std::vector<std::uint64_t> read_u64(std::int64_t file, const std::string& path) {
  return read_all<std::uint64_t>(file, path, H5T_NATIVE_UINT64, nullptr);
}

std::vector<std::uint32_t> read_u32(std::int64_t file, const std::string& path) {
  return read_all<std::uint32_t>(file, path, H5T_NATIVE_UINT32, nullptr);
}

std::vector<std::int32_t> read_i32(std::int64_t file, const std::string& path) {
  return read_all<std::int32_t>(file, path, H5T_NATIVE_INT32, nullptr);
}

std::string read_string(std::int64_t file, const std::string& path) {
  Handle set(H5Dopen2(file, path.c_str(), H5P_DEFAULT));
  if (!set.valid()) throw Error("HDF5: no dataset " + path);
  Handle type(H5Dget_type(set.id()));
  const std::size_t size = H5Tget_size(type.id());
  Handle space(H5Dget_space(set.id()));
  if (H5Tget_class(type.id()) != H5T_STRING || H5Sget_simple_extent_npoints(space.id()) != 1)
    throw Error("HDF5: dataset " + path + " is not one string");
  check_stored(set.id(), path, 1);
  std::string out(size, '\0');
  check(H5Dread(set.id(), type.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "reading " + path);
  while (!out.empty() && out.back() == '\0') out.pop_back();
  return out;
}

std::vector<std::string> read_strings(std::int64_t file, const std::string& path) {
  Handle set(H5Dopen2(file, path.c_str(), H5P_DEFAULT));
  if (!set.valid()) throw Error("HDF5: no dataset " + path);
  Handle type(H5Dget_type(set.id()));
  Handle space(H5Dget_space(set.id()));
  const std::size_t width = H5Tget_size(type.id());
  const auto rows = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.id()));
  if (H5Tget_class(type.id()) != H5T_STRING) throw Error("HDF5: dataset " + path + " is not text");
  check_stored(set.id(), path, rows);
  std::string packed(width * rows, '\0');
  if (rows > 0)
    check(H5Dread(set.id(), type.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, packed.data()),
          "reading " + path);
  std::vector<std::string> out;
  for (std::size_t k = 0; k < rows; ++k) {
    std::string t = packed.substr(k * width, width);
    t.resize(std::strlen(t.c_str()));
    out.push_back(t);
  }
  return out;
}

}  // namespace screwdem::h5
