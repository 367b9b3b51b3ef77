// Imposed streaming flows U(r) and their local rotation rate Omega = (1/2) curl U (SPEC §3.1).
// All flows here are U = U_x(y) x^, so Omega = -(1/2) dU_x/dy z^.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace densus {

class Box;

class Flow {
 public:
  virtual ~Flow() = default;
  virtual std::string name() const = 0;
  virtual double ux(double y) const = 0;
  virtual double dux_dy(double y) const = 0;
  // x-velocity of the periodic image above the box relative to the box (Lees-Edwards);
  // zero for flows that are periodic in y.
  virtual double lees_edwards_velocity() const { return 0.0; }
  // Largest |dU_x/dy| in the box: sets the Stokes number and the shear time scale.
  virtual double max_shear_rate() const = 0;
  // The box height changed (pressure control, Scene::set_box_height). Only flows defined
  // relative to the box height by their shear rate (simple shear) can follow it.
  virtual void set_height(double ly);

  Vec3 velocity(const Vec3& r) const { return {ux(r.y()), 0.0, 0.0}; }
  Vec3 rotation(const Vec3& r) const { return {0.0, 0.0, -0.5 * dux_dy(r.y())}; }
};

// U_x = gammadot (y - Ly/2): zero velocity on the mid-plane, Lees-Edwards images move at
// +-gammadot Ly. (SPEC writes U_x = gammadot y with y measured from the box centre.)
class SimpleShear final : public Flow {
 public:
  SimpleShear(double shear_rate, double ly);
  std::string name() const override { return "simple_shear"; }
  double ux(double y) const override { return rate_ * (y - 0.5 * ly_); }
  double dux_dy(double) const override { return rate_; }
  double lees_edwards_velocity() const override { return rate_ * ly_; }
  double max_shear_rate() const override;
  void set_height(double ly) override;
  double shear_rate() const { return rate_; }

 private:
  double rate_, ly_;
};

// U_x = kappa sin(2 pi y / Ly) in a fixed periodic box (Kolmogorov-type driving).
class Sinusoidal final : public Flow {
 public:
  Sinusoidal(double kappa, double ly);
  std::string name() const override { return "sinusoidal"; }
  double ux(double y) const override;
  double dux_dy(double y) const override;
  double max_shear_rate() const override;
  double kappa() const { return kappa_; }

 private:
  double kappa_, ly_, k_;
};

// Any periodic profile U_x(y) given at n >= 4 equally spaced points y_k = k Ly / n,
// k = 0..n-1, interpolated by a periodic cubic spline (GSL), so U is C2 and Omega is
// continuous; Omega comes from the spline's derivative.
class TabulatedFlow final : public Flow {
 public:
  TabulatedFlow(std::vector<double> ux_samples, double ly);
  ~TabulatedFlow() override;
  TabulatedFlow(const TabulatedFlow&) = delete;
  TabulatedFlow& operator=(const TabulatedFlow&) = delete;
  std::string name() const override { return "tabulated"; }
  double ux(double y) const override;
  double dux_dy(double y) const override;
  double max_shear_rate() const override { return max_rate_; }
  const std::vector<double>& samples() const { return samples_; }

 private:
  double wrap(double y) const;
  std::vector<double> samples_, knots_, values_;
  double ly_, max_rate_ = 0;
  void* spline_ = nullptr;  // gsl_spline*, kept out of the header
};

// A flow between two walls, bounded by the planes y_bottom < y_top (docs/walls.md): the
// bottom wall fills y < y_bottom, the top wall y > y_top, in a box periodic in y whose wall
// layer separates the gap from its periodic image. Outside the gap U is the velocity of the
// nearer wall (the wall particles' prescribed velocity, so that their slip is zero).
class WallBoundedFlow : public Flow {
 public:
  WallBoundedFlow(double y_bottom, double y_top);
  double y_bottom() const { return y_bottom_; }
  double y_top() const { return y_top_; }
  double gap() const { return y_top_ - y_bottom_; }
  // x-velocity of the bottom (wall 1) or top (wall 2) wall.
  virtual double wall_velocity(int wall) const = 0;

 protected:
  // (y - y_bottom) / gap, clamped to [0, 1]; inside: whether y is in the gap.
  double reduced(double y, bool& inside) const;

 private:
  double y_bottom_, y_top_;
};

// Plane Couette flow: walls at -V (bottom) and +V (top), U_x linear between them,
// U_x = V (2 s - 1) with s = (y - y_bottom) / gap; shear rate 2 V / gap.
class CouetteFlow final : public WallBoundedFlow {
 public:
  CouetteFlow(double wall_speed, double y_bottom, double y_top);
  std::string name() const override { return "couette"; }
  double ux(double y) const override;
  double dux_dy(double y) const override;
  double max_shear_rate() const override;
  double wall_velocity(int wall) const override { return wall == 1 ? -v_ : v_; }
  double wall_speed() const { return v_; }

 private:
  double v_;
};

// Pressure-driven (plane Poiseuille) channel flow: walls at rest, U_x = 4 U_max s (1 - s);
// the drag toward it plays the role of the pressure gradient. Wall shear rate 4 U_max / gap.
class ChannelFlow final : public WallBoundedFlow {
 public:
  ChannelFlow(double u_max, double y_bottom, double y_top);
  std::string name() const override { return "channel"; }
  double ux(double y) const override;
  double dux_dy(double y) const override;
  double max_shear_rate() const override;
  double wall_velocity(int) const override { return 0.0; }
  double u_max() const { return u_max_; }

 private:
  double u_max_;
};

}  // namespace densus
