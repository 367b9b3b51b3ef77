// Thin RAII layer over the HDF5 C API, shared by the engine's writer and the analysis
// reader. It knows nothing about densus physics; the H5MD layout lives in docs/FILE_FORMAT.md.
//
// Errors: every failing HDF5 call throws densus::h5::Error naming the file/object, so a
// bad, truncated or foreign file gives a message instead of a crash.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace densus::h5 {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Owns one hid_t and closes it with the matching H5*close.
class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*closer)(hid_t)) : id_(id), closer_(closer) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, -1)), closer_(o.closer_) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, -1);
      closer_ = o.closer_;
    }
    return *this;
  }
  ~Handle() { reset(); }
  hid_t id() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  void reset() {
    if (id_ >= 0 && closer_) closer_(id_);
    id_ = -1;
  }
  hid_t id_ = -1;
  herr_t (*closer_)(hid_t) = nullptr;
};

using Dims = std::vector<hsize_t>;

// How an extendible (time-series) dataset is stored. Chunks are sized in bytes, not rows:
// about kChunkBytes each, never deeper than `max_frames` rows, and split along the second
// dimension when one row alone is larger (N >= ~44000 particles for positions).
struct Storage {
  hsize_t max_frames = 256;  // 2 KiB of scalars; per-particle series: kParticleFrames
  bool compress = false;     // lossless: byte shuffle + deflate
  int deflate_level = 1;     // with shuffle, higher levels gain little and cost much
};
constexpr hsize_t kChunkBytes = hsize_t{1} << 20;
constexpr hsize_t kParticleFrames = 4;
// Chunk shape (frames first) for rows of `row_dims` elements of `element_bytes` each.
Dims chunk_shape(const Dims& row_dims, hsize_t element_bytes, hsize_t max_frames);

// Maps C++ element types to HDF5 native types.
template <class T>
hid_t native_type();
template <>
inline hid_t native_type<double>() {
  return H5T_NATIVE_DOUBLE;
}
template <>
inline hid_t native_type<float>() {
  return H5T_NATIVE_FLOAT;
}
template <>
inline hid_t native_type<std::int64_t>() {
  return H5T_NATIVE_INT64;
}
template <>
inline hid_t native_type<std::int32_t>() {
  return H5T_NATIVE_INT32;
}

class Dataset;

// A group (or the file's root group). Attribute and dataset helpers live here.
class Group {
 public:
  Group(Handle h, std::string path) : h_(std::move(h)), path_(std::move(path)) {}
  const std::string& path() const { return path_; }
  hid_t id() const { return h_.id(); }

  bool exists(const std::string& name) const;  // child link (group or dataset)
  Group create_group(const std::string& name) const;
  Group open_group(const std::string& name) const;     // throws naming the missing group
  Group require_group(const std::string& name) const;  // open or create
  std::vector<std::string> children() const;

  bool has_attr(const std::string& name) const;
  void set_attr(const std::string& name, double v) const;
  void set_attr(const std::string& name, std::int64_t v) const;
  void set_attr(const std::string& name, int v) const { set_attr(name, std::int64_t{v}); }
  void set_attr(const std::string& name, bool v) const { set_attr(name, std::int64_t{v}); }
  void set_attr(const std::string& name, const std::string& v) const;
  void set_attr(const std::string& name, const char* v) const { set_attr(name, std::string(v)); }
  void set_attr(const std::string& name, const std::vector<double>& v) const;
  void set_attr(const std::string& name, const std::vector<std::int64_t>& v) const;
  void set_attr(const std::string& name, const std::vector<std::string>& v) const;
  double attr_double(const std::string& name) const;
  std::int64_t attr_int(const std::string& name) const;
  std::string attr_string(const std::string& name) const;
  std::vector<double> attr_doubles(const std::string& name) const;
  // A string attribute of any length (a scalar one gives one string).
  std::vector<std::string> attr_strings(const std::string& name) const;
  std::vector<std::string> attr_names() const;

  // Fixed-size dataset written at once.
  template <class T>
  void write(const std::string& name, const T* data, const Dims& dims) const;
  // Dataset whose first dimension is unlimited and starts at 0 rows; rows have shape
  // `row_dims`; chunked after `storage` (see chunk_shape) so appends are cheap.
  template <class T>
  Dataset create_extendible(const std::string& name, const Dims& row_dims,
                            const Storage& storage = {}) const;
  Dataset open_dataset(const std::string& name) const;

 private:
  Handle h_;
  std::string path_;
};

class Dataset {
 public:
  Dataset(Handle h, std::string path) : h_(std::move(h)), path_(std::move(path)) {}
  const std::string& path() const { return path_; }
  Dims dims() const;
  hsize_t rows() const { return dims().at(0); }
  // Appends `n_rows` rows (row shape = dims()[1:]) to an extendible dataset.
  template <class T>
  void append(const T* data, hsize_t n_rows = 1) const;
  // Shrinks (or grows) the first dimension, used when resuming from a checkpoint.
  void resize_rows(hsize_t rows) const;
  // Chunk shape ([] for a contiguous dataset) and whether it is deflate-compressed.
  Dims chunk() const;
  bool compressed() const;
  // Writes buffered data and metadata of this dataset (SWMR readers see it afterwards).
  void flush() const;
  // Reads rows [first, first+count) into a flat vector.
  template <class T>
  std::vector<T> read_rows(hsize_t first, hsize_t count) const;
  template <class T>
  std::vector<T> read_all() const {
    auto d = dims();
    return read_rows<T>(0, d.empty() ? 1 : d[0]);
  }

 private:
  Handle h_;
  std::string path_;
};

class File {
 public:
  // create: earliest file format (results, checkpoints: written at once, then closed).
  // create_live: HDF5 1.10 format, for files that grow while others read them: call
  // start_swmr() once every group, dataset and attribute exists (SWMR: single writer,
  // multiple readers). read opens SWMR-readable when the file allows it, so a file that is
  // being written (or whose writer was killed) opens read-only; read_write clears the "open
  // for writing" mark a killed writer leaves, as `h5clear -s` does.
  enum class Mode { read, read_write, create, create_live };
  File(const std::string& filename, Mode mode);
  Group root() const;
  void flush() const;
  // Switches a create_live (or read_write on a 1.10-format) file to SWMR writing. Returns
  // false, doing nothing, for an earliest-format file (runs written before densus 0.3).
  bool start_swmr();
  bool swmr() const { return swmr_; }
  const std::string& name() const { return name_; }
  // Moves the open file to `filename` (POSIX rename: readers see the old name or the new).
  void rename(const std::string& filename);

 private:
  Handle h_;
  std::string name_;
  bool swmr_ = false;
};

// H5MD time-series element: a group holding `step` (int64, T), `time` (double, T) and
// `value` (T x row_dims). append() adds one sample to all three.
class TimeSeries {
 public:
  template <class T = double>
  static TimeSeries create(const Group& parent, const std::string& name, const Dims& row_dims,
                           const Storage& value_storage = {});
  static TimeSeries open(const Group& parent, const std::string& name);
  template <class T = double>
  void append(std::int64_t step, double time, const T* data) const;
  // Complete samples: a writer killed inside append() leaves value, time and step of
  // unequal lengths; only the rows present in all three count.
  hsize_t samples() const;
  // Drops every sample with step > last_step (used when resuming).
  void truncate_after(std::int64_t last_step) const;
  const Dataset& step() const { return step_; }
  const Dataset& time() const { return time_; }
  const Dataset& value() const { return value_; }

 private:
  TimeSeries(Group g, Dataset s, Dataset t, Dataset v)
      : group_(std::move(g)), step_(std::move(s)), time_(std::move(t)), value_(std::move(v)) {}
  Group group_;
  Dataset step_, time_, value_;
};

void check(herr_t status, const std::string& what);
hid_t check_id(hid_t id, const std::string& what);

// ---- template definitions -------------------------------------------------------------

template <class T>
void Group::write(const std::string& name, const T* data, const Dims& dims) const {
  Handle space(check_id(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                        "dataspace for " + path_ + "/" + name),
               H5Sclose);
  Handle ds(check_id(H5Dcreate2(id(), name.c_str(), native_type<T>(), space.id(), H5P_DEFAULT,
                                H5P_DEFAULT, H5P_DEFAULT),
                     "create dataset " + path_ + "/" + name),
            H5Dclose);
  check(H5Dwrite(ds.id(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
        "write " + path_ + "/" + name);
}

hid_t make_extendible(hid_t loc, const std::string& name, hid_t type, const Dims& row_dims,
                      const Storage& storage, const std::string& full);

template <class T>
Dataset Group::create_extendible(const std::string& name, const Dims& row_dims,
                                 const Storage& storage) const {
  const std::string full = path_ + "/" + name;
  return Dataset(
      Handle(make_extendible(id(), name, native_type<T>(), row_dims, storage, full), H5Dclose),
      full);
}

template <class T>
void Dataset::append(const T* data, hsize_t n_rows) const {
  Dims d = dims();
  Dims newd = d;
  newd[0] += n_rows;
  check(H5Dset_extent(h_.id(), newd.data()), "extend " + path_);
  Handle fspace(check_id(H5Dget_space(h_.id()), "space of " + path_), H5Sclose);
  Dims start(d.size(), 0), count = newd;
  start[0] = d[0];
  count[0] = n_rows;
  check(H5Sselect_hyperslab(fspace.id(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                            nullptr),
        "select " + path_);
  Handle mspace(check_id(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr),
                         "memspace " + path_),
                H5Sclose);
  check(H5Dwrite(h_.id(), native_type<T>(), mspace.id(), fspace.id(), H5P_DEFAULT, data),
        "append to " + path_);
}

template <class T>
std::vector<T> Dataset::read_rows(hsize_t first, hsize_t count) const {
  Dims d = dims();
  if (d.empty()) {  // scalar dataset
    std::vector<T> out(1);
    check(H5Dread(h_.id(), native_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()),
          "read " + path_);
    return out;
  }
  if (first + count > d[0])
    throw Error("read " + path_ + ": rows [" + std::to_string(first) + ", " +
                std::to_string(first + count) + ") beyond its " + std::to_string(d[0]) +
                " rows (truncated file?)");
  hsize_t row = 1;
  for (std::size_t k = 1; k < d.size(); ++k) row *= d[k];
  std::vector<T> out(static_cast<std::size_t>(row * count));
  if (count == 0) return out;
  Handle fspace(check_id(H5Dget_space(h_.id()), "space of " + path_), H5Sclose);
  Dims start(d.size(), 0), cnt = d;
  start[0] = first;
  cnt[0] = count;
  check(
      H5Sselect_hyperslab(fspace.id(), H5S_SELECT_SET, start.data(), nullptr, cnt.data(), nullptr),
      "select " + path_);
  Handle mspace(
      check_id(H5Screate_simple(static_cast<int>(cnt.size()), cnt.data(), nullptr), "memspace"),
      H5Sclose);
  check(H5Dread(h_.id(), native_type<T>(), mspace.id(), fspace.id(), H5P_DEFAULT, out.data()),
        "read " + path_);
  return out;
}

template <class T>
TimeSeries TimeSeries::create(const Group& parent, const std::string& name, const Dims& row_dims,
                              const Storage& value_storage) {
  Group g = parent.create_group(name);
  Dataset s = g.create_extendible<std::int64_t>("step", {});
  Dataset t = g.create_extendible<double>("time", {});
  Dataset v = g.create_extendible<T>("value", row_dims, value_storage);
  return TimeSeries(std::move(g), std::move(s), std::move(t), std::move(v));
}

template <class T>
void TimeSeries::append(std::int64_t step, double time, const T* data) const {
  // Value first, step last: a reader (or a resume) that sees a step sees its whole sample.
  value_.append(data);
  time_.append(&time);
  step_.append(&step);
}

}  // namespace densus::h5
