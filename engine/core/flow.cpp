#include "core/flow.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_spline.h>

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"

namespace densus {

SimpleShear::SimpleShear(double shear_rate, double ly) : rate_(shear_rate), ly_(ly) {
  require_finite("shear_rate", shear_rate);
  require_positive("box Ly", ly);
}
double SimpleShear::max_shear_rate() const { return std::abs(rate_); }
void SimpleShear::set_height(double ly) {
  require_positive("box Ly", ly);
  ly_ = ly;
}

void Flow::set_height(double) {
  throw InputError("the " + name() +
                   " flow is defined in a box of fixed height: a changing box height "
                   "(pressure control) needs simple shear");
}

Sinusoidal::Sinusoidal(double kappa, double ly) : kappa_(kappa), ly_(ly), k_(2 * pi / ly) {
  require_finite("kappa", kappa);
  require_positive("box Ly", ly);
}
double Sinusoidal::ux(double y) const { return kappa_ * std::sin(k_ * y); }
double Sinusoidal::dux_dy(double y) const { return kappa_ * k_ * std::cos(k_ * y); }
double Sinusoidal::max_shear_rate() const { return std::abs(kappa_) * k_; }

TabulatedFlow::TabulatedFlow(std::vector<double> ux_samples, double ly)
    : samples_(std::move(ux_samples)), ly_(ly) {
  require_positive("box Ly", ly);
  require(samples_.size() >= 4, "tabulated profile length", static_cast<double>(samples_.size()),
          ">= 4 samples");
  for (double u : samples_) require_finite("tabulated U_x sample", u);
  const std::size_t n = samples_.size();
  for (std::size_t k = 0; k <= n; ++k) {
    knots_.push_back(ly * static_cast<double>(k) / static_cast<double>(n));
    values_.push_back(samples_[k % n]);  // closing point = first point: periodic spline
  }
  gsl_set_error_handler_off();
  gsl_spline* s = gsl_spline_alloc(gsl_interp_cspline_periodic, n + 1);
  if (!s || gsl_spline_init(s, knots_.data(), values_.data(), n + 1) != GSL_SUCCESS)
    throw InputError("tabulated profile: cannot build the periodic spline");
  spline_ = s;
  // Largest |dU/dy|: sample the spline densely (8 points per interval).
  for (std::size_t k = 0; k < 8 * n; ++k)
    max_rate_ = std::max(
        max_rate_, std::abs(dux_dy(ly * static_cast<double>(k) / static_cast<double>(8 * n))));
}

TabulatedFlow::~TabulatedFlow() { gsl_spline_free(static_cast<gsl_spline*>(spline_)); }

double TabulatedFlow::wrap(double y) const {
  double w = y - ly_ * std::floor(y / ly_);
  return std::clamp(w, 0.0, ly_);
}
// gsl_spline_eval* with a null accelerator is thread-safe (no shared search state).
double TabulatedFlow::ux(double y) const {
  return gsl_spline_eval(static_cast<gsl_spline*>(spline_), wrap(y), nullptr);
}
double TabulatedFlow::dux_dy(double y) const {
  return gsl_spline_eval_deriv(static_cast<gsl_spline*>(spline_), wrap(y), nullptr);
}

}  // namespace densus
