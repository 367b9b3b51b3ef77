#include "laws/master_curves.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/levmar.hpp"
#include "core/text_io.hpp"

namespace densus::analysis {

CollapseSpec paper_spec(System s) {
  CollapseSpec c;
  c.system = s;
  if (s == System::rods) {
    c.f1b_exponent = 2.4;
    c.f2_p = 1.2;
    c.f2_q = 0.8;
    c.f3_r = 0.5;
    c.f3_phi_power = 1.0;
    c.break_hi = 2e-2;
    c.break_lo = 8e-4;
  }
  return c;
}

namespace {

struct XY {
  std::vector<double> x, y, sx, sy;  // y is a logarithm; sx error of x, sy error of y
};

constexpr double kMaxXErrRatio = 3.0;

// phi_J reparametrised as max(x) + exp(theta) so that phi_J - phi > 0 throughout the fit.
LawFit fit_log_model(const XY& d, std::vector<double> start, bool weighted,
                     const std::function<double(const double*, double)>& model,
                     std::size_t jam_index, double xmax,
                     std::vector<std::vector<double>> starts = {}) {
  const std::size_t n = d.x.size();
  if (n < start.size() + 1)
    throw InputError("master-curve fit needs at least " + std::to_string(start.size() + 1) +
                     " points, got " + std::to_string(n));
  LmProblem prob;
  prob.n_residuals = n;
  prob.residuals = [&](const double* p, double* r) {
    for (std::size_t i = 0; i < n; ++i) {
      const double f = model(p, d.x[i]);
      double s = 1;
      if (weighted) {
        const double h = 1e-6 * std::max(1.0, std::abs(d.x[i]));
        const double df = (model(p, d.x[i] + h) - model(p, d.x[i] - h)) / (2 * h);
        // Effective variance, with the x-error part capped at kMaxXErrRatio times the y error:
        // the linearisation behind it fails where f diverges within +-sx, and uncapped it lets
        // a fit park phi_J on the densest point, whose residual then vanishes as
        // 1/f'(x) -> 0 although its J is finite (a jamming point the data do not support).
        const double ex = std::min(std::abs(df) * d.sx[i], kMaxXErrRatio * d.sy[i]);
        s = std::sqrt(d.sy[i] * d.sy[i] + ex * ex);
        if (!(s > 0)) s = 1;
      }
      r[i] = (d.y[i] - f) / s;
    }
  };
  if (starts.empty()) starts.push_back(start);
  LmResult best;
  best.chi2 = std::numeric_limits<double>::infinity();
  for (const auto& s : starts) {
    prob.start = s;
    const auto res = levmar(prob, !weighted);
    if (std::isfinite(res.chi2) && res.chi2 < best.chi2) best = res;
  }
  if (!std::isfinite(best.chi2)) throw InputError("master-curve fit failed from every start");
  // weighted: PDG scale factor when the scatter exceeds the errors
  if (weighted && best.chi2_red > 1)
    for (auto& e : best.err) e *= std::sqrt(best.chi2_red);
  LawFit out;
  out.value = best.p;
  out.error = best.err;
  if (jam_index < best.p.size()) {  // report phi_J itself
    const double ex = std::exp(best.p[jam_index]);
    out.value[jam_index] = xmax + ex;
    out.error[jam_index] = ex * best.err[jam_index];
    // an error of exactly 0 is GSL's covariance of a direction the residuals do not depend on:
    // the fit ran phi_J onto the densest point, where (with D1 (phi_J - phi)^2 >> 1 on the rest
    // of the data) it changes nothing. It is not determined, and is not the user's fixed
    // value either (fit_jam_model): NaN, so that collapse flags it and predict does not take it
    // as a bound on phi
    if (!(best.err[jam_index] > 0)) {
      out.error[jam_index] = std::nan("");
      out.message += "; phi_J ran onto the densest data point (not placed by the data)";
    }
  }
  out.chi2 = best.chi2;
  out.chi2_red = best.chi2_red;
  out.dof = best.dof;
  out.n_points = n;
  out.weighted = weighted;
  out.converged = best.converged;
  out.message = best.message;
  return out;
}

// Starts of the jamming-point models (F1b, F3): amplitude just above the largest data value
// (by `offset` in ln), the second amplitude over decades, the gap to phi_J^IH from 0.003 to 0.08.
std::vector<std::vector<double>> jam_model_starts(const XY& d, double offset) {
  const double ymax = *std::max_element(d.y.begin(), d.y.end());
  std::vector<std::vector<double>> starts;
  for (double gap : {std::log(0.003), std::log(0.02), std::log(0.08)})
    for (double ln_amp : {0.0, 5.0, 10.0}) starts.push_back({ymax + offset, ln_amp, gap});
  return starts;
}

// fit_log_model with the jamming parameter (index 2, phi_J = xmax + exp(theta)) free, or fixed
// at phi_fixed (> xmax) when phi_fixed is finite: then it is dropped from the fit and reported
// with zero error and a note.
LawFit fit_jam_model(const XY& d, const std::vector<std::vector<double>>& starts, bool weighted,
                     const std::function<double(const double*, double)>& model, double xmax,
                     double phi_fixed, const std::string& law) {
  if (!std::isfinite(phi_fixed))
    return fit_log_model(d, starts[0], weighted, model, 2, xmax, starts);
  if (!(phi_fixed > xmax))
    throw InputError("--phi-JIH = " + format_number(phi_fixed) + " is out of range for " + law +
                     "; allowed: above the densest data point, phi > " + format_number(xmax));
  const double th = std::log(phi_fixed - xmax);
  auto m2 = [&model, th](const double* q, double x) {
    const double qq[3] = {q[0], q[1], th};
    return model(qq, x);
  };
  std::vector<std::vector<double>> s2;
  for (const auto& s : starts) s2.push_back({s[0], s[1]});
  LawFit f = fit_log_model(d, s2[0], weighted, m2, 99, xmax, s2);
  f.value.push_back(phi_fixed);
  f.error.push_back(0.0);
  f.message += "; phi_J^IH fixed at " + format_number(phi_fixed);
  return f;
}

}  // namespace

bool jamming_point_fixed(const LawFit& law) {
  return law.message.find("phi_J^IH fixed at") != std::string::npos;
}

namespace {
double xmax_of(const XY& d) { return *std::max_element(d.x.begin(), d.x.end()); }

}  // namespace

std::vector<std::string> unconstrained_parameters(const LawFit& law, const std::vector<Point>& pts,
                                                  double phi_JH) {
  std::vector<std::string> out;
  double xmax = -std::numeric_limits<double>::infinity();
  for (const auto& p : pts) {
    if (law.name == "F1a_H" && !p.homogeneous) continue;
    if (law.name == "F1a_IH" && (p.homogeneous || (std::isfinite(phi_JH) && p.phi >= phi_JH)))
      continue;
    xmax = std::max(xmax, p.phi);
  }
  for (std::size_t k = 0; k < law.value.size() && k < law.names.size(); ++k) {
    const std::string& n = law.names[k];
    const double v = law.value[k], e = law.error[k];
    const std::string pe = n + " = " + format_number(v) + " +- " + format_number(e);
    if (!std::isfinite(v) || !std::isfinite(e)) {
      out.push_back(law.name + ": " + pe + " is not determined by the data");
    } else if (n.rfind("phi_J", 0) == 0 && e == 0 && jamming_point_fixed(law)) {
      continue;  // fixed by the user (collapse --phi-JIH), not fitted
    } else if (n.rfind("phi_J", 0) == 0 && e == 0) {
      // collapse files written before the fit reported this case as NaN
      out.push_back(law.name + ": " + pe + " lies on the densest data point (phi = " +
                    format_number(xmax) + "): the fit ran to its bound, the data do not place it");
    } else if (n.rfind("phi_J", 0) == 0) {
      const double dist = v - xmax;
      if (v > kPhiCloseMax)
        out.push_back(law.name + ": " + pe + " lies above close packing (" +
                      format_number(kPhiCloseMax) + ")");
      else if (e > std::max(dist, 1e-3))
        out.push_back(law.name + ": " + pe + " has an error larger than its distance " +
                      format_number(dist) +
                      " from the densest data point (phi = " + format_number(xmax) + ")");
    } else if (n.rfind("ln_", 0) == 0) {
      if (e > 1)
        out.push_back(law.name + ": " + pe + " (" + n.substr(3) +
                      " uncertain by more than a factor e)");
    } else if (e > std::abs(v)) {
      out.push_back(law.name + ": " + pe + " (relative error above 1)");
    }
  }
  return out;
}

double eval_master(const LawFit& law, double x) {
  const auto& v = law.value;
  if (law.name == "F1a_H" || law.name == "F1a_IH") {
    // mu/J = eta_0 (phi_J - phi)^-nu ; value = {ln eta_0, nu, phi_J}
    return std::exp(v[0]) * std::pow(v[2] - x, -v[1]);
  }
  if (law.name == "F1b") {
    const double e = law.get("e");
    const double d = std::pow(std::abs(v[2] - x), e);
    const double A1 = std::exp(v[1]);
    return std::exp(v[0]) * A1 * d / (1 + A1 * d);
  }
  if (law.name == "F3") {
    const double k = law.get("k");
    const double d = (v[2] - x) * (v[2] - x);
    const double D1 = std::exp(v[1]);
    return std::exp(v[0]) * std::pow(x, k) * D1 * d / (1 + D1 * d);
  }
  if (law.name == "F2") {
    const double lhi = std::log(law.get("J_hi")), llo = std::log(law.get("J_lo"));
    const double l = std::log(x);
    double f;
    if (l > lhi)
      f = v[0] + v[1] * (l - lhi);
    else if (l > llo)
      f = v[0] + v[2] * (l - lhi);
    else
      f = v[0] + v[2] * (llo - lhi) + v[3] * (l - llo);
    return std::exp(f);
  }
  throw InputError("unknown master curve " + law.name);
}

namespace {

double rel_error(double e, double v) { return std::abs(e / v); }

// F1a (spheres): homogeneous and inhomogeneous separately (the latter below phi_J^H)
void fit_f1a(const std::vector<Point>& pts, double phi_JH, bool weighted,
             std::vector<LawFit>& out) {
  for (int h = 1; h >= 0; --h) {
    XY d;
    for (const auto& p : pts) {
      if (p.homogeneous != (h == 1)) continue;
      if (!h && std::isfinite(phi_JH) && p.phi >= phi_JH) continue;
      d.x.push_back(p.phi);
      d.y.push_back(std::log(p.mu / p.J));
      d.sx.push_back(p.phi_err);
      d.sy.push_back(std::hypot(rel_error(p.mu_err, p.mu), rel_error(p.J_err, p.J)));
    }
    if (d.x.size() < 5) continue;
    const double xm = xmax_of(d);
    auto model = [xm](const double* q, double x) {
      return q[0] - q[1] * std::log(xm + std::exp(q[2]) - x);
    };
    std::vector<std::vector<double>> starts;
    for (double th : {std::log(0.003), std::log(0.02), std::log(0.08)}) {
      double m = 0;
      for (std::size_t i = 0; i < d.x.size(); ++i)
        m += d.y[i] + 2 * std::log(xm + std::exp(th) - d.x[i]);
      starts.push_back({m / static_cast<double>(d.x.size()), 2.0, th});
    }
    LawFit f = fit_log_model(d, starts[0], weighted, model, 2, xm, starts);
    f.name = h ? "F1a_H" : "F1a_IH";
    f.formula = "mu/J = eta_0 (phi_J - phi)^-nu";
    f.names = {"ln_eta_0", "nu", "phi_J"};
    out.push_back(f);
  }
}

LawFit fit_f1b(const std::vector<Point>& pts, const CollapseSpec& spec, bool weighted) {
  XY d;
  for (const auto& p : pts) {
    d.x.push_back(p.phi);
    d.y.push_back(std::log(p.J) - spec.f1b_s * std::log(p.theta));
    d.sx.push_back(p.phi_err);
    d.sy.push_back(
        std::hypot(rel_error(p.J_err, p.J), spec.f1b_s * rel_error(p.theta_err, p.theta)));
  }
  const double xm = xmax_of(d), e = spec.f1b_exponent;
  auto model = [xm, e](const double* q, double x) {
    const double dd = std::pow(xm + std::exp(q[2]) - x, e);
    const double A1 = std::exp(q[1]);
    return q[0] + std::log(A1 * dd / (1 + A1 * dd));
  };
  LawFit f = fit_jam_model(d, jam_model_starts(d, 0.5), weighted, model, xm, spec.phi_JIH, "F1b");
  f.name = "F1b";
  f.formula = "J/Theta_s^s = A0 - A0/(1 + A1 (phi_J^IH - phi)^e)";
  f.names = {"ln_A0", "ln_A1", "phi_J^IH"};
  f.fixed_names = {"e", "s"};
  f.fixed = {e, spec.f1b_s};
  return f;
}

// F2: continuous piecewise power law in J
LawFit fit_f2(const std::vector<Point>& pts, const CollapseSpec& spec, bool weighted) {
  XY d;
  for (const auto& p : pts) {
    d.x.push_back(p.J);
    d.y.push_back(spec.f2_p * std::log(p.mu) + spec.f2_q * std::log(p.theta));
    d.sx.push_back(p.J_err);
    d.sy.push_back(std::hypot(spec.f2_p * rel_error(p.mu_err, p.mu),
                              spec.f2_q * rel_error(p.theta_err, p.theta)));
  }
  const double lhi = std::log(spec.break_hi), llo = std::log(spec.break_lo);
  // A branch with fewer than kMinBranchPoints points has no slope of its own: it is tied
  // to its neighbour's (one power law across the break) instead of being left free, where
  // it would be set by one or two noisy points, or by none, and the closure would take its
  // roots from an unconstrained extrapolation.
  std::size_t n_br[3] = {0, 0, 0};
  for (double J : d.x) ++n_br[std::log(J) > lhi ? 0 : (std::log(J) > llo ? 1 : 2)];
  const bool tie_hi = n_br[0] < kMinBranchPoints, tie_lo = n_br[2] < kMinBranchPoints;
  // q: {ln F2(J_hi), alpha_2, [alpha_1], [alpha_3]}
  auto slopes = [tie_hi, tie_lo](const double* q, double& a1, double& a2, double& a3) {
    a2 = q[1];
    std::size_t k = 2;
    a1 = tie_hi ? a2 : q[k++];
    a3 = tie_lo ? a2 : q[k];
  };
  auto model = [lhi, llo, slopes](const double* q, double x) {
    double a1, a2, a3;
    slopes(q, a1, a2, a3);
    const double l = std::log(x);
    if (l > lhi) return q[0] + a1 * (l - lhi);
    if (l > llo) return q[0] + a2 * (l - lhi);
    return q[0] + a2 * (llo - lhi) + a3 * (l - llo);
  };
  double ymid = 0;
  for (double v : d.y) ymid += v / static_cast<double>(d.y.size());
  std::vector<double> start = {ymid, 0.8};
  if (!tie_hi) start.push_back(1.0);
  if (!tie_lo) start.push_back(0.6);
  LawFit f = fit_log_model(d, start, weighted, model, 99, 0.0);
  // back to {ln F2(J_hi), alpha_1, alpha_2, alpha_3}; a tied slope carries its partner's error
  {
    const auto v = f.value, e = f.error;
    std::size_t k = 2;
    const double a2 = v[1], e2 = e[1];
    const double a1 = tie_hi ? a2 : v[k], e1 = tie_hi ? e2 : e[k];
    if (!tie_hi) ++k;
    const double a3 = tie_lo ? a2 : v[k], e3 = tie_lo ? e2 : e[k];
    f.value = {v[0], a1, a2, a3};
    f.error = {e[0], e1, e2, e3};
    auto note = [&](const char* which, const char* side, std::size_t n) {
      f.message += std::string("; ") + which + " tied to alpha_2 (" + std::to_string(n) +
                   " points " + side + ")";
    };
    if (tie_hi) note("alpha_1", "above J_hi", n_br[0]);
    if (tie_lo) note("alpha_3", "below J_lo", n_br[2]);
  }
  f.name = "F2";
  f.formula = "mu^p Theta_s^q = F2(J) (continuous piecewise power law)";
  f.names = {"ln_F2(J_hi)", "alpha_1", "alpha_2", "alpha_3"};
  f.fixed_names = {"p", "q", "J_hi", "J_lo"};
  f.fixed = {spec.f2_p, spec.f2_q, spec.break_hi, spec.break_lo};
  return f;
}

LawFit fit_f3(const std::vector<Point>& pts, const CollapseSpec& spec, bool weighted) {
  XY d;
  for (const auto& p : pts) {
    d.x.push_back(p.phi);
    d.y.push_back(std::log(p.J) - spec.f3_r * std::log(p.mu) - std::log(p.theta));
    d.sx.push_back(p.phi_err);
    d.sy.push_back(std::hypot(
        rel_error(p.J_err, p.J),
        std::hypot(spec.f3_r * rel_error(p.mu_err, p.mu), rel_error(p.theta_err, p.theta))));
  }
  const double xm = xmax_of(d), k = spec.f3_phi_power;
  auto model = [xm, k](const double* q, double x) {
    const double dd = (xm + std::exp(q[2]) - x) * (xm + std::exp(q[2]) - x);
    const double D1 = std::exp(q[1]);
    return q[0] + k * std::log(x) + std::log(D1 * dd / (1 + D1 * dd));
  };
  LawFit f = fit_jam_model(d, jam_model_starts(d, 1.0), weighted, model, xm, spec.phi_JIH, "F3");
  f.name = "F3";
  f.formula = "J/(mu^r Theta_s) = D0 phi^k - D0 phi^k/(1 + D1 (phi_J^IH - phi)^2)";
  f.names = {"ln_D0", "ln_D1", "phi_J^IH"};
  f.fixed_names = {"r", "k"};
  f.fixed = {spec.f3_r, k};
  return f;
}

}  // namespace

std::vector<LawFit> fit_master_curves(const std::vector<Point>& pts, const CollapseSpec& spec,
                                      double phi_JH) {
  bool weighted = !pts.empty();
  for (const auto& p : pts)
    if (!(p.J_err > 0 && p.mu_err > 0 && p.theta_err > 0)) weighted = false;
  std::vector<LawFit> out;
  if (spec.system == System::spheres) fit_f1a(pts, phi_JH, weighted, out);
  out.push_back(fit_f1b(pts, spec, weighted));
  out.push_back(fit_f2(pts, spec, weighted));
  out.push_back(fit_f3(pts, spec, weighted));
  return out;
}

}  // namespace densus::analysis
