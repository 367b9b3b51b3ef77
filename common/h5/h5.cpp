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

namespace {
Handle file_access(bool latest_format, bool clear_write_mark) {
  Handle fapl(check_id(H5Pcreate(H5P_FILE_ACCESS), "file access list"), H5Pclose);
  if (latest_format)
    check(H5Pset_libver_bounds(fapl.id(), H5F_LIBVER_LATEST, H5F_LIBVER_LATEST),
          "select the HDF5 1.10 file format");
  if (clear_write_mark) {
    // A 1.10-format file records "open for (SWMR) writing" in its superblock; a writer
    // killed by SIGKILL never removes the mark and HDF5 then refuses to reopen the file.
    // "clear_status_flags" is the library's own file-access property that h5clear -s sets;
    // setting it here lets --resume reopen such a file without a separate tool.
    hbool_t clear = true;
    if (H5Pexist(fapl.id(), "clear_status_flags") > 0)
      check(H5Pset(fapl.id(), "clear_status_flags", &clear), "clear the open-for-writing mark");
  }
  return fapl;
}
}  // namespace

File::File(const std::string& filename, Mode mode) : name_(filename) {
  if (mode == Mode::create || mode == Mode::create_live) {
    // Mode::create keeps the earliest format: a file written at once and closed needs
    // nothing newer, and old readers open it. create_live needs the 1.10 format for SWMR.
    Handle fapl = file_access(mode == Mode::create_live, false);
    h_ = Handle(check_id(H5Fcreate(filename.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id()),
                         "create file " + filename),
                H5Fclose);
    return;
  }
  if (!std::filesystem::exists(filename)) throw Error("file not found: " + filename);
  if (H5Fis_hdf5(filename.c_str()) <= 0)
    throw Error(filename + " is not an HDF5 file (or is truncated)");
  if (mode == Mode::read) {
    // SWMR read first: it opens a file while its writer runs (or after it was killed);
    // an earliest-format file refuses it and opens as before.
    Handle fapl = file_access(false, false);
    hid_t id = H5Fopen(filename.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl.id());
    if (id < 0) id = H5Fopen(filename.c_str(), H5F_ACC_RDONLY, fapl.id());
    h_ = Handle(check_id(id, "open " + filename + " (truncated or damaged file?)"), H5Fclose);
    return;
  }
  Handle fapl = file_access(false, true);
  h_ = Handle(check_id(H5Fopen(filename.c_str(), H5F_ACC_RDWR, fapl.id()),
                       "open " + filename +
                           " for writing (damaged file, or open in another "
                           "writer?)"),
              H5Fclose);
}

void File::rename(const std::string& filename) {
  std::error_code ec;
  std::filesystem::rename(name_, filename, ec);
  if (ec) throw Error("cannot rename " + name_ + " to " + filename + ": " + ec.message());
  name_ = filename;
}

bool File::start_swmr() {
  if (swmr_) return true;
  H5F_libver_t low{}, high{};
  Handle fapl(check_id(H5Fget_access_plist(h_.id()), "access list of " + name_), H5Pclose);
  check(H5Pget_libver_bounds(fapl.id(), &low, &high), "format of " + name_);
  H5F_info2_t info{};
  check(H5Fget_info2(h_.id(), &info), "info of " + name_);
  if (info.super.version < 3)
    return false;  // earliest format: no SWMR, the file is flushed as before
  if (low != H5F_LIBVER_LATEST) {
    // Reopened (resume): SWMR writing needs the latest-format bounds on the open file.
    check(H5Fset_libver_bounds(h_.id(), H5F_LIBVER_LATEST, H5F_LIBVER_LATEST),
          "select the HDF5 1.10 format for " + name_);
  }
  check(H5Fstart_swmr_write(h_.id()), "start SWMR writing of " + name_);
  swmr_ = true;
  return true;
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

std::vector<std::string> Group::attr_strings(const std::string& name) const {
  Handle a = open_attr(id(), path_, name);
  Handle ftype(check_id(H5Aget_type(a.id()), "attribute type"), H5Tclose);
  if (H5Tget_class(ftype.id()) != H5T_STRING) throw Error(path_ + "@" + name + " is not a string");
  const auto n = static_cast<std::size_t>(attr_points(a));
  std::vector<std::string> out;
  if (H5Tis_variable_str(ftype.id()) > 0) {
    Handle t = string_type();
    std::vector<char*> p(n, nullptr);
    check(H5Aread(a.id(), t.id(), p.data()), "read " + path_ + "@" + name);
    for (char* c : p) {
      out.emplace_back(c ? c : "");
      H5free_memory(c);
    }
    return out;
  }
  const std::size_t len = H5Tget_size(ftype.id());
  std::vector<char> buf(n * len, '\0');
  check(H5Aread(a.id(), ftype.id(), buf.data()), "read " + path_ + "@" + name);
  for (std::size_t k = 0; k < n; ++k) {
    std::string s(buf.data() + k * len, len);
    s.erase(std::find(s.begin(), s.end(), '\0'), s.end());
    out.push_back(s);
  }
  return out;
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

Dims chunk_shape(const Dims& row_dims, hsize_t element_bytes, hsize_t max_frames) {
  Dims chunk{1};
  hsize_t row = element_bytes;
  for (hsize_t d : row_dims) {
    chunk.push_back(std::max<hsize_t>(d, 1));
    row *= std::max<hsize_t>(d, 1);
  }
  if (row <= kChunkBytes) {
    chunk[0] = std::clamp<hsize_t>(kChunkBytes / row, 1, std::max<hsize_t>(max_frames, 1));
  } else if (chunk.size() > 1) {
    // One frame exceeds the target: split it along the particle dimension into equal
    // pieces (a fixed 1 MiB piece would leave a mostly empty last chunk per frame).
    const hsize_t inner = row / chunk[1];
    const hsize_t pieces = (row + kChunkBytes - 1) / kChunkBytes;
    chunk[1] = std::max<hsize_t>((chunk[1] + pieces - 1) / pieces, 1);
    if (chunk[1] * inner > kChunkBytes) chunk[1] = std::max<hsize_t>(kChunkBytes / inner, 1);
  }
  return chunk;
}

hid_t make_extendible(hid_t loc, const std::string& name, hid_t type, const Dims& row_dims,
                      const Storage& storage, const std::string& full) {
  Dims dims{0}, maxdims{H5S_UNLIMITED};
  for (hsize_t d : row_dims) {
    dims.push_back(d);
    maxdims.push_back(d);
  }
  const Dims chunk = chunk_shape(row_dims, H5Tget_size(type), storage.max_frames);
  Handle space(
      check_id(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), maxdims.data()),
               "dataspace for " + full),
      H5Sclose);
  Handle dcpl(check_id(H5Pcreate(H5P_DATASET_CREATE), "dcpl"), H5Pclose);
  check(H5Pset_chunk(dcpl.id(), static_cast<int>(chunk.size()), chunk.data()), "chunk " + full);
  if (storage.compress) {
    if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) <= 0)
      throw Error("compression requested but this HDF5 has no deflate filter: " + full);
    check(H5Pset_shuffle(dcpl.id()), "shuffle filter for " + full);
    check(H5Pset_deflate(dcpl.id(), static_cast<unsigned>(storage.deflate_level)),
          "deflate filter for " + full);
  }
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

Dims Dataset::chunk() const {
  Handle dcpl(check_id(H5Dget_create_plist(h_.id()), "creation list of " + path_), H5Pclose);
  if (H5Pget_layout(dcpl.id()) != H5D_CHUNKED) return {};
  Dims c(dims().size());
  check(H5Pget_chunk(dcpl.id(), static_cast<int>(c.size()), c.data()), "chunk of " + path_);
  return c;
}

bool Dataset::compressed() const {
  Handle dcpl(check_id(H5Dget_create_plist(h_.id()), "creation list of " + path_), H5Pclose);
  return H5Pget_filter_by_id2(dcpl.id(), H5Z_FILTER_DEFLATE, nullptr, nullptr, nullptr, 0, nullptr,
                              nullptr) >= 0;
}

void Dataset::flush() const { check(H5Dflush(h_.id()), "flush " + path_); }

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
  // Unequal lengths are an interrupted append (see samples()), not an error.
  return TimeSeries(std::move(g), std::move(s), std::move(t), std::move(v));
}

hsize_t TimeSeries::samples() const {
  return std::min({step_.rows(), time_.rows(), value_.rows()});
}

void TimeSeries::truncate_after(std::int64_t last_step) const {
  const auto steps = step_.read_rows<std::int64_t>(0, samples());
  hsize_t keep = 0;
  while (keep < steps.size() && steps[keep] <= last_step) ++keep;
  step_.resize_rows(keep);
  time_.resize_rows(keep);
  value_.resize_rows(keep);
}

}  // namespace densus::h5
