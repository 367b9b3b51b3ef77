#include "predict.hpp"

#include <gsl/gsl_multiroots.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>

#include "core/error.hpp"
#include "core/levmar.hpp"
#include "core/text_io.hpp"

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
  // phi range: below the jamming points of the relations the closure uses. The auto blend
  // hands over to F1b before F1a's own jamming point (blend_centre_), so there F1a's does not
  // limit phi: with a logistic blend it did (F1a_IH's phi_J 0.631 just above phi_J^H 0.625 on
  // the reduced-scale spheres pulled the blended J to zero at 0.631 and back up to F1b's
  // beyond, a J(phi) that is not monotonic and a balance that did not converge).
  phi_max_ = f3_.value[2];
  if (mode_ != ClosureMode::f1a) phi_max_ = std::min(phi_max_, f1b_.value[2]);
  if (mode_ == ClosureMode::f1a) phi_max_ = std::min(phi_max_, f1a_copy_.value[2]);
  if (mode_ == ClosureMode::automatic)
    blend_centre_ = std::min(phi_JH_, f1a_copy_.value[2] - 3 * width_);
  phi_max_ -= 1e-9;
}

double Closure::f1b_alone_above() const {
  if (mode_ == ClosureMode::f1a) return std::numeric_limits<double>::infinity();
  return mode_ == ClosureMode::automatic ? blend_centre_ + 2 * width_ : 0.0;
}

double Closure::f1a_weight(double phi) const {
  // 1 (F1a) below blend_centre - 2 width, 0 (F1b) above blend_centre + 2 width, a C1 cubic
  // (smoothstep) between: exactly one relation outside the transition
  const double t = (phi - (blend_centre_ - 2 * width_)) / (4 * width_);
  if (t <= 0) return 1;
  if (t >= 1) return 0;
  return 1 - t * t * (3 - 2 * t);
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
    if (jj > lo[k] - 1e-12 && jj <= hi[k] + 1e-12) {
      if (!std::isfinite(best))
        best = jj;
      else
        best = largest_root_ ? std::max(best, jj) : std::min(best, jj);
    }
  }
  if (!std::isfinite(best)) {  // no root: closest approach, at one of the two kinks
    best = std::abs(g(lhi)) < std::abs(g(llo)) ? lhi : llo;
  }
  j = best;
  m = am * j + bm;
  t = at * j + bt;
  return std::isfinite(j + m + t);
}

std::string Closure::fold_note() const {
  // In j = ln J the F2 equation is g(j) = (p am + q at - alpha_k) j - const_k = 0 on branch k,
  // with am, at independent of phi. Where the coefficient changes sign across a break, g has
  // an extremum there: the two roots approach the break as phi changes, merge and vanish, so
  // J(phi) cannot pass the break.
  const double r = f3_.get("r"), p = f2_.get("p"), q = f2_.get("q");
  std::string out;
  auto one = [&](bool f1a, const char* name) {
    const double s = f1b_.get("s");
    const double am = f1a ? 1.0 : (1 - 1 / s) / r, at = f1a ? 1 - r : 1 / s;
    const double base = p * am + q * at;
    const double c[3] = {base - f2_.value[1], base - f2_.value[2], base - f2_.value[3]};
    const char* brk[2] = {"J_hi", "J_lo"};
    const double bj[2] = {f2_.get("J_hi"), f2_.get("J_lo")};
    for (int k = 0; k < 2; ++k)
      if (c[k] * c[k + 1] < 0)
        out += std::string("; the ") + name + " closure folds at the F2 break " + brk[k] + " = " +
               format_number(bj[k]) + " (p am + q at = " + format_number(base) +
               " lies between alpha_" + std::to_string(k + 1) + " = " +
               format_number(f2_.value[1 + k]) + " and alpha_" + std::to_string(k + 2) + " = " +
               format_number(f2_.value[2 + k]) +
               "), so its J cannot cross that break: the F2 slopes on either side of it need "
               "more data";
  };
  if (mode_ != ClosureMode::f1b && has_f1a_) one(true, "F1a");
  if (mode_ != ClosureMode::f1a) one(false, "F1b");
  return out;
}

std::string Closure::rise_note() const {
  // Near a jamming point shared by F1b and F3 (within a few 1e-3), mu^r = F1b/F3 stays finite
  // while J/Theta_s^s = F1b -> 0; F2 then has Theta_s^q ~ J^alpha, so J rises there wherever the
  // F1b closure's determinant det = p (1 - s) - r q + s r alpha is positive (s = 1: J ~
  // F1b^(-q/det)).
  if (mode_ == ClosureMode::f1a || !fold_note().empty()) return "";  // a fold says it all
  const double gap = f3_.value[2] - f1b_.value[2];
  if (!(std::abs(gap) < 0.005)) return "";
  return "; the cause: F3's jamming point (" + format_number(f3_.value[2]) + ") lies at F1b's (" +
         format_number(f1b_.value[2]) +
         "), so mu stays finite where J/Theta_s -> 0, and with F2's slopes above the closure's "
         "coefficient J rises towards it (a shared jamming point needs F2's lowest slope below "
         "that coefficient, as the paper's alpha_3 = 0.55 < q = 0.6; these data, with few points "
         "below J_lo, put it above): add dense runs with J below J_lo, or try the other --weights";
}

double Closure::z_of(double phi) const {
  const double f = std::clamp((phi - phi_min_) / (phi_max_ - phi_min_), 1e-9, 1 - 1e-9);
  return -std::log(1 / f - 1);
}

double Closure::restrict_to_data(double phi_data_min, double phi_bar) {
  // Fitted curves extrapolated below their data can give J(phi) a maximum at low phi, where
  // the balance is singular: the solver's phi starts at that maximum, at most kPhiBelowData
  // below the loosest data point.
  const double lo = std::max(1e-3, phi_data_min - kPhiBelowData);
  if (!(phi_max_ > lo)) return phi_min_;
  const int n = 600;
  std::vector<double> ph(n + 1), J(n + 1);
  std::vector<bool> ok(n + 1);
  for (int k = 0; k <= n; ++k) {
    ph[k] = lo + (phi_max_ - lo) * k / n;
    double mu, th;
    ok[k] = eval(ph[k], J[k], mu, th);
  }
  // from phi_bar down while J still rises (the maximum of J below phi_bar ends the range), and up
  // while the closure has an answer. Above phi_bar J(phi) need not fall strictly: a wiggle
  // there (where the F1a/F1b blend hands over, J differing by a factor 3 between them) once cut
  // the range below the phi the stagnation planes need, and the balance then had no solution.
  int kb = 0;
  while (kb < n && ph[kb + 1] <= phi_bar) ++kb;
  if (!ok[kb]) return phi_min_;
  int a = kb, b = kb;
  while (a > 0 && ok[a - 1] && J[a - 1] > J[a]) --a;
  while (b < n && ok[b + 1]) ++b;
  if (a == b) return phi_min_;
  phi_min_ = ph[a];
  if (b < n) phi_max_ = ph[b];
  return phi_min_;
}

bool Closure::eval(double phi, double& J, double& mu, double& theta) const {
  if (!(phi > 0 && phi < phi_max_ + 1e-9)) return false;
  double j, m, t;
  if (mode_ == ClosureMode::f1a || mode_ == ClosureMode::f1b) {
    if (!solve(mode_ == ClosureMode::f1a, phi, j, m, t)) return false;
  } else {
    const double w = f1a_weight(phi);  // 1: F1a, 0: F1b
    double ja = 0, ma = 0, ta = 0, jb = 0, mb = 0, tb = 0;
    const bool oka = w > 0 && solve(true, phi, ja, ma, ta);
    const bool okb = w < 1 && solve(false, phi, jb, mb, tb);
    if ((w > 0 && !oka) || (w < 1 && !okb)) return false;  // no silent switch to the other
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
  J = std::exp(j + off_[0]);
  mu = std::exp(m + off_[1]);
  theta = std::exp(t + off_[2]);
  return std::isfinite(J + mu + theta);
}

ClosureFit closure_fit(const Closure& cl, const std::vector<Point>& pts) {
  ClosureFit f;
  double sj = 0, sm = 0, st = 0;
  for (const auto& p : pts) {
    double J, mu, th;
    if (p.homogeneous || !(p.J > 0 && p.mu > 0 && p.theta > 0) || !cl.eval(p.phi, J, mu, th))
      continue;
    sj += std::pow(std::log(J / p.J), 2);
    sm += std::pow(std::log(mu / p.mu), 2);
    st += std::pow(std::log(th / p.theta), 2);
    ++f.n;
  }
  if (f.n) {
    const double n = static_cast<double>(f.n);
    f.rms_lnJ = std::sqrt(sj / n);
    f.rms_lnmu = std::sqrt(sm / n);
    f.rms_lntheta = std::sqrt(st / n);
  }
  return f;
}

ClosureFit phi_function_floor(const std::vector<Point>& pts, double width) {
  require(width > 0, "phi bin width", width, "> 0");
  std::map<long, std::vector<std::array<double, 3>>> bins;  // bin -> (ln J, ln mu, ln Theta_s)
  for (const auto& p : pts)
    if (!p.homogeneous && p.J > 0 && p.mu > 0 && p.theta > 0 && std::isfinite(p.phi))
      bins[std::lround(std::floor(p.phi / width))].push_back(
          {std::log(p.J), std::log(p.mu), std::log(p.theta)});
  ClosureFit f;
  double s[3] = {0, 0, 0};
  for (const auto& [k, v] : bins) {
    double m[3] = {0, 0, 0};
    for (const auto& x : v)
      for (int i = 0; i < 3; ++i) m[i] += x[i] / static_cast<double>(v.size());
    for (const auto& x : v)
      for (int i = 0; i < 3; ++i) s[i] += (x[i] - m[i]) * (x[i] - m[i]);
    f.n += v.size();
  }
  if (f.n) {
    const double n = static_cast<double>(f.n);
    f.rms_lnJ = std::sqrt(s[0] / n);
    f.rms_lnmu = std::sqrt(s[1] / n);
    f.rms_lntheta = std::sqrt(s[2] / n);
  }
  return f;
}

double closure_lnJ_rms(const Closure& cl, const std::vector<Point>& pts, std::size_t* used) {
  const auto f = closure_fit(cl, pts);
  if (used) *used = f.n;
  return f.rms_lnJ;
}

double choose_root_rule(Closure& cl, const std::vector<Point>& pts) {
  cl.set_largest_root(false);
  const double rs = closure_lnJ_rms(cl, pts);
  cl.set_largest_root(true);
  const double rl = closure_lnJ_rms(cl, pts);
  if (!(rl < rs)) {
    cl.set_largest_root(false);
    return rs;
  }
  return rl;
}

namespace {

struct System_ {
  const PredictInput* in;
  const Closure* cl;
  std::vector<double> sign, U_face;
  std::size_t n;
  double lambda = 1;  // continuation factor on the stress-gradient term
};

// A bin's state from its solver coordinate z: phi = phi_min + (phi_max - phi_min)/(1 + e^-z);
// false where the closure has no answer.
bool state_of(const System_& s, double z, double& phi, double& J, double& mu, double& th) {
  phi = s.cl->phi_min() + (s.cl->phi_max() - s.cl->phi_min()) / (1 + std::exp(-z));
  return s.cl->eval(phi, J, mu, th);
}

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
    double J, mu, th;
    if (!state_of(s, x[l], phi[l], J, mu, th)) {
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

// phi at which the closure's J equals Jt, by bisection on [a, b] (J taken to fall with phi there).
double phi_of_J(const Closure& cl, double Jt, double a, double b) {
  for (int k = 0; k < 80; ++k) {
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
// phi range, where the logistic map is flat, and stopped with a singular Jacobian (reduced-scale
// spheres, two-harmonic run at phi_bar 0.575; mu_p 0.5 at phi_bar 0.55, optimised weights).
// Returns false where no such state exists in the closure's range (a bin whose U difference
// has the wrong sign for its sgn(gammadot), J out of the closure's range, no root for P).
bool local_balance(const System_& sys, const PredictInput& in, std::vector<double>& x) {
  const std::size_t n = sys.n;
  const Closure& cl = *sys.cl;
  const double dy = in.ly / static_cast<double>(n);
  std::vector<double> du(n);
  double dmin = std::numeric_limits<double>::infinity(), dmax = 0;
  for (std::size_t l = 0; l < n; ++l) {
    du[l] = sys.sign[l] * (sys.U_face[l] - sys.U_face[(l + n - 1) % n]);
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
  x[n + 1] = sys.U_face[n - 1] * in.eta / (in.a * std::exp(lP)) + 1;
  return true;
}

// What both solvers need: enough bins and a mean phi inside the closure's range.
void require_solvable(const PredictInput& in, const Closure& cl) {
  const std::size_t n = in.U.size();
  require(n >= 4, "number of bins", static_cast<double>(n), ">= 4");
  require(in.phi_bar > cl.phi_min() && in.phi_bar < cl.phi_max(), "phi_bar", in.phi_bar,
          format_number(cl.phi_min()) + " < phi_bar < phi_J of the relations = " +
              format_number(cl.phi_max()) + " (the range of phi where the closure holds)");
}
}  // namespace

PredictResult predict_profiles(const PredictInput& in, const Closure& cl) {
  const std::size_t n = in.U.size();
  require_solvable(in, cl);
  require(in.ly > 0, "Ly", in.ly, "> 0");
  double umax = 0;
  for (double u : in.U) umax = std::max(umax, std::abs(u));
  if (!(umax > 0)) throw InputError("predict: the imposed flow U is zero everywhere");
  System_ sys{&in, &cl, signs_of(in), faces_of(in), n};

  // start: uniform phi; P and c from the amplitude of U against the uniform-phi velocity
  std::vector<double> x(n + 2);
  const double z0 = cl.z_of(in.phi_bar);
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
  const std::vector<double> x_uniform = x;
  if (!in.phi_start.empty()) {  // warm start (bands, a Lorentzian guess): phi clipped into range
    require(in.phi_start.size() == n, "phi_start size", static_cast<double>(in.phi_start.size()),
            "== number of bins");
    for (std::size_t l = 0; l < n; ++l) {
      x[l] = cl.z_of(in.phi_start[l]);
    }
    if (in.P_start > 0) x[n] = std::log(in.P_start);
    if (std::isfinite(in.c_start)) x[n + 1] = in.c_start + 1;
  }

  gsl_quiet();
  std::size_t it = 0, restarts = 0, steps = 0;
  // direct solve, then continuation in the stress-gradient term: at lambda = 0 the balance is
  // local (J* follows dU/dy), which converges from the uniform start; lambda then grows to 1
  // in adaptive steps, each started from the previous solution
  double lam_reached = -1;  // where the last continuation stopped (-1: none did)
  std::vector<double> x_reached;
  auto attempt = [&](const std::vector<double>& x0) {
    x = x0;
    sys.lambda = 1;
    int st = solve_stage(sys, x, in, it, restarts);
    if (st == GSL_SUCCESS) return st;
    x = x0;
    double lam = 0, h = 0.1;
    sys.lambda = 0;
    // the exact local balance, polished (its phi come from a bisection), else Powell from x0
    if (!local_balance(sys, in, x)) x = x0;
    st = solve_stage(sys, x, in, it, restarts);
    if (st != GSL_SUCCESS) {
      x = x0;
      st = solve_stage(sys, x, in, it, restarts);
    }
    while (st == GSL_SUCCESS && lam < 1 && it < in.max_iterations) {
      const std::vector<double> x_prev = x;
      sys.lambda = std::min(1.0, lam + h);
      const int s2 = solve_stage(sys, x, in, it, restarts);
      ++steps;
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
    if (lam < 1 && steps > 0) {
      lam_reached = lam;
      x_reached = x;
    }
    sys.lambda = 1;
    return st;
  };
  int status = attempt(x);
  // a warm start (a neighbouring closure's solution, the Lorentzian guess) can sit where this
  // closure is singular (phi at the edge of its range): then the default start
  if (status != GSL_SUCCESS && !in.phi_start.empty() && it < in.max_iterations)
    status = attempt(x_uniform);
  const std::vector<double>& xs = x;
  std::vector<double> R(n + 2);
  std::vector<double> phi;
  residuals(sys, xs.data(), R.data(), &phi);
  double rmax = 0;
  for (double v : R) rmax = std::max(rmax, std::abs(v));
  double jlo = std::numeric_limits<double>::infinity(), jhi = 0, phi_jlo = cl.phi_max();
  for (int k = 0; k <= 200; ++k) {
    double J, mu, th;
    const double ph = cl.phi_min() + (cl.phi_max() - cl.phi_min()) * k / 200.0;
    if (cl.eval(ph, J, mu, th)) {
      if (J < jlo) phi_jlo = ph;
      jlo = std::min(jlo, J);
      jhi = std::max(jhi, J);
    }
  }
  if (status != GSL_SUCCESS || !(rmax <= in.tolerance * 10)) {
    // Feasibility of the local balance (lambda = 0): a bin needs J_l = |dU_l| eta/(P dy), so
    // the smallest admissible P puts the fastest bin at the closure's largest J; every larger P
    // only raises phi. If even that P gives mean(phi) > phi_bar, mass conservation cannot hold.
    std::string why;
    const double jmax = cl.eval(cl.phi_min(), J0, mu0, th0) ? J0 : std::nan("");
    if (std::isfinite(jmax)) {
      const double dyb = in.ly / static_cast<double>(n);
      double dumax = 0;
      std::vector<double> du(n);
      for (std::size_t l = 0; l < n; ++l) {
        du[l] = std::abs(sys.U_face[l] - sys.U_face[(l + n - 1) % n]);
        dumax = std::max(dumax, du[l]);
      }
      const double Pmin = in.eta * dumax / (dyb * jmax);
      double mean = 0;
      for (std::size_t l = 0; l < n; ++l) {
        const double Jl = in.eta * du[l] / (Pmin * dyb);
        double a = cl.phi_min(), b = cl.phi_max();  // J falls with phi on [a, b]
        for (int k = 0; k < 60; ++k) {
          const double m = 0.5 * (a + b);
          double Jm, mm, tm;
          (cl.eval(m, Jm, mm, tm) && Jm > Jl ? a : b) = m;
        }
        mean += 0.5 * (a + b) / static_cast<double>(n);
      }
      if (mean > in.phi_bar)
        why = "; the closure cannot carry the flow: its largest J is " + format_number(jmax) +
              " (at phi = " + format_number(cl.phi_min()) +
              "), and with the fastest bin there the local balance already needs mean(phi) = " +
              format_number(mean) + " > phi_bar = " + format_number(in.phi_bar) +
              " (the closure underestimates J at low phi: compare its J with the data, or use "
              "another --closure)";
      // the other end: the largest admissible P puts the slowest bin at the closure's smallest
      // J; if even that densest state has mean(phi) < phi_bar, the closure cannot give the small
      // J the slowest bins need (measured: the rods' uncalibrated closure, J flat at 0.17-0.05)
      double dumin = std::numeric_limits<double>::infinity();
      for (double d : du)
        if (d > 1e-12 * dumax) dumin = std::min(dumin, d);
      if (why.empty() && std::isfinite(dumin) && jlo > 0 && std::isfinite(jlo)) {
        const double Pmax = in.eta * dumin / (dyb * jlo);
        double dense = 0;
        for (std::size_t l = 0; l < n; ++l) {
          const double Jl = in.eta * du[l] / (Pmax * dyb);
          double a = cl.phi_min(), b = phi_jlo;  // J taken to fall with phi on [a, b]
          for (int k = 0; k < 60; ++k) {
            const double m = 0.5 * (a + b);
            double Jm, mm, tm;
            (cl.eval(m, Jm, mm, tm) && Jm > Jl ? a : b) = m;
          }
          dense += 0.5 * (a + b) / static_cast<double>(n);
        }
        if (dense < in.phi_bar)
          why = "; the closure cannot give the small J of the slowest bins: its smallest J is " +
                format_number(jlo) + " (at phi = " + format_number(phi_jlo) +
                "), and with the slowest bin there the local balance reaches only mean(phi) = " +
                format_number(dense) + " < phi_bar = " + format_number(in.phi_bar) +
                " (its J does not fall far enough with phi: compare it with the data's at the "
                "densest points, calibrate it, or use another --closure)";
      }
    }
    // where the continuation stopped with bins at the dense end of the closure's range, the
    // balance needs a smaller J there than the closure gives: say so, with the relation at fault
    if (lam_reached >= 0 && x_reached.size() == n + 2) {
      const double dyb = in.ly / static_cast<double>(n);
      std::string bins;
      double phi_edge = 0, J_edge = 0;
      std::size_t n_edge = 0;
      for (std::size_t l = 0; l < n; ++l) {
        const double ph =
            cl.phi_min() + (cl.phi_max() - cl.phi_min()) / (1 + std::exp(-x_reached[l]));
        if (ph < cl.phi_max() - 2e-3 * (cl.phi_max() - cl.phi_min())) continue;
        double Jl, ml, tl;
        cl.eval(ph, Jl, ml, tl);
        if (n_edge++ < 6)
          bins += std::string(bins.empty() ? "" : ", ") +
                  format_number((static_cast<double>(l) + 0.5) * dyb);
        phi_edge = std::max(phi_edge, ph);
        J_edge = Jl;
      }
      if (n_edge > 0)
        why += "; the continuation in the stress-gradient term stopped at lambda = " +
               format_number(lam_reached) + " with the bins at y = " + bins +
               (n_edge > 6 ? ", ..." : "") +
               " at the dense end of the closure's range (phi = " + format_number(phi_edge) +
               ", J = " + format_number(J_edge) + ")" +
               (J_edge < 1e-12
                    ? std::string(": J and mu vanish there already, and the balance needs a "
                                  "smaller stress jump across the stagnation planes than the "
                                  "closure's mu beside them allows (the continuation cannot pass "
                                  "it); allowed are a weaker stress gradient (a "
                                  "smaller kappa or phi_bar) or coarser bins")
                    : std::string(": the balance needs a smaller J there than the closure "
                                  "gives; allowed are flows whose slowest bins need J above "
                                  "that (a smaller phi_bar or a weaker stress gradient)"));
    }
    {  // a closure whose J has its smallest value below the jamming point and rises beyond it
      // cannot give the stagnation bins a smaller J (reduced-scale spheres at mu_p 0.2 with the
      // optimised weights: the smallest root of the F1b closure has its minimum 1.0e-4 at phi
      // 0.680, rises to 2.2e-3 at 0.696 and vanishes at 0.70, F2's slopes straddling it). With
      // F3's jamming point at F1b's the rise comes before a plunge at the very end (results/small,
      // paper weights: 1.7e-4 at 0.676, 4e-2 at 0.713, then 5e-21 within 5e-4 of phi_J): the
      // peak, not the end of the range, is what the stagnation bins cannot pass.
      // the largest rise J(phi_2)/J(phi_1), phi_bar <= phi_1 < phi_2 (running minimum)
      double run = std::numeric_limits<double>::infinity(), ph_run = in.phi_bar;
      double Jm = std::numeric_limits<double>::infinity(), phm = in.phi_bar;
      double Jpk = 0, phpk = in.phi_bar;
      for (int k = 0; k <= 400; ++k) {
        const double ph = in.phi_bar + (cl.phi_max() - in.phi_bar) * k / 400.0;
        double Jk, mk, tk;
        if (!cl.eval(ph, Jk, mk, tk)) continue;
        if (Jk < run) run = Jk, ph_run = ph;
        if (!(Jpk > 0) || Jk / run > Jpk / Jm) Jm = run, phm = ph_run, Jpk = Jk, phpk = ph;
      }
      if (std::isfinite(Jm) && phm < cl.phi_max() - 0.005 && Jpk > 2 * Jm)
        why += "; above phi_bar the closure's J has a minimum, " + format_number(Jm) +
               ", at phi = " + format_number(phm) + " and rises beyond it to " +
               format_number(Jpk) + " at phi = " + format_number(phpk) + " (its range ends at " +
               format_number(cl.phi_max()) +
               "): no state it allows gives the bins next to the stagnation planes a smaller J, "
               "and this flow needs one (allowed: flows whose slowest bins need J above " +
               format_number(Jm) + ": a smaller phi_bar or kappa; or other --weights)" +
               cl.rise_note();
    }
    throw InputError(
        "predict: the momentum balance did not converge (" +
        std::string(status == GSL_CONTINUE ? "iteration limit" : gsl_strerror(status)) + " after " +
        std::to_string(it) + " iterations and " + std::to_string(steps) +
        " continuation steps, max |residual| = " + format_number(rmax) +
        "); the closure gives J in [" + format_number(jlo) + ", " + format_number(jhi) +
        "] for phi in [" + format_number(cl.phi_min()) + ", " + format_number(cl.phi_max()) +
        ") (the stagnation planes of U need J -> 0, so min J must be small); try "
        "another --closure, or check phi_bar and that U is periodic on the bins" +
        why + cl.fold_note());
  }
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
    double J, mu, th, ph;
    state_of(sys, xs[l], ph, J, mu, th);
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

LorentzianResult lorentzian_fit(const PredictInput& in, const Closure& cl) {
  const std::size_t n = in.U.size();
  require_solvable(in, cl);
  System_ sys{&in, &cl, signs_of(in), faces_of(in), n};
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
    std::vector<double> I(n);
    double cum = 0, Imean = 0, umax = 0;
    for (std::size_t l = 0; l < n; ++l) {
      cum += sys.sign[l] * J0;
      I[l] = dy / in.a * cum;
      Imean += I[l] / static_cast<double>(n);
      umax = std::max(umax, std::abs(in.U[l]));
    }
    double imax = 0;
    for (double v : I) imax = std::max(imax, std::abs(v - Imean));
    const double P0 = in.eta * umax / (in.a * std::max(imax, 1e-300));
    double c0 = 0;
    for (std::size_t l = 0; l < n; ++l)
      c0 += (sys.U_face[l] * in.eta / (in.a * P0) - I[l]) / static_cast<double>(n);
    q[2 * np] = std::log(P0);
    q[2 * np + 1] = c0 + 1;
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
