// How the closure calibration weighs the measured points (closure_calibration.hpp).
//
// Why: an inhomogeneous run contributes one point per bin, and most bins of a Kolmogorov or
// two-harmonic run lie near its stagnation planes, slow and dense. With one unit weight per bin
// those points decide the fit in log space, and the closure then misses the sheared bins that
// carry the flow, which sets the predicted pressure (P ~ eta gammadot / J). The choices:
//   bins              every IH bin weight 1 (the calibration as first written)
//   phi-intervals     every phi interval of kCalibrationInterval the same total weight, shared
//                     by its IH bins (no phi range dominates through its number of bins)
//   errors            each residual weighted by the point's own inverse log variance
//                     (relative error, floored at kCalibrationErrorFloor)
//   with-homogeneous  IH bins and homogeneous whole-box points, each set with the same total
//                     weight (the homogeneous points sample the sheared states evenly in phi)
// Weights are normalised so that each residual component sums to the number of IH points: the
// collapse priors weigh against the data as with unit weights.
#pragma once

#include <string>
#include <vector>

#include "laws/points.hpp"

namespace densus::analysis {

enum class CalibrationWeighting { bins, phi_intervals, errors, with_homogeneous };

inline constexpr double kCalibrationInterval = 0.02;
inline constexpr double kCalibrationErrorFloor = 0.05;

// "bins", "phi-intervals", "errors", "with-homogeneous"; throws InputError otherwise.
CalibrationWeighting parse_calibration_weighting(const std::string& name);
std::string calibration_weighting_name(CalibrationWeighting w);
std::vector<std::string> calibration_weighting_names();

struct WeightedPoint {
  const Point* point = nullptr;
  double wJ = 1, wmu = 1, wtheta = 1;  // weights of the ln J, ln mu, ln Theta_s residuals
};

// The points the calibration fits, with their weights. Only points with positive J, mu,
// Theta_s; homogeneous points only with with-homogeneous.
std::vector<WeightedPoint> calibration_points(const std::vector<Point>& pts,
                                              CalibrationWeighting weighting);

}  // namespace densus::analysis
