#include "core/tabulated_wall_flow.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_spline.h>

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"

namespace densus {

TabulatedWallFlow::TabulatedWallFlow(std::vector<double> ux_samples, double y_bottom, double y_top)
    : WallBoundedFlow(y_bottom, y_top), samples_(std::move(ux_samples)) {
  require(samples_.size() >= 3, "tabulated wall profile length",
          static_cast<double>(samples_.size()), ">= 3 samples (the two walls and the gap)");
  for (double u : samples_) require_finite("tabulated U_x sample", u);
  const std::size_t n = samples_.size();
  for (std::size_t k = 0; k < n; ++k)
    knots_.push_back(y_bottom + gap() * static_cast<double>(k) / static_cast<double>(n - 1));
  knots_.back() = y_top;  // exactly, whatever the rounding of the sum
  gsl_set_error_handler_off();
  gsl_spline* s = gsl_spline_alloc(gsl_interp_cspline, n);
  if (!s || gsl_spline_init(s, knots_.data(), samples_.data(), n) != GSL_SUCCESS)
    throw InputError("tabulated wall profile: cannot build the cubic spline");
  spline_ = s;
  // Largest |dU/dy|: sample the spline densely (8 points per interval, both ends included).
  for (std::size_t k = 0; k <= 8 * (n - 1); ++k) {
    const double y = y_bottom + gap() * static_cast<double>(k) / static_cast<double>(8 * (n - 1));
    max_rate_ =
        std::max(max_rate_, std::abs(gsl_spline_eval_deriv(s, std::min(y, y_top), nullptr)));
  }
}

TabulatedWallFlow::~TabulatedWallFlow() { gsl_spline_free(static_cast<gsl_spline*>(spline_)); }

// gsl_spline_eval* with a null accelerator is thread-safe (no shared search state).
double TabulatedWallFlow::ux(double y) const {
  return gsl_spline_eval(static_cast<gsl_spline*>(spline_), std::clamp(y, y_bottom(), y_top()),
                         nullptr);
}
double TabulatedWallFlow::dux_dy(double y) const {
  if (!(y > y_bottom() && y < y_top())) return 0.0;
  return gsl_spline_eval_deriv(static_cast<gsl_spline*>(spline_), y, nullptr);
}

}  // namespace densus
