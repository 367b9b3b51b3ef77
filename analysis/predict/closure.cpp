#include "predict/closure.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>

#include "core/error.hpp"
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
  // limit phi: with a logistic blend it did (F1a_IH's phi_J just above phi_J^H pulled the
  // blended J to zero there and back up to F1b's beyond, a J(phi) that is not monotonic and a
  // balance that did not converge).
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

}  // namespace densus::analysis
