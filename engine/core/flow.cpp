#include "core/flow.hpp"

#include <cmath>

#include "core/errors.hpp"

namespace densus {

SimpleShear::SimpleShear(double shear_rate, double ly) : rate_(shear_rate), ly_(ly) {
  require_finite("shear_rate", shear_rate);
  require_positive("box Ly", ly);
}
double SimpleShear::max_shear_rate() const { return std::abs(rate_); }

Sinusoidal::Sinusoidal(double kappa, double ly) : kappa_(kappa), ly_(ly), k_(2 * pi / ly) {
  require_finite("kappa", kappa);
  require_positive("box Ly", ly);
}
double Sinusoidal::ux(double y) const { return kappa_ * std::sin(k_ * y); }
double Sinusoidal::dux_dy(double y) const { return kappa_ * k_ * std::cos(k_ * y); }
double Sinusoidal::max_shear_rate() const { return std::abs(kappa_) * k_; }

}  // namespace densus
