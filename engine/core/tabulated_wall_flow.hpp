// Any streaming profile U_x(y) between two walls (docs/walls.md), tabulated: n >= 3 samples at
// y_k = y_bottom + k gap / (n - 1), k = 0..n-1, the first and the last being the velocities
// of the bottom and the top wall, interpolated by a natural cubic spline (GSL) so that U is
// C2 in the gap and Omega = -(1/2) dU/dy continuous. Outside the gap U is the nearer wall's
// velocity, as for the other wall-bounded flows.
#pragma once

#include <string>
#include <vector>

#include "core/flow.hpp"

namespace densus {

class TabulatedWallFlow final : public WallBoundedFlow {
 public:
  TabulatedWallFlow(std::vector<double> ux_samples, double y_bottom, double y_top);
  ~TabulatedWallFlow() override;
  TabulatedWallFlow(const TabulatedWallFlow&) = delete;
  TabulatedWallFlow& operator=(const TabulatedWallFlow&) = delete;
  std::string name() const override { return "tabulated_walls"; }
  double ux(double y) const override;
  double dux_dy(double y) const override;
  double max_shear_rate() const override { return max_rate_; }
  double wall_velocity(int wall) const override {
    return wall == 1 ? samples_.front() : samples_.back();
  }
  const std::vector<double>& samples() const { return samples_; }

 private:
  std::vector<double> samples_, knots_;
  double max_rate_ = 0;
  void* spline_ = nullptr;  // gsl_spline*, kept out of the header
};

}  // namespace densus
