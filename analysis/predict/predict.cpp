#include "predict/predict.hpp"

#include <gsl/gsl_errno.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"
#include "core/levmar.hpp"
#include "core/text_io.hpp"
#include "predict/balance_system.hpp"
#include "predict/diagnosis.hpp"
#include "predict/nonlocal.hpp"
#include "predict/wall_gap.hpp"

namespace densus::analysis {

namespace {
// From the local solution in x to the nonlocal one at in.xi: the cooperativity length is
// raised from 0 in adaptive steps, each solved from the previous state (Theta_s spreading
// into the quiet bins moves their phi towards jamming, far from the local state at once).
int nonlocal_continuation(BalanceSystem& sys, std::vector<double>& x, const PredictInput& in,
                          std::size_t& it, std::size_t& restarts, std::size_t& steps) {
  const double dy = in.ly / static_cast<double>(sys.n);
  double nu = 0, h = 1;
  int st = GSL_SUCCESS;
  while (nu < 1 && it < in.max_iterations) {
    const std::vector<double> x_prev = x;
    const double nu_try = std::min(1.0, nu + h);
    sys.kernel = nonlocal_kernel(sys.n, dy, nu_try * in.xi);
    st = solve_stage(sys, x, in, it, restarts);
    ++steps;
    if (st == GSL_SUCCESS) {
      nu = nu_try;
      h = std::min(0.5, 1.5 * h);
    } else {
      x = x_prev;
      h *= 0.5;
      if (h < 1e-3) break;
    }
  }
  sys.kernel = nonlocal_kernel(sys.n, dy, in.xi);
  return nu >= 1 ? GSL_SUCCESS : (st == GSL_SUCCESS ? GSL_EMAXITER : st);
}
}  // namespace

namespace {

// The solver's counters, and where the last continuation stopped short of lambda = 1
// (lambda_reached -1: none did), which the refusal reports.
struct SolveProgress {
  std::size_t it = 0, restarts = 0, steps = 0;
  double lambda_reached = -1;
  std::vector<double> x_reached;
};

// Start: uniform phi, P and c from the amplitude of U against the uniform-phi velocity; or the
// warm start (bands, a Lorentzian guess), phi clipped into range. x_uniform: the uniform one.
std::vector<double> start_of(const BalanceSystem& sys, const PredictInput& in, const Closure& cl,
                             double umax, std::vector<double>& x_uniform) {
  const std::size_t n = sys.n;
  std::vector<double> x(n + 2);
  const double z0 = cl.z_of(in.phi_bar);
  for (std::size_t l = 0; l < n; ++l) x[l] = z0;
  double J0, mu0, th0;
  if (!cl.eval(in.phi_bar, J0, mu0, th0))
    throw InputError("predict: the relations give no J at phi_bar = " + format_number(in.phi_bar));
  uniform_start(sys, J0, umax, x[n], x[n + 1]);
  x_uniform = x;
  if (!in.phi_start.empty()) {
    require(in.phi_start.size() == n, "phi_start size", static_cast<double>(in.phi_start.size()),
            "== number of bins");
    for (std::size_t l = 0; l < n; ++l) {
      x[l] = cl.z_of(in.phi_start[l]);
    }
    if (in.P_start > 0) x[n] = std::log(in.P_start);
    if (std::isfinite(in.c_start)) x[n + 1] = in.c_start + 1;
  }
  return x;
}

// Direct solve from x0, then continuation in the stress-gradient term: at lambda = 0 the
// balance is local (J* follows dU/dy), which converges from the uniform start; lambda then
// grows to 1 in adaptive steps, each started from the previous solution.
int solve_with_continuation(BalanceSystem& sys, const PredictInput& in,
                            const std::vector<double>& x0, std::vector<double>& x,
                            SolveProgress& pr) {
  x = x0;
  sys.lambda = 1;
  int st = solve_stage(sys, x, in, pr.it, pr.restarts);
  if (st == GSL_SUCCESS) return st;
  x = x0;
  double lam = 0, h = 0.1;
  sys.lambda = 0;
  // the exact local balance, polished (its phi come from a bisection), else Powell from x0
  if (!local_balance(sys, in, x)) x = x0;
  st = solve_stage(sys, x, in, pr.it, pr.restarts);
  if (st != GSL_SUCCESS) {
    x = x0;
    st = solve_stage(sys, x, in, pr.it, pr.restarts);
  }
  while (st == GSL_SUCCESS && lam < 1 && pr.it < in.max_iterations) {
    const std::vector<double> x_prev = x;
    sys.lambda = std::min(1.0, lam + h);
    const int s2 = solve_stage(sys, x, in, pr.it, pr.restarts);
    ++pr.steps;
    if (s2 == GSL_SUCCESS) {
      lam = sys.lambda;
      h = std::min(0.5, 1.5 * h);
    } else {
      x = x_prev;
      h *= 0.5;
      if (h < 1e-4) {
        st = s2;
        break;
      }
    }
  }
  if (st == GSL_SUCCESS && lam < 1) st = GSL_EMAXITER;
  if (lam < 1 && pr.steps > 0) {
    pr.lambda_reached = lam;
    pr.x_reached = x;
  }
  sys.lambda = 1;
  return st;
}

// The solution on the bins from the solved x, its residuals R and bin phi.
PredictResult result_of(const BalanceSystem& sys, const PredictInput& in,
                        const std::vector<double>& xs, const std::vector<double>& R,
                        const std::vector<double>& phi, double rmax, const SolveProgress& pr) {
  const std::size_t n = sys.n;
  PredictResult out;
  const double dy = in.ly / static_cast<double>(n);
  out.P = std::exp(xs[n]);
  out.c = xs[n + 1] - 1;
  out.residual = rmax;
  out.iterations = pr.it;
  out.restarts = pr.restarts;
  out.continuation_steps = pr.steps;
  out.sign = sys.sign;
  out.U = in.U;
  out.phi = phi;
  out.y = bin_centres(in, n);
  std::vector<double> ph;
  bin_states(sys, xs.data(), ph, out.J, out.mu, out.theta);
  if (in.walls.on) {
    // no telescoping across walls: the check is the drag against the wall stresses
    add_wall_outputs(sys, in, out);
    out.net_drag = (out.drag_per_area - out.wall_stress_bottom - out.wall_stress_top) / out.P;
    return out;
  }
  // net drag (dimensionless) = sum_faces phi_f (U'_f - u'_f) = -(2 l_d/9) sum dmu*/dy, which
  // telescopes to zero on the periodic grid: a consistency check
  double drag = 0;
  for (std::size_t l = 0; l < n; ++l) {
    const std::size_t u = (l + 1) % n;
    const double phif = 0.5 * (phi[l] + phi[u]);
    drag += phif * (R[l] - 0);  // residual part (0 at convergence)
    drag += -2 * in.drag_length / 9 * (out.sign[u] * out.mu[u] - out.sign[l] * out.mu[l]) / dy;
  }
  out.net_drag = drag;
  return out;
}

}  // namespace

PredictResult predict_profiles(const PredictInput& given, const Closure& cl) {
  const PredictInput in = solver_input(given);
  const std::size_t n = in.U.size();
  if (in.walls.on)
    require(in.xi == 0, "--xi (cooperativity length)", in.xi,
            "0 with walls (the nonlocal kernel is periodic)");
  require_solvable(in, cl);
  require(in.ly > 0, "Ly", in.ly, "> 0");
  require(in.xi >= 0 && in.xi <= in.ly, "--xi (cooperativity length)", in.xi, "0 <= xi <= Ly");
  double umax = 0;
  for (double u : in.U) umax = std::max(umax, std::abs(u));
  if (!(umax > 0)) throw InputError("predict: the imposed flow U is zero everywhere");
  BalanceSystem sys{&in, &cl, signs_of(in), faces_of(in), n};
  std::vector<double> x_uniform;
  std::vector<double> x = start_of(sys, in, cl, umax, x_uniform);

  gsl_quiet();
  SolveProgress pr;
  // x0 is x itself here: the resets to x0 inside then keep the state the failed direct solve
  // left, not the start; the continuation has always started from there, and the results
  // depend on it
  int status = solve_with_continuation(sys, in, x, x, pr);
  // a warm start (a neighbouring closure's solution, the Lorentzian guess) can sit where this
  // closure is singular (phi at the edge of its range): then the default start
  if (status != GSL_SUCCESS && !in.phi_start.empty() && pr.it < in.max_iterations)
    status = solve_with_continuation(sys, in, x_uniform, x, pr);
  if (status == GSL_SUCCESS && in.xi > 0)
    status = nonlocal_continuation(sys, x, in, pr.it, pr.restarts, pr.steps);
  std::vector<double> R(n + 2);
  std::vector<double> phi;
  residuals(sys, x.data(), R.data(), &phi);
  double rmax = 0;
  for (double v : R) rmax = std::max(rmax, std::abs(v));
  if (status != GSL_SUCCESS || !(rmax <= in.tolerance * 10))
    throw InputError(not_converged_message(
        sys, {status, pr.it, pr.steps, rmax, pr.lambda_reached, pr.x_reached}));
  return result_of(sys, in, x, R, phi, rmax, pr);
}

LorentzianResult lorentzian_fit(const PredictInput& in, const Closure& cl) {
  const std::size_t n = in.U.size();
  if (in.walls.on)
    throw InputError(
        "predict --start lorentzian: the bumps are periodic; not for a wall-bounded "
        "gap (use --start uniform)");
  require_solvable(in, cl);
  BalanceSystem sys{&in, &cl, signs_of(in), faces_of(in), n};
  const double dy = in.ly / static_cast<double>(n);
  // stagnation points of U (where sgn(dU/dy) changes between bins l and l+1: face l + 1/2)
  std::vector<double> y0;
  for (std::size_t l = 0; l < n; ++l)
    if (sys.sign[l] * sys.sign[(l + 1) % n] < 0) y0.push_back((static_cast<double>(l) + 1) * dy);
  if (y0.empty()) throw InputError("predict --start lorentzian: U has no stagnation point");
  const std::size_t np = y0.size();
  // parameters: ln a_k, ln b_k (k < np), ln P, c + 1 ; phi_0 from mean(phi) = phi_bar
  auto profile = [&](const double* q, std::vector<double>& phi) {
    phi.assign(n, 0.0);
    for (std::size_t l = 0; l < n; ++l) {
      const double y = (static_cast<double>(l) + 0.5) * dy;
      for (std::size_t k = 0; k < np; ++k) {
        const double a = std::exp(q[k]), b = std::exp(q[np + k]);
        for (int m = -2; m <= 2; ++m) {  // periodic images
          const double d = y - y0[k] - m * in.ly;
          phi[l] += a / (d * d + b * b);
        }
      }
    }
    double mean = 0;
    for (double v : phi) mean += v / static_cast<double>(n);
    for (double& v : phi) v += in.phi_bar - mean;
  };
  // start: bumps of height 0.02 and width Ly/(8 np); P and c as the uniform start
  PredictInput uin = in;
  std::vector<double> q(2 * np + 2);
  const double b0 = in.ly / (8.0 * static_cast<double>(np));
  for (std::size_t k = 0; k < np; ++k) {
    q[np + k] = std::log(b0);
    q[k] = std::log(0.02 * b0 * b0);
  }
  {
    double J0, mu0, th0;
    if (!cl.eval(in.phi_bar, J0, mu0, th0))
      throw InputError("predict: the relations give no J at phi_bar = " +
                       format_number(in.phi_bar));
    double umax = 0;
    for (std::size_t l = 0; l < n; ++l) umax = std::max(umax, std::abs(in.U[l]));
    uniform_start(sys, J0, umax, q[2 * np], q[2 * np + 1]);
  }
  LmProblem prob;
  prob.n_residuals = n + 1;
  prob.max_iterations = in.max_iterations;
  prob.start = q;
  prob.residuals = [&](const double* p, double* r) {
    std::vector<double> phi, x(n + 2), R(n + 2);
    profile(p, phi);
    bool inside = true;
    for (std::size_t l = 0; l < n; ++l) {
      if (!(phi[l] > cl.phi_min() && phi[l] < cl.phi_max())) inside = false;
      x[l] = cl.z_of(phi[l]);
    }
    x[n] = p[2 * np];
    x[n + 1] = p[2 * np + 1];
    const bool ok = residuals(sys, x.data(), R.data()) && inside;
    for (std::size_t l = 0; l < n; ++l) r[l] = ok && std::isfinite(R[l]) ? R[l] : 1e3;
    r[n] = ok && std::isfinite(R[n + 1]) ? R[n + 1] : 1e3;
  };
  gsl_quiet();
  const auto res = levmar(prob, false);
  LorentzianResult out;
  std::vector<double> phi;
  profile(res.p.data(), phi);
  out.phi = phi;
  out.P = std::exp(res.p[2 * np]);
  out.c = res.p[2 * np + 1] - 1;
  out.iterations = res.iterations;
  std::vector<double> r(n + 1);
  prob.residuals(res.p.data(), r.data());
  for (double v : r) out.residual = std::max(out.residual, std::abs(v));
  out.converged = out.residual <= in.tolerance * 10;
  return out;
}

double rms_relative_error(const std::vector<double>& pred, const std::vector<double>& meas) {
  double s = 0, mmax = 0;
  std::size_t n = 0;
  for (double m : meas)
    if (std::isfinite(m)) mmax = std::max(mmax, std::abs(m));
  for (std::size_t i = 0; i < std::min(pred.size(), meas.size()); ++i) {
    // measured values that are zero to rounding (e.g. du of an isolated particle) are skipped
    if (!std::isfinite(pred[i]) || !std::isfinite(meas[i]) || std::abs(meas[i]) <= 1e-12 * mmax)
      continue;
    const double r = (pred[i] - meas[i]) / meas[i];
    s += r * r;
    ++n;
  }
  return n ? std::sqrt(s / static_cast<double>(n)) : std::nan("");
}

}  // namespace densus::analysis
