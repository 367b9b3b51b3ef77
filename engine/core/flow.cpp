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

WallBoundedFlow::WallBoundedFlow(double y_bottom, double y_top)
    : y_bottom_(y_bottom), y_top_(y_top) {
  require_finite("wall plane y_bottom", y_bottom);
  require_finite("wall plane y_top", y_top);
  require(y_top > y_bottom, "wall gap y_top - y_bottom", y_top - y_bottom, "> 0");
}

double WallBoundedFlow::reduced(double y, bool& inside) const {
  const double s = (y - y_bottom_) / gap();
  inside = s > 0 && s < 1;
  return std::clamp(s, 0.0, 1.0);
}

CouetteFlow::CouetteFlow(double wall_speed, double y_bottom, double y_top)
    : WallBoundedFlow(y_bottom, y_top), v_(wall_speed) {
  require_finite("wall_speed", wall_speed);
}
double CouetteFlow::ux(double y) const {
  bool inside;
  return v_ * (2 * reduced(y, inside) - 1);
}
double CouetteFlow::dux_dy(double y) const {
  bool inside;
  reduced(y, inside);
  return inside ? 2 * v_ / gap() : 0.0;
}
double CouetteFlow::max_shear_rate() const { return 2 * std::abs(v_) / gap(); }

ChannelFlow::ChannelFlow(double u_max, double y_bottom, double y_top)
    : WallBoundedFlow(y_bottom, y_top), u_max_(u_max) {
  require_finite("u_max", u_max);
}
double ChannelFlow::ux(double y) const {
  bool inside;
  const double s = reduced(y, inside);
  return 4 * u_max_ * s * (1 - s);
}
double ChannelFlow::dux_dy(double y) const {
  bool inside;
  const double s = reduced(y, inside);
  return inside ? 4 * u_max_ * (1 - 2 * s) / gap() : 0.0;
}
double ChannelFlow::max_shear_rate() const { return 4 * std::abs(u_max_) / gap(); }

}  // namespace densus
