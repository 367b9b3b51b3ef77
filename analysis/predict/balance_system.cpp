#include "predict/balance_system.hpp"

#include <gsl/gsl_multiroots.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/text_io.hpp"
#include "predict/nonlocal.hpp"

namespace densus::analysis {

bool state_of(const BalanceSystem& s, double z, double& phi, double& J, double& mu, double& th) {
  phi = s.cl->phi_min() + (s.cl->phi_max() - s.cl->phi_min()) / (1 + std::exp(-z));
  return s.cl->eval(phi, J, mu, th);
}

bool bin_states(const BalanceSystem& s, const double* x, std::vector<double>& phi,
                std::vector<double>& J, std::vector<double>& mu, std::vector<double>& th) {
  const std::size_t n = s.n;
  phi.assign(n, 0.0);
  J.assign(n, 0.0);
  mu.assign(n, 0.0);
  th.assign(n, 0.0);
  bool ok = true;
  for (std::size_t l = 0; l < n; ++l)
    if (!state_of(s, x[l], phi[l], J[l], mu[l], th[l])) ok = false;
  if (ok && !s.kernel.empty())
    ok = nonlocal_states(s.kernel, s.cl->f1b_s(), s.cl->f3_r(), J, mu, th);
  if (!ok) J.assign(n, 0.0), mu.assign(n, 0.0);
  return ok;
}

std::vector<double> faces_of(const PredictInput& in) {
  const std::size_t n = in.U.size();
  if (!in.U_face.empty()) {
    if (in.U_face.size() != n) throw InputError("predict: U_face and U of different lengths");
    if (!in.walls.on) return in.U_face;
    std::vector<double> f = in.U_face;
    f[n - 1] = in.walls.v_top;
    return f;
  }
  std::vector<double> f(n);
  for (std::size_t l = 0; l < n; ++l) f[l] = 0.5 * (in.U[l] + in.U[(l + 1) % n]);
  // with walls the last face is the top wall: its equation is u = V_top there
  if (in.walls.on) f[n - 1] = in.walls.v_top;
  return f;
}

bool residuals(const BalanceSystem& s, const double* x, double* R, std::vector<double>* phi_out) {
  const std::size_t n = s.n;
  const auto& in = *s.in;
  // x[n+1] = c + 1: keeps the finite-difference step (relative to |x|) from vanishing at c = 0
  const double dy = in.ly / static_cast<double>(n), P = std::exp(x[n]), c = x[n + 1] - 1;
  std::vector<double> phi, Js, ms, th;
  const bool ok = bin_states(s, x, phi, Js, ms, th);
  for (std::size_t l = 0; l < n; ++l) {
    Js[l] *= s.sign[l];
    ms[l] *= s.sign[l];
  }
  double cum = 0, mean_phi = 0;
  for (std::size_t l = 0; l < n; ++l) {  // balance at the face l + 1/2
    const std::size_t u = (l + 1) % n;
    cum += Js[l];
    const double I = (dy / in.a) * cum;
    const double phif = 0.5 * (phi[l] + phi[u]);
    const double dmu = (ms[u] - ms[l]) / dy;
    R[l] = s.U_face[l] * in.eta / (in.a * P) - c - I +
           s.lambda * 2 * in.drag_length / (9 * phif) * dmu;
    mean_phi += phi[l] / static_cast<double>(n);
  }
  R[n] = 10 * (mean_phi - in.phi_bar);
  if (in.walls.on) {
    // the last face is the top wall (U_face[n-1] = V_top): no slip there, no balance across it;
    // c is u' at the bottom wall. Navier slip b: u - V = b du/dn with n into the gap, the shear
    // rate at a wall that of the bin next to it, du/dy = P J*/eta, i.e. u' - V' = +-(b/a) J*
    const double b = in.walls.slip_length / in.a;
    R[n - 1] = s.U_face[n - 1] * in.eta / (in.a * P) - b * Js[n - 1] - c - (dy / in.a) * cum;
    R[n + 1] = in.walls.v_bottom * in.eta / (in.a * P) + b * Js[0] - c;
  } else {
    R[n + 1] = cum * dy / in.a / static_cast<double>(n);  // u periodic: sum of J* dy = 0
  }
  if (phi_out) *phi_out = phi;
  return ok;
}

namespace {
int gsl_f(const gsl_vector* x, void* p, gsl_vector* f) {
  const auto* s = static_cast<const BalanceSystem*>(p);
  std::vector<double> R(s->n + 2);
  const bool ok = residuals(*s, gsl_vector_const_ptr(x, 0), R.data());
  // where the relations give no answer, return a large residual: the trust region then
  // shrinks back towards the region where they do (an error status would stop the solver)
  for (std::size_t k = 0; k < R.size(); ++k)
    gsl_vector_set(f, k, ok && std::isfinite(R[k]) ? R[k] : 1e6);
  return GSL_SUCCESS;
}
}  // namespace

std::vector<double> signs_of(const PredictInput& in) {
  const std::size_t n = in.U.size();
  if (!in.sign.empty()) {
    if (in.sign.size() != n) throw InputError("predict: sign and U of different lengths");
    return in.sign;
  }
  std::vector<double> s(n);
  for (std::size_t l = 0; l < n; ++l) {
    // with walls one-sided at the ends (no neighbour across a wall)
    const std::size_t up = in.walls.on ? std::min(l + 1, n - 1) : (l + 1) % n;
    const std::size_t dn = in.walls.on ? (l == 0 ? 0 : l - 1) : (l + n - 1) % n;
    const double d = in.U[up] - in.U[dn];
    s[l] = d > 0 ? 1.0 : (d < 0 ? -1.0 : 0.0);
  }
  return s;
}

void uniform_start(const BalanceSystem& sys, double J0, double umax, double& lnP, double& c1) {
  const PredictInput& in = *sys.in;
  const std::size_t n = sys.n;
  const double dy = in.ly / static_cast<double>(n);
  std::vector<double> I(n);
  double cum = 0, Imean = 0;
  for (std::size_t l = 0; l < n; ++l) {
    cum += sys.sign[l] * J0;
    I[l] = dy / in.a * cum;
    Imean += I[l] / static_cast<double>(n);
  }
  double imax = 0;
  for (double v : I) imax = std::max(imax, std::abs(v - Imean));
  const double P0 = in.eta * umax / (in.a * std::max(imax, 1e-300));
  double c0 = 0;
  for (std::size_t l = 0; l < n; ++l)
    c0 += (sys.U_face[l] * in.eta / (in.a * P0) - I[l]) / static_cast<double>(n);
  lnP = std::log(P0);
  c1 = c0 + 1;
}

std::vector<double> forward_U(const std::vector<double>& phi, const std::vector<double>& sign,
                              double P, double c, const PredictInput& in, const Closure& cl) {
  const std::size_t n = phi.size();
  const double dy = in.ly / static_cast<double>(n);
  std::vector<double> Js(n), ms(n), U(n);
  for (std::size_t l = 0; l < n; ++l) {
    double J, mu, th;
    if (!cl.eval(phi[l], J, mu, th))
      throw InputError("forward_U: the relations give no J at phi = " + format_number(phi[l]));
    Js[l] = sign[l] * J;
    ms[l] = sign[l] * mu;
  }
  double cum = 0;
  for (std::size_t l = 0; l < n; ++l) {
    const std::size_t u = (l + 1) % n;
    cum += Js[l];
    const double phif = 0.5 * (phi[l] + phi[u]);
    const double dmu = (ms[u] - ms[l]) / dy;
    U[l] = (in.a * P / in.eta) * (c + (dy / in.a) * cum - 2 * in.drag_length / (9 * phif) * dmu);
  }
  if (in.walls.on) U[n - 1] = (in.a * P / in.eta) * (c + (dy / in.a) * cum);  // u at y1
  return U;
}

// One run of Powell's hybrid method from x (updated in place). It stalls (GSL_ENOPROG/ENOPROGJ)
// when its trust region collapses in a stiff spot; restarting it from where it stopped (fresh
// Jacobian and trust radius) usually gets it going again.
int solve_stage(const BalanceSystem& sys, std::vector<double>& x, const PredictInput& in,
                std::size_t& it, std::size_t& restarts) {
  const std::size_t n = sys.n;
  gsl_multiroot_function F{gsl_f, n + 2, const_cast<BalanceSystem*>(&sys)};
  gsl_vector_view xv = gsl_vector_view_array(x.data(), n + 2);
  gsl_multiroot_fsolver* s = gsl_multiroot_fsolver_alloc(gsl_multiroot_fsolver_hybrids, n + 2);
  int status = gsl_multiroot_fsolver_set(s, &F, &xv.vector);
  std::size_t local_restarts = 0;
  while (status == GSL_SUCCESS && it < in.max_iterations) {
    ++it;
    status = gsl_multiroot_fsolver_iterate(s);
    if (gsl_multiroot_test_residual(s->f, in.tolerance) == GSL_SUCCESS) {
      status = GSL_SUCCESS;
      break;
    }
    if (status == GSL_ENOPROG || status == GSL_ENOPROGJ) {
      if (++local_restarts > 20) break;
      ++restarts;
      gsl_vector* xc = gsl_vector_alloc(n + 2);
      gsl_vector_memcpy(xc, s->x);
      status = gsl_multiroot_fsolver_set(s, &F, xc);
      gsl_vector_free(xc);
      continue;
    }
    if (status != GSL_SUCCESS) break;
  }
  if (status == GSL_SUCCESS && gsl_multiroot_test_residual(s->f, in.tolerance) != GSL_SUCCESS)
    status = GSL_CONTINUE;
  for (std::size_t k = 0; k < n + 2; ++k) x[k] = gsl_vector_get(s->x, k);
  gsl_multiroot_fsolver_free(s);
  return status;
}

double phi_of_J(const Closure& cl, double Jt, double a, double b, int steps) {
  for (int k = 0; k < steps; ++k) {
    const double m = 0.5 * (a + b);
    double Jm, mm, tm;
    (cl.eval(m, Jm, mm, tm) && Jm > Jt ? a : b) = m;
  }
  return 0.5 * (a + b);
}

// The local balance (lambda = 0) solved exactly: with the stress-gradient term off, R_l = 0
// gives J*_l = (U_{l+1/2} - U_{l-1/2}) eta/(P dy) bin by bin, so for each P every phi_l follows
// from the closure, and P is the root of mean(phi) = phi_bar (mean(phi) rises with P); c makes
// the last face balance. Powell's method on all n + 2 unknowns at once reached the same state
// only sometimes: from the uniform start it drove the stagnation bins onto the edge of the
// phi range, where the logistic map is flat, and stopped with a singular Jacobian.
// Returns false where no such state exists in the closure's range (a bin whose U difference
// has the wrong sign for its sgn(gammadot), J out of the closure's range, no root for P).
bool local_balance(const BalanceSystem& sys, const PredictInput& in, std::vector<double>& x) {
  const std::size_t n = sys.n;
  const Closure& cl = *sys.cl;
  const double dy = in.ly / static_cast<double>(n);
  std::vector<double> du(n);
  double dmin = std::numeric_limits<double>::infinity(), dmax = 0;
  for (std::size_t l = 0; l < n; ++l) {
    // with walls the face below bin 0 is the bottom wall, where u = V_bottom
    const double below = in.walls.on && l == 0 ? in.walls.v_bottom : sys.U_face[(l + n - 1) % n];
    du[l] = sys.sign[l] * (sys.U_face[l] - below);
    if (!(du[l] > 0)) return false;
    dmin = std::min(dmin, du[l]);
    dmax = std::max(dmax, du[l]);
  }
  // the closure's J on its range, ends slightly inside (the logistic map never reaches them)
  const double span = cl.phi_max() - cl.phi_min();
  const double lo = cl.phi_min() + 1e-6 * span, hi = cl.phi_max() - 1e-6 * span;
  double Jlo_phi, Jhi_phi, mm, tt;
  if (!cl.eval(lo, Jhi_phi, mm, tt) || !cl.eval(hi, Jlo_phi, mm, tt)) return false;
  if (!(Jhi_phi > Jlo_phi && Jlo_phi > 0)) return false;
  // P between the fastest bin at the closure's largest J and the slowest at its smallest
  const double lP0 = std::log(in.eta * dmax / (dy * Jhi_phi));
  const double lP1 = std::log(in.eta * dmin / (dy * Jlo_phi));
  if (!(lP1 > lP0)) return false;
  std::vector<double> phi(n);
  auto mean_at = [&](double lP) {
    const double P = std::exp(lP);
    double mean = 0;
    for (std::size_t l = 0; l < n; ++l) {
      phi[l] = phi_of_J(cl, in.eta * du[l] / (P * dy), lo, hi);
      mean += phi[l] / static_cast<double>(n);
    }
    return mean;
  };
  double a = lP0, b = lP1;
  if (!(mean_at(a) < in.phi_bar && mean_at(b) > in.phi_bar)) return false;
  for (int k = 0; k < 60; ++k) {
    const double m = 0.5 * (a + b);
    (mean_at(m) < in.phi_bar ? a : b) = m;
  }
  const double lP = 0.5 * (a + b);
  mean_at(lP);
  for (std::size_t l = 0; l < n; ++l) x[l] = cl.z_of(phi[l]);
  x[n] = lP;
  x[n + 1] =
      (in.walls.on ? in.walls.v_bottom : sys.U_face[n - 1]) * in.eta / (in.a * std::exp(lP)) + 1;
  return true;
}

void require_solvable(const PredictInput& in, const Closure& cl) {
  const std::size_t n = in.U.size();
  require(n >= 4, "number of bins", static_cast<double>(n), ">= 4");
  require(in.phi_bar > cl.phi_min() && in.phi_bar < cl.phi_max(), "phi_bar", in.phi_bar,
          format_number(cl.phi_min()) + " < phi_bar < phi_J of the relations = " +
              format_number(cl.phi_max()) + " (the range of phi where the closure holds)");
}

}  // namespace densus::analysis
