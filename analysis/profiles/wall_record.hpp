// What a profile file of a wall-bounded run (docs/walls.md) records about its walls: where they
// are and how they drive the flow (from the run's /parameters), and what they took over the
// profile's time window (the run's /observables wall_stress_bottom, wall_stress_top and
// drag_force, block-averaged). With it a profile file, or a seed average of several, is
// enough for the wall-bounded momentum balance (`balance`) and for `predict` between walls.
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "h5/h5.hpp"

namespace densus::analysis {

class RunReader;

// A 3-vector time average (x, y, z) and its standard error.
struct VectorMean {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  std::array<double, 3> value{nan, nan, nan}, error{nan, nan, nan};
};

struct WallRecord {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  bool on = false;                     // false: a run without walls
  std::string flow;                    // couette, channel or tabulated (/parameters@walls)
  double y_bottom = nan, y_top = nan;  // the wall planes
  double v_bottom = 0, v_top = 0;      // the walls' velocities along x
  double u_max = nan;                  // channel: the centre-line speed of U(y)
  // tabulated: U_x samples at y_bottom + k (y_top - y_bottom) / (n - 1), both walls included
  std::vector<double> flow_samples;
  // over the profile's window: the force per wall area Lx Lz on each wall (x: shear, y:
  // normal) and the drag on the suspension per wall area; n_samples observable samples
  std::size_t n_samples = 0;
  VectorMean bottom, top, drag;
};

// The walls of `run` (on = false without walls) and their stresses averaged over the samples
// with t0 <= t <= t1 (errors: Flyvbjerg–Petersen blocking). A run file without the wall
// observables gives NaN stresses and n_samples 0. Throws InputError naming the parameter when
// the run has wall particles but not the walls' /parameters.
WallRecord wall_record_of_run(const RunReader& run, double t0, double t1);

// U_x(y) of the walls' flow (docs/walls.md): Couette linear between the wall velocities,
// channel plane Poiseuille, tabulated a natural cubic spline through the samples; outside the
// gap the nearer wall's velocity.
double wall_flow_ux(const WallRecord& w, double y);

// /walls of a profile file: written when w.on; read gives on = false without the group.
void write_wall_record(const h5::Group& root, const WallRecord& w);
WallRecord read_wall_record(const h5::Group& root, const std::string& filename);

}  // namespace densus::analysis
