#include "predict.hpp"

#include <gsl/gsl_multiroots.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "error.hpp"
#include "levmar.hpp"
#include "text_io.hpp"

namespace densus::analysis {

namespace {
const LawFit* find_law(const std::vector<LawFit>& laws, const std::string& name) {
  for (const auto& l : laws)
    if (l.name == name) return &l;
  return nullptr;
}
}  // namespace

Closure::Closure(const std::vector<LawFit>& laws, System system, ClosureMode mode, double phi_JH,
                 double blend_width)
    : mode_(mode), phi_JH_(phi_JH), width_(blend_width) {
  const LawFit* b = find_law(laws, "F1b");
  const LawFit* f2 = find_law(laws, "F2");
  const LawFit* f3 = find_law(laws, "F3");
  const LawFit* a = find_law(laws, "F1a_IH");
  if (!b || !f2 || !f3)
    throw InputError("predict: the relations must include F1b, F2 and F3 (from `collapse`)");
  f1b_ = *b;
  f2_ = *f2;
  f3_ = *f3;
  if (a) {
    f1a_copy_ = *a;
    has_f1a_ = true;
  }
  if (mode_ == ClosureMode::automatic)
    mode_ = system == System::spheres && has_f1a_ && std::isfinite(phi_JH) ? ClosureMode::automatic
                                                                           : ClosureMode::f1b;
  if (mode_ == ClosureMode::f1a && !has_f1a_)
    throw InputError("--closure f1a: the relations have no F1a_IH master curve");
  require(blend_width > 0, "blend_width", blend_width, "> 0");
  // phi range: below the jamming points of the relations the closure uses
  phi_max_ = f3_.value[2];
  if (mode_ != ClosureMode::f1a) phi_max_ = std::min(phi_max_, f1b_.value[2]);
  if (mode_ != ClosureMode::f1b) phi_max_ = std::min(phi_max_, f1a_copy_.value[2]);
  phi_max_ -= 1e-9;
}

bool Closure::solve(bool use_f1a, double phi, double& j, double& m, double& t) const {
  const double r = f3_.get("r"), p = f2_.get("p"), q = f2_.get("q");
  const double c3 = std::log(eval_master(f3_, phi));
  double am, bm, at, bt;  // m = am j + bm, t = at j + bt
  if (use_f1a) {
    const double la = std::log(eval_master(f1a_copy_, phi));
    am = 1;
    bm = la;
    at = 1 - r;
    bt = -r * la - c3;
  } else {
    const double s = f1b_.get("s"), lb = std::log(eval_master(f1b_, phi));
    at = 1 / s;
    bt = -lb / s;
    am = (1 - 1 / s) / r;
    bm = (lb / s - c3) / r;
  }
  if (!std::isfinite(bm + bt)) return false;
  const auto& v = f2_.value;  // ln F2 at J_hi, alpha_1..3
  const double lhi = std::log(f2_.get("J_hi")), llo = std::log(f2_.get("J_lo"));
  const double L0[3] = {v[0] - v[1] * lhi, v[0] - v[2] * lhi,
                        v[0] + v[2] * (llo - lhi) - v[3] * llo};
  const double slope[3] = {v[1], v[2], v[3]};
  const double lo[3] = {lhi, llo, -std::numeric_limits<double>::infinity()};
  const double hi[3] = {std::numeric_limits<double>::infinity(), lhi, llo};
  auto g = [&](double jj) {
    const int k = jj > lhi ? 0 : (jj > llo ? 1 : 2);
    return p * (am * jj + bm) + q * (at * jj + bt) - (L0[k] + slope[k] * jj);
  };
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const double den = p * am + q * at - slope[k];
    if (std::abs(den) < 1e-12) continue;
    const double jj = (L0[k] - p * bm - q * bt) / den;
    if (jj > lo[k] - 1e-12 && jj <= hi[k] + 1e-12) best = std::min(best, jj);
  }
  if (!std::isfinite(best)) {  // no root: closest approach, at one of the two kinks
    best = std::abs(g(lhi)) < std::abs(g(llo)) ? lhi : llo;
  }
  j = best;
  m = am * j + bm;
  t = at * j + bt;
  return std::isfinite(j + m + t);
}

bool Closure::eval(double phi, double& J, double& mu, double& theta) const {
  if (!(phi > 0 && phi < phi_max_ + 1e-9)) return false;
  double j, m, t;
  if (mode_ == ClosureMode::f1a || mode_ == ClosureMode::f1b) {
    if (!solve(mode_ == ClosureMode::f1a, phi, j, m, t)) return false;
  } else {
    const double w = 1 / (1 + std::exp((phi - phi_JH_) / width_));  // 1: F1a, 0: F1b
    double ja = 0, ma = 0, ta = 0, jb = 0, mb = 0, tb = 0;
    const bool oka = w > 1e-12 && solve(true, phi, ja, ma, ta);
    const bool okb = w < 1 - 1e-12 && solve(false, phi, jb, mb, tb);
    if (oka && okb) {
      j = w * ja + (1 - w) * jb;
      m = w * ma + (1 - w) * mb;
      t = w * ta + (1 - w) * tb;
    } else if (oka) {
      j = ja, m = ma, t = ta;
    } else if (okb) {
      j = jb, m = mb, t = tb;
    } else {
      return false;
    }
  }
  J = std::exp(j);
  mu = std::exp(m);
  theta = std::exp(t);
  return std::isfinite(J + mu + theta);
}

namespace {

struct System_ {
  const PredictInput* in;
  const Closure* cl;
  std::vector<double> sign, U_face;
  std::size_t n;
  double lambda = 1;  // continuation factor on the stress-gradient term
};

// Face values of U (between bins l and l+1): given, or the mean of the neighbouring centres.
std::vector<double> faces_of(const PredictInput& in) {
  const std::size_t n = in.U.size();
  if (!in.U_face.empty()) {
    if (in.U_face.size() != n) throw InputError("predict: U_face and U of different lengths");
    return in.U_face;
  }
  std::vector<double> f(n);
  for (std::size_t l = 0; l < n; ++l) f[l] = 0.5 * (in.U[l] + in.U[(l + 1) % n]);
  return f;
}

// Evaluates the residuals for x = (z_0..z_{n-1}, ln P, c + 1); false if the closure fails.
bool residuals(const System_& s, const double* x, double* R,
               std::vector<double>* phi_out = nullptr) {
  const std::size_t n = s.n;
  const auto& in = *s.in;
  // x[n+1] = c + 1: keeps the finite-difference step (relative to |x|) from vanishing at c = 0
  const double dy = in.ly / static_cast<double>(n), P = std::exp(x[n]), c = x[n + 1] - 1;
  std::vector<double> phi(n), Js(n), ms(n);
  bool ok = true;
  for (std::size_t l = 0; l < n; ++l) {
    phi[l] = s.cl->phi_max() / (1 + std::exp(-x[l]));
    double J, mu, th;
    if (!s.cl->eval(phi[l], J, mu, th)) {
      ok = false;
      J = mu = 0;
    }
    Js[l] = s.sign[l] * J;
    ms[l] = s.sign[l] * mu;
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
  R[n + 1] = cum * dy / in.a / static_cast<double>(n);  // u periodic: sum of J* dy = 0
  if (phi_out) *phi_out = phi;
  return ok;
}

int gsl_f(const gsl_vector* x, void* p, gsl_vector* f) {
  const auto* s = static_cast<const System_*>(p);
  std::vector<double> R(s->n + 2);
  const bool ok = residuals(*s, gsl_vector_const_ptr(x, 0), R.data());
  // where the relations give no answer, return a large residual: the trust region then
  // shrinks back towards the region where they do (an error status would stop the solver)
  for (std::size_t k = 0; k < R.size(); ++k)
    gsl_vector_set(f, k, ok && std::isfinite(R[k]) ? R[k] : 1e6);
  return GSL_SUCCESS;
}

std::vector<double> signs_of(const PredictInput& in) {
  const std::size_t n = in.U.size();
  if (!in.sign.empty()) {
    if (in.sign.size() != n) throw InputError("predict: sign and U of different lengths");
    return in.sign;
  }
  std::vector<double> s(n);
  for (std::size_t l = 0; l < n; ++l) {
    const double d = in.U[(l + 1) % n] - in.U[(l + n - 1) % n];
    s[l] = d > 0 ? 1.0 : (d < 0 ? -1.0 : 0.0);
  }
  return s;
}

}  // namespace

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
  return U;
}

namespace {
// One run of Powell's hybrid method from x (updated in place). It stalls (GSL_ENOPROG/ENOPROGJ)
// when its trust region collapses in a stiff spot; restarting it from where it stopped (fresh
// Jacobian and trust radius) usually gets it going again.
int solve_stage(const System_& sys, std::vector<double>& x, const PredictInput& in, std::size_t& it,
                std::size_t& restarts) {
  const std::size_t n = sys.n;
  gsl_multiroot_function F{gsl_f, n + 2, const_cast<System_*>(&sys)};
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
}  // namespace

PredictResult predict_profiles(const PredictInput& in, const Closure& cl) {
  const std::size_t n = in.U.size();
  require(n >= 4, "number of bins", static_cast<double>(n), ">= 4");
  require(in.phi_bar > 0 && in.phi_bar < cl.phi_max(), "phi_bar", in.phi_bar,
          "0 < phi_bar < phi_J of the relations = " + format_number(cl.phi_max()));
  require(in.ly > 0, "Ly", in.ly, "> 0");
  double umax = 0;
  for (double u : in.U) umax = std::max(umax, std::abs(u));
  if (!(umax > 0)) throw InputError("predict: the imposed flow U is zero everywhere");
  System_ sys{&in, &cl, signs_of(in), faces_of(in), n};

  // start: uniform phi; P and c from the amplitude of U against the uniform-phi velocity
  std::vector<double> x(n + 2);
  const double z0 = -std::log(cl.phi_max() / in.phi_bar - 1);
  for (std::size_t l = 0; l < n; ++l) x[l] = z0;
  double J0, mu0, th0;
  if (!cl.eval(in.phi_bar, J0, mu0, th0))
    throw InputError("predict: the relations give no J at phi_bar = " + format_number(in.phi_bar));
  {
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
    x[n] = std::log(P0);
    x[n + 1] = c0 + 1;
  }

  gsl_quiet();
  const std::vector<double> x_start = x;
  std::size_t it = 0, restarts = 0, steps = 0;
  int status = solve_stage(sys, x, in, it, restarts);
  if (status != GSL_SUCCESS) {
    // Continuation in the stress-gradient term: at lambda = 0 the balance is local (J* follows
    // dU/dy), which converges from the uniform start; lambda then grows to 1 in adaptive steps,
    // each started from the previous solution.
    x = x_start;
    double lam = 0, h = 0.1;
    sys.lambda = 0;
    status = solve_stage(sys, x, in, it, restarts);
    while (status == GSL_SUCCESS && lam < 1 && it < in.max_iterations) {
      const std::vector<double> x_prev = x;
      sys.lambda = std::min(1.0, lam + h);
      const int st = solve_stage(sys, x, in, it, restarts);
      ++steps;
      if (st == GSL_SUCCESS) {
        lam = sys.lambda;
        h = std::min(0.5, 1.5 * h);
      } else {
        x = x_prev;
        h *= 0.5;
        if (h < 1e-4) {
          status = st;
          break;
        }
      }
    }
    if (status == GSL_SUCCESS && lam < 1) status = GSL_EMAXITER;
    sys.lambda = 1;
  }
  const std::vector<double>& xs = x;
  std::vector<double> R(n + 2);
  std::vector<double> phi;
  residuals(sys, xs.data(), R.data(), &phi);
  double rmax = 0;
  for (double v : R) rmax = std::max(rmax, std::abs(v));
  double jlo = std::numeric_limits<double>::infinity(), jhi = 0;
  for (int k = 0; k <= 200; ++k) {
    double J, mu, th;
    if (cl.eval(0.3 + (cl.phi_max() - 0.3) * k / 200.0, J, mu, th)) {
      jlo = std::min(jlo, J);
      jhi = std::max(jhi, J);
    }
  }
  if (status != GSL_SUCCESS || !(rmax <= in.tolerance * 10))
    throw InputError(
        "predict: the momentum balance did not converge (" +
        std::string(status == GSL_CONTINUE ? "iteration limit" : gsl_strerror(status)) + " after " +
        std::to_string(it) + " iterations and " + std::to_string(steps) +
        " continuation steps, max |residual| = " + format_number(rmax) +
        "); the closure gives J in [" + format_number(jlo) + ", " + format_number(jhi) +
        "] for phi in [0.3, " + format_number(cl.phi_max()) +
        ") (the stagnation planes of U need J -> 0, so min J must be small); try "
        "another --closure, or check phi_bar and that U is periodic on the bins");
  PredictResult out;
  const double dy = in.ly / static_cast<double>(n);
  out.P = std::exp(xs[n]);
  out.c = xs[n + 1] - 1;
  out.residual = rmax;
  out.iterations = it;
  out.restarts = restarts;
  out.continuation_steps = steps;
  out.sign = sys.sign;
  out.U = in.U;
  out.phi = phi;
  for (std::size_t l = 0; l < n; ++l) {
    out.y.push_back((static_cast<double>(l) + 0.5) * dy);
    double J, mu, th;
    cl.eval(phi[l], J, mu, th);
    out.J.push_back(J);
    out.mu.push_back(mu);
    out.theta.push_back(th);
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
