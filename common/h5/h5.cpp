#include "h5/h5.hpp"

#include <algorithm>
#include <filesystem>

namespace densus::h5 {

namespace {
// HDF5 prints its own error stack to stderr by default; we turn every failure into an
// exception with our own message instead, so silence the library's printer once.
struct SilenceHdf5 {
  SilenceHdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};
const SilenceHdf5 silence_hdf5;

Handle attr_space(hsize_t n) {
  if (n == 0) return Handle(check_id(H5Screate(H5S_SCALAR), "scalar space"), H5Sclose);
  return Handle(check_id(H5Screate_simple(1, &n, nullptr), "attribute space"), H5Sclose);
}

void write_attr(hid_t obj, const std::string& path, const std::string& name, hid_t type,
                const void* data, hsize_t n) {
  if (H5Aexists(obj, name.c_str()) > 0) check(H5Adelete(obj, name.c_str()), "replace " + name);
  Handle space = attr_space(n);
  Handle a(check_id(H5Acreate2(obj, name.c_str(), type, space.id(), H5P_DEFAULT, H5P_DEFAULT),
                    "create attribute " + path + "@" + name),
           H5Aclose);
  check(H5Awrite(a.id(), type, data), "write attribute " + path + "@" + name);
}

Handle open_attr(hid_t obj, const std::string& path, const std::string& name) {
  if (H5Aexists(obj, name.c_str()) <= 0) throw Error("attribute '" + name + "' missing on " + path);
  return Handle(check_id(H5Aopen(obj, name.c_str(), H5P_DEFAULT), "open " + path + "@" + name),
                H5Aclose);
}

hssize_t attr_points(const Handle& a) {
  Handle space(check_id(H5Aget_space(a.id()), "attribute space"), H5Sclose);
  return H5Sget_simple_extent_npoints(space.id());
}

Handle string_type() {
  Handle t(check_id(H5Tcopy(H5T_C_S1), "string type"), H5Tclose);
  check(H5Tset_size(t.id(), H5T_VARIABLE), "string size");
  check(H5Tset_cset(t.id(), H5T_CSET_UTF8), "string charset");
  return t;
}
}  // namespace

void check(herr_t status, const std::string& what) {
  if (status < 0) throw Error("HDF5: cannot " + what);
}

hid_t check_id(hid_t id, const std::string& what) {
  if (id < 0) throw Error("HDF5: cannot " + what);
  return id;
}

// ---- File ------------------------------------------------------------------------------

File::File(const std::string& filename, Mode mode) : name_(filename) {
  if (mode == Mode::create) {
    // Default (earliest) file format on purpose: the 1.10+ format marks a file "open for
    // writing" in its superblock, so a run killed mid-way leaves a file that cannot be
    // reopened for --resume without h5clear. The writer flushes after every sample instead.
    h_ = Handle(check_id(H5Fcreate(filename.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT),
                         "create file " + filename),
                H5Fclose);
    return;
  }
  if (!std::filesystem::exists(filename)) throw Error("file not found: " + filename);
  if (H5Fis_hdf5(filename.c_str()) <= 0)
    throw Error(filename + " is not an HDF5 file (or is truncated)");
  const unsigned flags = mode == Mode::read ? H5F_ACC_RDONLY : H5F_ACC_RDWR;
  h_ = Handle(check_id(H5Fopen(filename.c_str(), flags, H5P_DEFAULT),
                       "open " + filename + " (damaged or locked file?)"),
              H5Fclose);
}

Group File::root() const {
  return Group(Handle(check_id(H5Gopen2(h_.id(), "/", H5P_DEFAULT), "open /"), H5Gclose), "");
}

void File::flush() const { check(H5Fflush(h_.id(), H5F_SCOPE_GLOBAL), "flush " + name_); }

// ---- Group -----------------------------------------------------------------------------

bool Group::exists(const std::string& name) const {
  // Walk the path one link at a time: H5Lexists fails on a missing intermediate group.
  std::string prefix;
  std::size_t pos = 0;
  while (pos <= name.size()) {
    const std::size_t next = name.find('/', pos);
    const std::string part = name.substr(pos, next == std::string::npos ? next : next - pos);
    prefix += (prefix.empty() ? "" : "/") + part;
    if (H5Lexists(id(), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (next == std::string::npos) break;
    pos = next + 1;
  }
  return true;
}

Group Group::create_group(const std::string& name) const {
  return Group(
      Handle(check_id(H5Gcreate2(id(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                      "create group " + path_ + "/" + name),
             H5Gclose),
      path_ + "/" + name);
}

Group Group::open_group(const std::string& name) const {
  if (!exists(name)) throw Error("group " + path_ + "/" + name + " missing");
  return Group(Handle(check_id(H5Gopen2(id(), name.c_str(), H5P_DEFAULT),
                               "open group " + path_ + "/" + name),
                      H5Gclose),
               path_ + "/" + name);
}

Group Group::require_group(const std::string& name) const {
  return exists(name) ? open_group(name) : create_group(name);
}

std::vector<std::string> Group::children() const {
  std::vector<std::string> out;
  H5Literate(
      id(), H5_INDEX_NAME, H5_ITER_INC, nullptr,
      [](hid_t, const char* n, const H5L_info_t*, void* data) -> herr_t {
        static_cast<std::vector<std::string>*>(data)->emplace_back(n);
        return 0;
      },
      &out);
  return out;
}

bool Group::has_attr(const std::string& name) const { return H5Aexists(id(), name.c_str()) > 0; }

void Group::set_attr(const std::string& name, double v) const {
  write_attr(id(), path_, name, H5T_NATIVE_DOUBLE, &v, 0);
}
void Group::set_attr(const std::string& name, std::int64_t v) const {
  write_attr(id(), path_, name, H5T_NATIVE_INT64, &v, 0);
}
void Group::set_attr(const std::string& name, const std::string& v) const {
  Handle t = string_type();
  const char* p = v.c_str();
  write_attr(id(), path_, name, t.id(), &p, 0);
}
void Group::set_attr(const std::string& name, const std::vector<double>& v) const {
  write_attr(id(), path_, name, H5T_NATIVE_DOUBLE, v.data(), v.size());
}
void Group::set_attr(const std::string& name, const std::vector<std::int64_t>& v) const {
  write_attr(id(), path_, name, H5T_NATIVE_INT64, v.data(), v.size());
}
void Group::set_attr(const std::string& name, const std::vector<std::string>& v) const {
  Handle t = string_type();
  std::vector<const char*> p;
  for (const auto& s : v) p.push_back(s.c_str());
  write_attr(id(), path_, name, t.id(), p.data(), p.size());
}

double Group::attr_double(const std::string& name) const {
  Handle a = open_attr(id(), path_, name);
  if (attr_points(a) != 1) throw Error(path_ + "@" + name + " is not a scalar");
  double v = 0;
  check(H5Aread(a.id(), H5T_NATIVE_DOUBLE, &v), "read " + path_ + "@" + name + " as number");
  return v;
}

std::int64_t Group::attr_int(const std::string& name) const {
  Handle a = open_attr(id(), path_, name);
  if (attr_points(a) != 1) throw Error(path_ + "@" + name + " is not a scalar");
  std::int64_t v = 0;
  check(H5Aread(a.id(), H5T_NATIVE_INT64, &v), "read " + path_ + "@" + name + " as integer");
  return v;
}

std::vector<double> Group::attr_doubles(const std::string& name) const {
  Handle a = open_attr(id(), path_, name);
  std::vector<double> v(static_cast<std::size_t>(attr_points(a)));
  check(H5Aread(a.id(), H5T_NATIVE_DOUBLE, v.data()), "read " + path_ + "@" + name);
  return v;
}

std::string Group::attr_string(const std::string& name) const {
  Handle a = open_attr(id(), path_, name);
  if (attr_points(a) != 1) throw Error(path_ + "@" + name + " is not a scalar string");
  Handle ftype(check_id(H5Aget_type(a.id()), "attribute type"), H5Tclose);
  if (H5Tget_class(ftype.id()) != H5T_STRING) throw Error(path_ + "@" + name + " is not a string");
  if (H5Tis_variable_str(ftype.id()) > 0) {
    Handle t = string_type();
    char* p = nullptr;
    check(H5Aread(a.id(), t.id(), &p), "read " + path_ + "@" + name);
    std::string s = p ? p : "";
    H5free_memory(p);
    return s;
  }
  const std::size_t n = H5Tget_size(ftype.id());
  std::string s(n, '\0');
  check(H5Aread(a.id(), ftype.id(), s.data()), "read " + path_ + "@" + name);
  s.erase(std::find(s.begin(), s.end(), '\0'), s.end());
  return s;
}

std::vector<std::string> Group::attr_names() const {
  std::vector<std::string> out;
  H5Aiterate2(
      id(), H5_INDEX_NAME, H5_ITER_INC, nullptr,
      [](hid_t, const char* n, const H5A_info_t*, void* data) -> herr_t {
        static_cast<std::vector<std::string>*>(data)->emplace_back(n);
        return 0;
      },
      &out);
  return out;
}

hid_t make_extendible(hid_t loc, const std::string& name, hid_t type, const Dims& row_dims,
                      const std::string& full) {
  Dims dims{0}, maxdims{H5S_UNLIMITED}, chunk{1};
  hsize_t row = 1;
  for (hsize_t d : row_dims) {
    dims.push_back(d);
    maxdims.push_back(d);
    chunk.push_back(d);
    row *= d;
  }
  // Small rows (scalars, 3x3 tensors) are grouped 1024 to a chunk; large rows (per-particle
  // arrays) get one row per chunk so a snapshot is one contiguous read.
  if (row < 4096) chunk[0] = 1024;
  Handle space(
      check_id(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), maxdims.data()),
               "dataspace for " + full),
      H5Sclose);
  Handle dcpl(check_id(H5Pcreate(H5P_DATASET_CREATE), "dcpl"), H5Pclose);
  check(H5Pset_chunk(dcpl.id(), static_cast<int>(chunk.size()), chunk.data()), "chunk " + full);
  return check_id(
      H5Dcreate2(loc, name.c_str(), type, space.id(), H5P_DEFAULT, dcpl.id(), H5P_DEFAULT),
      "create dataset " + full);
}

Dataset Group::open_dataset(const std::string& name) const {
  if (!exists(name)) throw Error("dataset " + path_ + "/" + name + " missing");
  return Dataset(Handle(check_id(H5Dopen2(id(), name.c_str(), H5P_DEFAULT),
                                 "open dataset " + path_ + "/" + name),
                        H5Dclose),
                 path_ + "/" + name);
}

// ---- Dataset ---------------------------------------------------------------------------

Dims Dataset::dims() const {
  Handle space(check_id(H5Dget_space(h_.id()), "space of " + path_), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.id());
  if (rank < 0) throw Error("HDF5: rank of " + path_);
  Dims d(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.id(), d.data(), nullptr);
  return d;
}

void Dataset::resize_rows(hsize_t rows) const {
  Dims d = dims();
  d.at(0) = rows;
  check(H5Dset_extent(h_.id(), d.data()), "resize " + path_);
}

// ---- TimeSeries ------------------------------------------------------------------------

TimeSeries TimeSeries::open(const Group& parent, const std::string& name) {
  Group g = parent.open_group(name);
  Dataset s = g.open_dataset("step");
  Dataset t = g.open_dataset("time");
  Dataset v = g.open_dataset("value");
  if (s.rows() != t.rows() || s.rows() != v.rows())
    throw Error("time series " + g.path() + " has step/time/value of different lengths (" +
                std::to_string(s.rows()) + ", " + std::to_string(t.rows()) + ", " +
                std::to_string(v.rows()) + "): truncated file?");
  return TimeSeries(std::move(g), std::move(s), std::move(t), std::move(v));
}

void TimeSeries::truncate_after(std::int64_t last_step) const {
  const auto steps = step_.read_all<std::int64_t>();
  hsize_t keep = 0;
  while (keep < steps.size() && steps[keep] <= last_step) ++keep;
  step_.resize_rows(keep);
  time_.resize_rows(keep);
  value_.resize_rows(keep);
}

}  // namespace densus::h5
