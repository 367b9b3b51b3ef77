#include "predict/calibration_weighting.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.hpp"

namespace densus::analysis {

namespace {
const std::vector<std::pair<std::string, CalibrationWeighting>>& table() {
  static const std::vector<std::pair<std::string, CalibrationWeighting>> t = {
      {"bins", CalibrationWeighting::bins},
      {"phi-intervals", CalibrationWeighting::phi_intervals},
      {"errors", CalibrationWeighting::errors},
      {"with-homogeneous", CalibrationWeighting::with_homogeneous}};
  return t;
}

bool usable(const Point& p) {
  return p.J > 0 && p.mu > 0 && p.theta > 0 && std::isfinite(p.phi) && std::isfinite(p.J) &&
         std::isfinite(p.mu) && std::isfinite(p.theta);
}

// inverse variance of ln X from X's error, the error floored relative to X
double inverse_log_variance(double value, double error) {
  const double rel = std::isfinite(error) && error > 0 ? error / std::abs(value) : 0.0;
  const double s = std::max(rel, kCalibrationErrorFloor);
  return 1 / (s * s);
}

// scales one component so that its weights sum to n
void normalise(std::vector<WeightedPoint>& v, double WeightedPoint::*w, double n) {
  double s = 0;
  for (const auto& p : v) s += p.*w;
  if (s > 0)
    for (auto& p : v) p.*w *= n / s;
}
}  // namespace

CalibrationWeighting parse_calibration_weighting(const std::string& name) {
  for (const auto& [n, w] : table())
    if (n == name) return w;
  throw InputError("unknown calibration weighting '" + name +
                   "' (bins, phi-intervals, errors, with-homogeneous)");
}

std::string calibration_weighting_name(CalibrationWeighting w) {
  for (const auto& [n, v] : table())
    if (v == w) return n;
  return "?";
}

std::vector<std::string> calibration_weighting_names() {
  std::vector<std::string> out;
  for (const auto& [n, w] : table()) out.push_back(n);
  return out;
}

std::vector<WeightedPoint> calibration_points(const std::vector<Point>& pts,
                                              CalibrationWeighting weighting) {
  std::vector<WeightedPoint> out;
  std::size_t n_ih = 0, n_h = 0;
  for (const auto& p : pts) {
    if (!usable(p)) continue;
    if (p.homogeneous && weighting != CalibrationWeighting::with_homogeneous) continue;
    out.push_back({&p});
    (p.homogeneous ? n_h : n_ih) += 1;
  }
  const double n = static_cast<double>(n_ih);
  switch (weighting) {
    case CalibrationWeighting::bins:
      break;
    case CalibrationWeighting::phi_intervals: {
      std::map<long, std::size_t> count;
      const auto key = [](const Point& p) {
        return static_cast<long>(std::floor(p.phi / kCalibrationInterval));
      };
      for (const auto& w : out) ++count[key(*w.point)];
      for (auto& w : out) w.wJ = w.wmu = w.wtheta = 1.0 / static_cast<double>(count[key(*w.point)]);
      break;
    }
    case CalibrationWeighting::errors:
      for (auto& w : out) {
        const Point& p = *w.point;
        w.wJ = inverse_log_variance(p.J, p.J_err);
        w.wmu = inverse_log_variance(p.mu, p.mu_err);
        w.wtheta = inverse_log_variance(p.theta, p.theta_err);
      }
      break;
    case CalibrationWeighting::with_homogeneous:
      if (n_h > 0)
        for (auto& w : out)
          if (w.point->homogeneous) w.wJ = w.wmu = w.wtheta = n / static_cast<double>(n_h);
      break;
  }
  normalise(out, &WeightedPoint::wJ, n);
  normalise(out, &WeightedPoint::wmu, n);
  normalise(out, &WeightedPoint::wtheta, n);
  return out;
}

}  // namespace densus::analysis
