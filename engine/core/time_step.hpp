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
  // With the squeeze integrated implicitly (LubricationSplitting, implicit scheme) a contact
  // is overdamped (damping ratio zeta(h_c) / (2 sqrt(k_n m_eff)) ~ 20), and the start-up of a
  // dense sheared suspension gives Z, P and mu within 0.3 % of the explicit integrator at
  // 2e-4 up to 8x the explicit contact limit (tests/engine/test_lubrication_splitting.cpp);
  // P is 6 % low at 32x (tests/engine/test_stability.cpp). It uses 4x (dt 4.9e-3, 22 steps per
  // contact period), the steady-state rheology checked in bench/integrators/README.md; the
  // 2x of the first version (2.45e-3) gave the same rheology at twice the cost. Shardlow's
  // splitting is off by 4 % in P at 1x and 15 % at 2x, so it keeps c_contact.
  static constexpr double c_contact_implicit = 0.2;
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
