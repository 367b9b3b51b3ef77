// The measured run a prediction test compares with: geometry, mean phi, eta, a and P of a
// committed profile file, and the imposed flow on its bins, U = kappa1 sin(2 pi y/Ly) +
// kappa2 sin(4 pi y/Ly) (by default the run's own sinusoid, kappa1 = its kappa, kappa2 = 0).
#pragma once

#include <cmath>
#include <numbers>
#include <string>

#include "predict/predict.hpp"
#include "profiles/profile_io.hpp"

namespace densus::analysis::test {

struct MeasuredRun {
  PredictInput in;
  double P = 0;
};

inline MeasuredRun measured_run(const std::string& path, double kappa1 = std::nan(""),
                                double kappa2 = 0) {
  ProfileResult m;
  ProfileRunInfo info;
  read_profiles_h5(path, m, info);
  if (std::isnan(kappa1)) kappa1 = info.kappa;
  MeasuredRun r;
  const std::size_t nb = m.geometry.nbins;
  r.in.ly = m.geometry.ly;
  r.in.phi_bar = m.box.phi;
  r.in.eta = m.eta;
  r.in.a = m.a;
  r.P = m.box.P;
  const double k = 2 * std::numbers::pi / r.in.ly, dy = r.in.ly / static_cast<double>(nb);
  auto U = [&](double y) { return kappa1 * std::sin(k * y) + kappa2 * std::sin(2 * k * y); };
  auto dU = [&](double y) { return kappa1 * std::cos(k * y) + 2 * kappa2 * std::cos(2 * k * y); };
  for (std::size_t l = 0; l < nb; ++l) {
    const double y = (static_cast<double>(l) + 0.5) * dy;
    r.in.U.push_back(U(y));
    r.in.U_face.push_back(U(y + 0.5 * dy));
    r.in.sign.push_back(dU(y) > 0 ? 1.0 : -1.0);
  }
  return r;
}

}  // namespace densus::analysis::test
