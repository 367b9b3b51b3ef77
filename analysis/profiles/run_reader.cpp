#include "profiles/run_reader.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.hpp"

namespace densus::analysis {

void require(bool ok, const std::string& name, double value, const std::string& allowed) {
  if (ok) return;
  std::ostringstream s;
  s << name << " = " << value << " is out of range; allowed: " << allowed;
  throw InputError(s.str());
}

double RunParameters::number(const std::string& name, double fallback) const {
  auto it = numbers.find(name);
  return it == numbers.end() ? fallback : it->second;
}

std::string RunParameters::string(const std::string& name, const std::string& fallback) const {
  auto it = strings.find(name);
  return it == strings.end() ? fallback : it->second;
}

namespace {

std::string where(const std::string& file) { return file + ": "; }

// Checks that a time-series group has step/time/value with value rows shaped `row`.
hsize_t check_series(const h5::Group& g, const std::string& name, const h5::Dims& row,
                     const std::string& file) {
  if (!g.exists(name))
    throw InputError(where(file) + "time series " + g.path() + "/" + name + " missing");
  const auto ts = h5::TimeSeries::open(g, name);
  const auto d = ts.value().dims();
  if (d.size() != row.size() + 1 || !std::equal(row.begin(), row.end(), d.begin() + 1)) {
    std::ostringstream s;
    s << where(file) << g.path() << "/" << name << "/value has shape [";
    for (std::size_t k = 0; k < d.size(); ++k) s << (k ? "," : "") << d[k];
    s << "], expected [T";
    for (auto r : row) s << "," << r;
    s << "]";
    throw InputError(s.str());
  }
  return std::min({ts.value().rows(), ts.time().rows(), ts.step().rows()});
}

// The scalar attributes of /parameters: numbers where they read as one, else strings.
// Vectors (e.g. the list of engines) are skipped, as Group::attr_string expects a scalar.
RunParameters read_parameters(const h5::Group& pg) {
  RunParameters params;
  for (const auto& name : pg.attr_names()) {
    h5::Handle attr(
        h5::check_id(H5Aopen(pg.id(), name.c_str(), H5P_DEFAULT), "open /parameters@" + name),
        H5Aclose);
    h5::Handle space(h5::check_id(H5Aget_space(attr.id()), "space of /parameters@" + name),
                     H5Sclose);
    if (H5Sget_simple_extent_npoints(space.id()) != 1) continue;
    try {
      params.numbers[name] = pg.attr_double(name);
    } catch (const h5::Error&) {
      try {
        params.strings[name] = pg.attr_string(name);
      } catch (const h5::Error&) {
        // exotic attribute type: not needed by the analysis
      }
    }
  }
  return params;
}

}  // namespace

std::vector<double> RunReader::read_box(const h5::Group& all) {
  const auto box_group = all.open_group("box");
  std::vector<double> edges;
  std::vector<double> edge_rows;  // [T, 3] when the box changes
  if (box_group.exists("edges/value")) {
    const auto es = h5::TimeSeries::open(box_group, "edges");
    const auto d = es.value().dims();
    if (d.size() != 2 || d[1] != 3 || es.samples() == 0)
      throw InputError(where(filename_) + "/particles/all/box/edges/value is not [T, 3]");
    edge_rows = es.value().read_rows<double>(0, es.samples());
    edges.assign(edge_rows.begin(), edge_rows.begin() + 3);
  } else {
    edges = box_group.open_dataset("edges").read_all<double>();
  }
  if (edges.size() != 3) throw InputError(where(filename_) + "/particles/all/box/edges is not [3]");
  for (int k = 0; k < 3; ++k) {
    box_[static_cast<std::size_t>(k)] = edges[static_cast<std::size_t>(k)];
    if (!(edges[static_cast<std::size_t>(k)] > 0))
      throw InputError(where(filename_) + "box edge " + std::to_string(k) + " is not positive");
  }
  return edge_rows;
}

void RunReader::read_series(const h5::Group& all, const std::vector<double>& edge_rows) {
  const hsize_t n = radius_.size();
  hsize_t rows = check_series(all, "position", {n, 3}, filename_);
  rows = std::min(rows, check_series(all, "velocity", {n, 3}, filename_));
  rows = std::min(rows, check_series(all, "stress", {n, 3, 3}, filename_));
  const auto pos = h5::TimeSeries::open(all, "position");
  if (pos.samples() != rows || h5::TimeSeries::open(all, "stress").samples() != rows)
    warnings_.push_back(
        "position/velocity/stress have unequal lengths (interrupted run?); using "
        "the first " +
        std::to_string(rows) + " complete snapshots");
  if (!edge_rows.empty()) {
    // The box is sampled with the snapshots; a run cut between the two writes has one less.
    rows = std::min<hsize_t>(rows, edge_rows.size() / 3);
    for (hsize_t k = 0; k < rows; ++k) {
      heights_.push_back(edge_rows[3 * k + 1]);
      if (!(heights_.back() > 0))
        throw InputError(where(filename_) + "box height of snapshot " + std::to_string(k) +
                         " is not positive");
    }
  }
  times_ = pos.time().read_rows<double>(0, rows);
  steps_ = pos.step().read_rows<std::int64_t>(0, rows);
}

void RunReader::read_bodies(const h5::Group& root, const h5::Group& all) {
  if (!(all.exists("body") && root.exists("particles/bodies"))) return;
  const hsize_t n = radius_.size();
  body_ = all.open_dataset("body").read_all<std::int32_t>();
  if (body_.size() != n) throw InputError(where(filename_) + "/particles/all/body is not [N]");
  const auto bodies = root.open_group("particles/bodies");
  const auto bpos = h5::TimeSeries::open(bodies, "position");
  const auto bd = bpos.value().dims();
  if (bd.size() != 3) throw InputError(where(filename_) + "/particles/bodies/position malformed");
  n_bodies_ = bd[1];
  const hsize_t nb = n_bodies_;
  hsize_t brows = check_series(bodies, "position", {nb, 3}, filename_);
  brows = std::min(brows, check_series(bodies, "velocity", {nb, 3}, filename_));
  brows = std::min(brows, check_series(bodies, "stress", {nb, 3, 3}, filename_));
  if (brows < times_.size()) {
    warnings_.push_back("body series shorter than particle series; truncating");
    times_.resize(brows);
    steps_.resize(brows);
  }
  for (auto b : body_)
    if (b >= static_cast<std::int32_t>(n_bodies_))
      throw InputError(where(filename_) + "/particles/all/body refers to a missing body");
}

RunReader::RunReader(const std::string& filename)
    : filename_(filename), file_(filename, h5::File::Mode::read) {
  const auto root = file_.root();
  if (!root.exists("h5md"))
    throw InputError(where(filename) +
                     "not an H5MD run file (group /h5md missing); densus-analyze reads files "
                     "written by the densus engine, see docs/FILE_FORMAT.md");
  for (const char* g : {"parameters", "particles/all", "particles/all/box"})
    if (!root.exists(g)) throw InputError(where(filename) + "group /" + g + " missing");
  params_ = read_parameters(root.open_group("parameters"));
  const auto all = root.open_group("particles/all");
  const std::vector<double> edge_rows = read_box(all);
  if (!all.exists("radius"))
    throw InputError(where(filename) + "dataset /particles/all/radius missing");
  radius_ = all.open_dataset("radius").read_all<double>();
  if (all.exists("wall")) {
    wall_ = all.open_dataset("wall").read_all<std::int32_t>();
    if (wall_.size() != radius_.size())
      throw InputError(where(filename_) + "/particles/all/wall is not [N]");
  }
  if (radius_.empty())
    throw InputError(where(filename) + "no particles (/particles/all/radius is empty)");
  read_series(all, edge_rows);
  read_bodies(root, all);
}

void RunReader::read(std::size_t k, ParticleSet set, Frame& frame) const {
  if (k >= times_.size())
    throw InputError(where(filename_) + "snapshot " + std::to_string(k) + " beyond the " +
                     std::to_string(times_.size()) + " stored");
  if (set == ParticleSet::bodies && !has_bodies())
    throw InputError(where(filename_) + "file has no rigid bodies (/particles/bodies missing)");
  const auto g =
      file_.root().open_group(set == ParticleSet::bodies ? "particles/bodies" : "particles/all");
  frame.step = steps_[k];
  frame.time = times_[k];
  frame.position = h5::TimeSeries::open(g, "position").value().read_rows<double>(k, 1);
  frame.velocity = h5::TimeSeries::open(g, "velocity").value().read_rows<double>(k, 1);
  frame.stress = h5::TimeSeries::open(g, "stress").value().read_rows<double>(k, 1);
}

bool RunReader::has_observable(const std::string& name) const {
  return file_.root().exists("observables/" + name + "/value");
}

bool RunReader::has_profile_sums() const { return file_.root().exists("observables/profile_sums"); }

Series RunReader::observable(const std::string& name) const {
  if (!has_observable(name))
    throw InputError(where(filename_) + "time series /observables/" + name + " missing");
  const auto ts = h5::TimeSeries::open(file_.root().open_group("observables"), name);
  const hsize_t rows = std::min(ts.time().rows(), ts.value().rows());
  Series s;
  s.time = ts.time().read_rows<double>(0, rows);
  s.value = ts.value().read_rows<double>(0, rows);
  if (s.value.size() != s.time.size())
    throw InputError(where(filename_) + "/observables/" + name + " is not a scalar series");
  return s;
}

}  // namespace densus::analysis
