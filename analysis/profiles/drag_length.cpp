#include "profiles/drag_length.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "core/error.hpp"
#include "core/text_io.hpp"

namespace densus::analysis {

double drag_length(double total_volume, double sum_radii, double a) {
  require(std::isfinite(sum_radii) && sum_radii > 0, "sum of drag radii", sum_radii, "> 0");
  require(std::isfinite(a) && a > 0, "a", a, "> 0");
  return 3 * total_volume / (4 * std::numbers::pi * a * a * sum_radii);
}

double drag_length_spheres(const std::vector<double>& radii, double a) {
  double v = 0, s = 0;
  for (const double r : radii) {
    v += 4.0 / 3.0 * std::numbers::pi * r * r * r;
    s += r;
  }
  return drag_length(v, s, a);
}

double rod_union_volume(std::size_t n_s, double r, double s) {
  require(n_s >= 1, "n_s", static_cast<double>(n_s), ">= 1");
  require(s > 0 && s <= 2 * r, "spacing", s, "0 < s <= 2 r (a connected rod)");
  const double sphere = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  // lens of two spheres of radius r at centre distance s: pi (2r - s)^2 (s^2 + 4 r s) / (12 s)
  const double lens = std::numbers::pi * (2 * r - s) * (2 * r - s) * (s * s + 4 * r * s) / (12 * s);
  return static_cast<double>(n_s) * sphere - static_cast<double>(n_s - 1) * lens;
}

double drag_length_rod(std::size_t n_s, double r, double s, double a) {
  return drag_length(rod_union_volume(n_s, r, s), static_cast<double>(n_s) * r, a);
}

DragLengthChoice common_drag_length(const std::vector<std::string>& runs,
                                    const std::vector<double>& values) {
  DragLengthChoice c;
  double sum = 0, lo = INFINITY, hi = -INFINITY;
  std::size_t n = 0, missing = 0;
  for (const double v : values) {
    if (!std::isfinite(v)) {
      ++missing;
      continue;
    }
    sum += v;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    ++n;
  }
  const std::string skipped =
      missing ? "; " + std::to_string(missing) + " without a recorded l_d skipped" : "";
  if (n == 0) {
    c.source = values.empty() ? "no inhomogeneous profile file among the inputs"
                              : "none of the " + std::to_string(values.size()) +
                                    " inhomogeneous profile files records l_d";
    return c;
  }
  c.value = sum / static_cast<double>(n);
  c.source = "the particles' radii of " + std::to_string(n) + " inhomogeneous run" +
             (n > 1 ? "s" : "") + skipped;
  if (hi - lo > 1e-6 * std::max(1.0, std::abs(hi))) {
    std::string names;
    for (std::size_t k = 0; k < values.size(); ++k)
      if (std::isfinite(values[k]))
        names += (names.empty() ? "" : ", ") + runs[k] + " " + format_number(values[k]);
    c.warning = "the runs' drag lengths l_d differ (" + names + "): their mean " +
                format_number(c.value) + " is used";
  }
  return c;
}

}  // namespace densus::analysis
