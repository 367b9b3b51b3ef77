// The closure against the measured points, per phi interval: what the prediction inherits.
//
// Why: the closure's RMS miss over all points hides where it misses. The pressure of a
// prediction is set by the sheared bins (P ~ eta gammadot / J), the migration by the slow ones;
// a closure calibrated on all bins can fit the many slow ones and miss the sheared ones by a
// factor 2 with an unchanged RMS. Per interval, the ratio of the closure's geometric mean over
// the interval's points (the closure evaluated at each point's phi) to the points' geometric
// mean shows both. Points: homogeneous and inhomogeneous together (both are states the closure
// must reproduce).
#pragma once

#include <string>
#include <vector>

#include "laws/points.hpp"
#include "predict/predict.hpp"

namespace densus::analysis {

inline constexpr double kCheckInterval = 0.02;
// intervals with fewer points are listed but not counted in the worst ratio
inline constexpr std::size_t kCheckMinPoints = 3;

struct IntervalCheck {
  double phi_lo = 0, phi_hi = 0;
  std::size_t n = 0;                   // points the closure evaluates there
  double J = 0, mu = 0, theta = 0;     // the points' geometric means
  double rJ = 0, rmu = 0, rtheta = 0;  // closure / data (geometric means)
  bool flowing = false;                // centre below phi_J^H, with kCheckMinPoints points or more
};

// phi_JH: the homogeneous jamming point (NaN: every interval counts as flowing).
std::vector<IntervalCheck> closure_interval_check(const Closure& cl, const std::vector<Point>& pts,
                                                  double phi_JH, double width = kCheckInterval);

// The largest |ln ratio| over the flowing intervals, as a factor (NaN when none).
double worst_flowing_ratio(const std::vector<IntervalCheck>& c);

// A text table, one line per interval, and the worst factor over the flowing range.
std::string interval_check_text(const std::vector<IntervalCheck>& c);
void write_interval_check_csv(const std::string& filename, const std::vector<IntervalCheck>& c);

}  // namespace densus::analysis
