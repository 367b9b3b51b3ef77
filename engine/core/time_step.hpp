// Stability limits of the explicit integrator (SPEC §4). Each engine adds the limits of the
// forces it applies; the scene takes the smallest. Constants calibrated and tested in
// tests/engine/test_stability.cpp:
//   contact      dt <= c_contact sqrt(m_min / k_n)
//   lubrication  dt <= c_lubrication m_eff / zeta_max,  zeta_max = squeeze coefficient at h_c
//   drag         dt <= c_drag m / (6 pi eta a)
#pragma once

#include <limits>
#include <string>

namespace densus {

struct TimeStepConstants {
  static constexpr double c_contact = 0.05;
  static constexpr double c_lubrication = 0.45;
  static constexpr double c_drag = 0.1;
};

struct TimeStepLimits {
  double contact = std::numeric_limits<double>::infinity();
  double lubrication = std::numeric_limits<double>::infinity();
  double drag = std::numeric_limits<double>::infinity();

  double chosen() const;
  std::string limiting() const;  // which of the three sets dt
};

}  // namespace densus
