// Reader for densus run files (docs/FILE_FORMAT.md). Validates the layout on open so that
// foreign, truncated or incomplete files fail with a message naming what is missing, and
// then streams snapshots one at a time (memory independent of the number of snapshots).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "h5/h5.hpp"
#include "params/parameter_table.hpp"

namespace densus::analysis {

// All /parameters attributes, numeric and string, plus typed accessors with defaults. Read a
// run parameter by its declaration, number(params::find("mu_p")): the name and the value
// assumed for a file without it then come from the parameter table.
struct RunParameters {
  std::map<std::string, double> numbers;
  std::map<std::string, std::string> strings;
  double number(const std::string& name, double fallback) const;
  std::string string(const std::string& name, const std::string& fallback) const;
  double number(const params::Parameter& p) const { return number(std::string(p.name), p.absent); }
  std::string string(const params::Parameter& p) const {
    return string(std::string(p.name), std::string(p.absent_text));
  }
  std::string flow() const { return string(params::find("flow")); }
  bool homogeneous() const { return flow() == "simple_shear"; }
};

// One scalar time series from /observables.
struct Series {
  std::vector<double> time;
  std::vector<double> value;
};

// Which particle set a snapshot describes: the member spheres (/particles/all) or the rigid
// bodies (/particles/bodies, rods).
enum class ParticleSet { spheres, bodies };

// One configuration, flattened row-major: position/velocity [n][3], stress [n][3][3].
struct Frame {
  std::int64_t step = 0;
  double time = 0;
  std::vector<double> position, velocity, stress;
  std::size_t size() const { return position.size() / 3; }
};

class RunReader {
 public:
  explicit RunReader(const std::string& filename);

  const std::string& filename() const { return filename_; }
  const RunParameters& parameters() const { return params_; }
  // Box edges of the first snapshot. Pressure-imposed runs (docs/pressure_control.md) store
  // the edges as a time series: box_height(k) is then Ly of snapshot k (else box()[1]).
  const std::array<double, 3>& box() const { return box_; }
  bool dynamic_box() const { return !heights_.empty(); }
  double box_height(std::size_t k) const { return heights_.empty() ? box_[1] : heights_.at(k); }
  std::size_t n_particles() const { return radius_.size(); }
  const std::vector<double>& radius() const { return radius_; }
  // Rods: body index per member sphere (-1 free sphere); empty when the file has no bodies.
  const std::vector<std::int32_t>& body() const { return body_; }
  bool has_bodies() const { return n_bodies_ > 0; }
  // Runs with walls (docs/walls.md): 0 suspension, 1 bottom wall, 2 top wall particle; empty
  // without walls.
  const std::vector<std::int32_t>& wall() const { return wall_; }
  bool has_walls() const { return !wall_.empty(); }
  std::size_t n_bodies() const { return n_bodies_; }
  // Number of complete snapshots (position, velocity and stress all present).
  std::size_t n_snapshots() const { return times_.size(); }
  const std::vector<double>& snapshot_times() const { return times_; }
  // Reads snapshot k of the chosen set into `frame` (reusing its storage).
  void read(std::size_t k, ParticleSet set, Frame& frame) const;
  bool has_observable(const std::string& name) const;
  Series observable(const std::string& name) const;  // scalar series; throws if absent
  // In-run sums of the profiles (/observables/profile_sums, profiles/profile_sums.hpp).
  bool has_profile_sums() const;
  const h5::File& file() const { return file_; }
  // Notes about the file (e.g. unequal series lengths after a crash); empty when clean.
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  // the constructor's steps: the box (edge_rows: [T, 3] where it changes), the particle
  // series and their common length, the rigid bodies
  std::vector<double> read_box(const h5::Group& all);
  void read_series(const h5::Group& all, const std::vector<double>& edge_rows);
  void read_bodies(const h5::Group& root, const h5::Group& all);

  std::string filename_;
  h5::File file_;
  RunParameters params_;
  std::array<double, 3> box_{};
  std::vector<double> heights_;
  std::vector<double> radius_;
  std::vector<std::int32_t> body_;
  std::vector<std::int32_t> wall_;
  std::size_t n_bodies_ = 0;
  std::vector<double> times_;
  std::vector<std::int64_t> steps_;
  std::vector<std::string> warnings_;
};

}  // namespace densus::analysis
