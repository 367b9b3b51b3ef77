#include "predict/wall_gap.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/text_io.hpp"

namespace densus::analysis {

void check_wall_gap(const PredictInput& in) {
  const WallGap& w = in.walls;
  require(std::isfinite(w.y0) && w.y0 >= 0, "--walls Y0 (bottom of the gap)", w.y0,
          "0 <= Y0 < Y1 <= Ly = " + format_number(in.ly));
  require(std::isfinite(w.y1) && w.y1 > w.y0, "--walls Y1 (top of the gap)", w.y1,
          "Y0 = " + format_number(w.y0) + " < Y1 <= Ly = " + format_number(in.ly));
  require(w.y1 <= in.ly, "--walls Y1 (top of the gap)", w.y1,
          "<= Ly = " + format_number(in.ly) + " (the gap inside the box)");
  require(std::isfinite(w.v_bottom), "--wall-velocity VB", w.v_bottom, "finite");
  require(std::isfinite(w.v_top), "--wall-velocity VT", w.v_top, "finite");
  require(std::isfinite(w.slip_length) && w.slip_length >= 0, "--slip-length", w.slip_length,
          ">= 0 (Navier slip length at the no-slip planes, units of a)");
  require(in.U.size() >= 4, "--nbins (bins across the gap)", static_cast<double>(in.U.size()),
          ">= 4");
}

PredictInput solver_input(const PredictInput& in) {
  if (!in.walls.on) return in;
  check_wall_gap(in);
  PredictInput g = in;
  g.ly = in.walls.y1 - in.walls.y0;
  return g;
}

std::vector<double> bin_centres(const PredictInput& in, std::size_t n) {
  const double dy = in.ly / static_cast<double>(n), y0 = in.walls.on ? in.walls.y0 : 0.0;
  std::vector<double> y;
  for (std::size_t l = 0; l < n; ++l) y.push_back(y0 + (static_cast<double>(l) + 0.5) * dy);
  return y;
}

void add_wall_outputs(const BalanceSystem& sys, const PredictInput& in, PredictResult& out) {
  const std::size_t n = sys.n;
  const double dy = in.ly / static_cast<double>(n), P = out.P;
  const double uscale = in.a * P / in.eta;  // u = uscale u'
  // u' at the faces k = 0..n (0 and n the walls); drag per volume at the faces from U - u,
  // f = (9 eta phi/(2 a^2 l_d)) (U - u) = (9 phi P/(2 a l_d)) (U' - u') with l_d in units of
  // a as in the residuals
  std::vector<double> uf(n + 1), f(n + 1);
  uf[0] = out.c;
  for (std::size_t l = 0; l < n; ++l) uf[l + 1] = uf[l] + (dy / in.a) * out.sign[l] * out.J[l];
  const double k = 9 * P / (2 * in.drag_length);
  f[0] = k * out.phi[0] * (in.walls.U_bottom / uscale - uf[0]);
  f[n] = k * out.phi[n - 1] * (in.walls.U_top / uscale - uf[n]);
  for (std::size_t l = 1; l < n; ++l)
    f[l] = k * 0.5 * (out.phi[l - 1] + out.phi[l]) * (sys.U_face[l - 1] / uscale - uf[l]);
  out.u.resize(n);
  for (std::size_t l = 0; l < n; ++l) out.u[l] = 0.5 * uscale * (uf[l] + uf[l + 1]);
  // dsigma/dy = -f: from the bins' centres to the walls over half a bin, the drag there at
  // its midpoint (a quarter bin from the wall) interpolated between the wall and face 1
  const double half_bottom = 0.5 * dy * (3 * f[0] + f[1]) / 4;
  const double half_top = 0.5 * dy * (3 * f[n] + f[n - 1]) / 4;
  const double s_bottom = P * out.sign[0] * out.mu[0] + half_bottom;
  const double s_top = P * out.sign[n - 1] * out.mu[n - 1] - half_top;
  out.wall_stress_bottom = s_bottom;
  out.wall_stress_top = -s_top;
  double drag = half_bottom + half_top;
  for (std::size_t l = 1; l < n; ++l) drag += dy * f[l];
  out.drag_per_area = drag;
}

}  // namespace densus::analysis
