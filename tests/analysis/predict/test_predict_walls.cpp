// The balance on a wall-bounded gap (no periodicity in y): predict recovers manufactured
// solutions of plane Couette and channel flow, its wall stresses are the integral of the drag,
// and a gap it cannot solve on is refused with the parameter named.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "core/error.hpp"
#include "predict/predict.hpp"
#include "test_relations.hpp"

using namespace densus::analysis;

namespace {
using test::relations_for_test;

Closure test_closure() {
  return Closure(relations_for_test(), System::spheres, ClosureMode::f1b, 0.6);
}

// A gap [y0, y0 + h] in a box of height ly, nb bins.
PredictInput gap_input(double y0, double h, double ly, std::size_t nb) {
  PredictInput in;
  in.ly = ly;
  in.walls.on = true;
  in.walls.y0 = y0;
  in.walls.y1 = y0 + h;
  in.U.assign(nb, 0.0);
  return in;
}

// The drag per wall area, int (9 phi P/(2 l_d)) (U' - u') dy, from the solution alone: u' from
// J and the walls' no slip, U at the faces from `U_face`, trapezoids on the interior faces and
// the half bins next to the walls (drag at the wall and at the first face, linearly to the
// half bin's middle).
double drag_integral(const PredictResult& r, const PredictInput& in,
                     const std::vector<double>& U_face) {
  const std::size_t n = r.phi.size();
  const double h = in.walls.y1 - in.walls.y0, dy = h / static_cast<double>(n);
  const double us = in.a * r.P / in.eta, k = 9 * r.P / (2 * in.drag_length);
  std::vector<double> u(n + 1, in.walls.v_bottom / us), f(n + 1);
  for (std::size_t l = 0; l < n; ++l) u[l + 1] = u[l] + dy / in.a * r.sign[l] * r.J[l];
  f[0] = k * r.phi[0] * (in.walls.U_bottom / us - u[0]);
  f[n] = k * r.phi[n - 1] * (in.walls.U_top / us - u[n]);
  for (std::size_t l = 1; l < n; ++l)
    f[l] = k * 0.5 * (r.phi[l - 1] + r.phi[l]) * (U_face[l - 1] / us - u[l]);
  double d = dy / 8 * (3 * f[0] + f[1] + 3 * f[n] + f[n - 1]);
  for (std::size_t l = 1; l < n; ++l) d += dy * f[l];
  return d;
}
}  // namespace

// Couette between walls at -V and +V, U linear between them: u = U solves the balance with no
// drag, so phi is uniform, J = eta (2V/H)/P everywhere, the stress P mu(phi_bar) uniform, and
// the walls take opposite stresses of that size.
TEST(PredictWalls, CouetteIsUniform) {
  const Closure cl = test_closure();
  const double V = 0.05, H = 30, y0 = 4.2;
  const std::size_t n = 30;
  PredictInput in = gap_input(y0, H, H + 8.4, n);
  in.walls.v_bottom = in.walls.U_bottom = -V;
  in.walls.v_top = in.walls.U_top = V;
  for (std::size_t l = 0; l < n; ++l) {
    const double s = (static_cast<double>(l) + 0.5) / static_cast<double>(n);
    in.U[l] = V * (2 * s - 1);
    in.U_face.push_back(V * (2 * (static_cast<double>(l) + 1) / static_cast<double>(n) - 1));
  }
  in.phi_bar = 0.58;
  const auto r = predict_profiles(in, cl);
  double J, mu, th;
  ASSERT_TRUE(cl.eval(0.58, J, mu, th));
  const double P = in.eta * 2 * V / H / J;
  EXPECT_LT(r.residual, 1e-9);
  EXPECT_NEAR(r.P, P, 1e-8 * P);
  ASSERT_EQ(r.y.size(), n);
  EXPECT_NEAR(r.y[0], y0 + 0.5, 1e-12);
  EXPECT_NEAR(r.y[n - 1], y0 + H - 0.5, 1e-12);
  for (std::size_t l = 0; l < n; ++l) {
    EXPECT_NEAR(r.phi[l], 0.58, 1e-9) << "bin " << l;
    EXPECT_NEAR(r.u[l], in.U[l], 1e-9 * V) << "bin " << l;
  }
  EXPECT_NEAR(r.wall_stress_bottom, mu * P, 1e-8 * mu * P);
  EXPECT_NEAR(r.wall_stress_top, -mu * P, 1e-8 * mu * P);
  EXPECT_NEAR(r.drag_per_area, 0.0, 1e-9 * mu * P);
}

// Channel between walls at rest: phi(s) = 0.58 - 0.02 cos(2 pi s), densest on the centre line
// where the shear rate changes sign (J -> 0), the forward model's U at the interior faces, no
// slip at both walls. predict recovers phi and P from U alone; the profile is symmetric, the
// walls share the drag equally, and their stresses are the integral of the drag.
TEST(PredictWalls, RecoversManufacturedChannel) {
  const Closure cl = test_closure();
  const double H = 32, y0 = 4.2;
  const std::size_t n = 32;
  PredictInput in = gap_input(y0, H, H + 8.4, n);
  in.ly = H;  // the forward model works on the gap's width
  std::vector<double> phi(n), sign(n);
  double mean = 0;
  for (std::size_t l = 0; l < n; ++l) {
    const double s = (static_cast<double>(l) + 0.5) / static_cast<double>(n);
    phi[l] = 0.58 - 0.02 * std::cos(2 * std::numbers::pi * s);
    sign[l] = s < 0.5 ? 1.0 : -1.0;
    mean += phi[l] / static_cast<double>(n);
  }
  const double P = 2.5;
  const auto Uf = forward_U(phi, sign, P, 0.0, in, cl);
  EXPECT_NEAR(Uf[n - 1], 0.0, 1e-12);  // antisymmetric J*: u = 0 at the top wall too
  in.ly = H + 8.4;
  in.U_face = Uf;
  in.U_face[n - 1] = 0.0;
  for (std::size_t l = 0; l < n; ++l)
    in.U[l] = 0.5 * ((l == 0 ? 0.0 : Uf[l - 1]) + (l == n - 1 ? 0.0 : Uf[l]));
  in.sign = sign;
  in.phi_bar = mean;
  const auto r = predict_profiles(in, cl);
  EXPECT_LT(r.residual, 1e-9);
  EXPECT_NEAR(r.P, P, 1e-6 * P);
  EXPECT_NEAR(r.c, 0.0, 1e-10);
  for (std::size_t l = 0; l < n; ++l) {
    EXPECT_NEAR(r.phi[l], phi[l], 1e-7) << "bin " << l;
    EXPECT_NEAR(r.phi[l], r.phi[n - 1 - l], 1e-7) << "bin " << l;
    EXPECT_NEAR(r.u[l], r.u[n - 1 - l], 1e-9) << "bin " << l;
  }
  EXPECT_GT(r.phi[n / 2], r.phi[0] + 0.03);
  // the suspension drives both walls forward by the same stress
  EXPECT_GT(r.wall_stress_bottom, 0.0);
  EXPECT_NEAR(r.wall_stress_top, r.wall_stress_bottom, 1e-7 * r.wall_stress_bottom);
  const double D = drag_integral(r, in, in.U_face);
  EXPECT_NEAR(r.drag_per_area, D, 1e-10 * std::abs(D));
  EXPECT_NEAR(r.wall_stress_bottom + r.wall_stress_top, D, 1e-9 * std::abs(D));
  EXPECT_NEAR(r.net_drag, 0.0, 1e-9);
}

// The same channel solved from the centres' U alone (faces their means, signs from U): it
// converges, and the wall stresses still balance the drag to rounding.
TEST(PredictWalls, ChannelPoiseuilleBalancesTheDrag) {
  const double H = 40, y0 = 0;
  const std::size_t n = 40;
  PredictInput in = gap_input(y0, H, H, n);
  for (std::size_t l = 0; l < n; ++l) {
    const double s = (static_cast<double>(l) + 0.5) / static_cast<double>(n);
    in.U[l] = 4 * 0.05 * s * (1 - s);
  }
  in.phi_bar = 0.57;
  const Closure cl(relations_for_test(), System::spheres, ClosureMode::f1a, 0.6);
  const auto r = predict_profiles(in, cl);
  EXPECT_LT(r.residual, 1e-9);
  std::vector<double> Uf(n);
  for (std::size_t l = 0; l + 1 < n; ++l) Uf[l] = 0.5 * (in.U[l] + in.U[l + 1]);
  const double D = drag_integral(r, in, Uf);
  EXPECT_GT(D, 0.0);  // the drag pushes the suspension along x; the walls hold it back
  EXPECT_NEAR(r.wall_stress_bottom + r.wall_stress_top, D, 1e-9 * D);
  EXPECT_NEAR(r.wall_stress_top, r.wall_stress_bottom, 1e-6 * D);
  EXPECT_GT(r.phi[n / 2], r.phi[0]);
}

// Plane Couette with Navier slip b at both walls, manufactured: phi(s) = 0.58 + 0.01 cos(pi s)
// (denser by the bottom wall), u from the forward model with u(y0) = 0 (c = 0), and the walls'
// velocities those that slip b implies, V_bottom = u(y0) - b du/dy, V_top = u(y1) + b du/dy
// (the shear rate at a wall that of the bin next to it). predict recovers phi, P and c from
// U and V alone; with b = 0 the same walls give a different state (the slip is what the test
// checks), and a negative b is refused.
TEST(PredictWalls, RecoversManufacturedCouetteWithSlip) {
  const Closure cl = test_closure();
  const double H = 30, y0 = 4.2, b = 0.7, P = 1.5;
  const std::size_t n = 30;
  PredictInput in = gap_input(y0, H, H, n);
  std::vector<double> phi(n), sign(n, 1.0);
  double mean = 0;
  for (std::size_t l = 0; l < n; ++l) {
    const double s = (static_cast<double>(l) + 0.5) / static_cast<double>(n);
    phi[l] = 0.58 + 0.01 * std::cos(std::numbers::pi * s);
    mean += phi[l] / static_cast<double>(n);
  }
  const auto Uf = forward_U(phi, sign, P, 0.0, in, cl);
  double J0, Jn, m, t;
  ASSERT_TRUE(cl.eval(phi[0], J0, m, t));
  ASSERT_TRUE(cl.eval(phi[n - 1], Jn, m, t));
  const double rate0 = P * J0 / in.eta, rate1 = P * Jn / in.eta;  // du/dy next to each wall
  in.ly = H + 8.4;
  in.walls.slip_length = b;
  in.walls.v_bottom = in.walls.U_bottom = 0.0 - b * rate0;
  in.walls.v_top = in.walls.U_top = Uf[n - 1] + b * rate1;
  in.U_face = Uf;
  for (std::size_t l = 0; l < n; ++l)
    in.U[l] = 0.5 * ((l == 0 ? 0.0 : Uf[l - 1]) + (l == n - 1 ? Uf[n - 1] : Uf[l]));
  in.sign = sign;
  in.phi_bar = mean;
  const auto r = predict_profiles(in, cl);
  EXPECT_LT(r.residual, 1e-9);
  EXPECT_NEAR(r.P, P, 1e-6 * P);
  EXPECT_NEAR(r.c, 0.0, 1e-9);
  for (std::size_t l = 0; l < n; ++l) EXPECT_NEAR(r.phi[l], phi[l], 1e-7) << "bin " << l;
  // the suspension slips: slower than the top wall, faster than the bottom one
  EXPECT_LT(r.u[n - 1], in.walls.v_top);
  EXPECT_GT(r.u[0], in.walls.v_bottom);
  // the walls still take what the drag and the suspension's stress leave (momentum)
  EXPECT_NEAR(r.wall_stress_bottom + r.wall_stress_top, r.drag_per_area,
              1e-8 * std::abs(r.wall_stress_bottom));
  PredictInput noslip = in;
  noslip.walls.slip_length = 0;
  const auto r0 = predict_profiles(noslip, cl);
  EXPECT_GT(std::abs(r0.P - P), 1e-3 * P);
  PredictInput bad = in;
  bad.walls.slip_length = -1;
  EXPECT_THROW(predict_profiles(bad, cl), InputError);
}

TEST(PredictWalls, BadGapsAreRefusedNamingTheParameter) {
  const Closure cl = test_closure();
  auto refused = [&](PredictInput in, const std::string& what) {
    for (std::size_t l = 0; l < in.U.size(); ++l) in.U[l] = 0.01 * static_cast<double>(l);
    in.phi_bar = 0.58;
    try {
      predict_profiles(in, cl);
      ADD_FAILURE() << "accepted: " << what;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  refused(gap_input(4, 30, 32, 16), "--walls Y1 (top of the gap) = 34 is out of range");
  refused(gap_input(-1, 30, 40, 16), "--walls Y0 (bottom of the gap) = -1 is out of range");
  refused(gap_input(10, 0, 40, 16), "--walls Y1 (top of the gap) = 10 is out of range");
  refused(gap_input(10, -5, 40, 16), "--walls Y1 (top of the gap) = 5 is out of range");
  refused(gap_input(0, 20, 40, 3), "--nbins (bins across the gap) = 3 is out of range");
}
