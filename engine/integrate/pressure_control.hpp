// Pressure-imposed simple shear: the box height Ly follows the difference between the
// measured particle normal stress and a target (docs/pressure_control.md derives the loop).
//
// After each step the box height is changed by
//   d ln Ly = dt / (K tau) * clamp((m - m_target) / m_target, -1, max_error),
// m the measured stress of the step (-sigma_yy, or P = -tr(sigma)/3) from the pair sums,
// and the particles follow affinely (Scene::set_box_height). The error is linear in m, so
// that the time average of m is the target exactly once Ly is steady (an error in ln m would
// hold the geometric mean instead, a few % below the mean at the stress fluctuations of a
// dense suspension). K is the suspension's stiffness d ln m / d ln(1/Ly) assumed by the loop;
// where it is right, the error relaxes as exp(-t / tau) without overshoot.
#pragma once

#include <string>

#include "core/engine.hpp"

namespace densus {

class PressureControl final : public Engine {
 public:
  enum class Measure { normal_stress, pressure };  // -sigma_yy, or P = -tr(sigma)/3

  // target > 0: the stress imposed; relaxation_time > 0: tau; stiffness > 0: K;
  // max_error > 0: the clamp on the relative error above the target.
  PressureControl(double target, double relaxation_time, double stiffness,
                  Measure measure = Measure::normal_stress, double max_error = 10.0);

  std::string name() const override { return "PressureControl"; }
  Stage stage() const override { return Stage::box; }
  void apply(Scene& scene) override;
  double imposed_stress() const override { return target_; }

  // The stress this engine controls, from the scene's pair sums of the last step.
  double measured(const Scene& scene) const;

  double target() const { return target_; }
  double relaxation_time() const { return tau_; }
  double stiffness() const { return stiffness_; }
  Measure measure() const { return measure_; }
  double max_error() const { return max_error_; }

  // The stiffness K(J) = 2 (1 + sqrt J) / sqrt J of the phi(J) = phi_J / (1 + sqrt J) law
  // (Boyer, Guazzelli & Pouliquen 2011): what the loop assumes at the imposed J.
  static double stiffness_at(double viscous_number);

 private:
  double target_, tau_, stiffness_;
  Measure measure_;
  double max_error_;
};

}  // namespace densus
