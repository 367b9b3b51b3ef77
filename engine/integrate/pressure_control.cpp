#include "integrate/pressure_control.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"
#include "core/scene.hpp"

namespace densus {

PressureControl::PressureControl(double target, double relaxation_time, double stiffness,
                                 Measure measure, double max_error)
    : target_(target),
      tau_(relaxation_time),
      stiffness_(stiffness),
      measure_(measure),
      max_error_(max_error) {
  require(std::isfinite(target) && target > 0, "target pressure", target,
          "finite and > 0 (units of eta/time, SPEC §1)");
  require(std::isfinite(relaxation_time) && relaxation_time > 0, "barostat relaxation time",
          relaxation_time, "finite and > 0");
  require(std::isfinite(stiffness) && stiffness > 0, "barostat stiffness", stiffness,
          "finite and > 0");
  require(std::isfinite(max_error) && max_error > 0, "barostat max_error", max_error,
          "finite and > 0");
}

double PressureControl::stiffness_at(double viscous_number) {
  require(std::isfinite(viscous_number) && viscous_number > 0, "viscous number J", viscous_number,
          "finite and > 0");
  const double s = std::sqrt(viscous_number);
  return 2 * (1 + s) / s;
}

double PressureControl::measured(const Scene& scene) const {
  const Mat3 w = scene.sums.virial_contact + scene.sums.virial_lubrication;
  const double v = scene.box.volume();
  // sigma = -W / V (SPEC §5), so -sigma_yy = W_yy / V and P = tr(W) / (3 V).
  return measure_ == Measure::normal_stress ? w(1, 1) / v : w.trace() / (3 * v);
}

void PressureControl::apply(Scene& scene) {
  const double error = std::clamp((measured(scene) - target_) / target_, -1.0, max_error_);
  const double ly = scene.box.edges().y();
  scene.set_box_height(ly * std::exp(scene.dt() * error / (stiffness_ * tau_)));
}

}  // namespace densus
