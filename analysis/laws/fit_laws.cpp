#include "laws/fit_laws.hpp"

#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace densus::analysis {

double LawFit::get(const std::string& n) const {
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k] == n) return value[k];
  for (std::size_t k = 0; k < fixed_names.size(); ++k)
    if (fixed_names[k] == n) return fixed[k];
  throw InputError("fit '" + name + "' has no parameter " + n);
}

namespace {

bool weighted_ok(const std::vector<double>& sx, const std::vector<double>& sy, std::size_t n) {
  return sx.size() == n && sy.size() == n;
}

// Linear least squares of y = c + d t for fixed t_i (start values for the exponent grid).
double linear_fit(const std::vector<double>& t, const std::vector<double>& y, double& c,
                  double& d) {
  const double n = static_cast<double>(t.size());
  double st = 0, sy = 0, stt = 0, sty = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    st += t[i];
    sy += y[i];
    stt += t[i] * t[i];
    sty += t[i] * y[i];
  }
  const double den = n * stt - st * st;
  d = den != 0 ? (n * sty - st * sy) / den : 0;
  c = (sy - d * st) / n;
  double ss = 0;
  for (std::size_t i = 0; i < t.size(); ++i) ss += (y[i] - c - d * t[i]) * (y[i] - c - d * t[i]);
  return ss;
}

}  // namespace

LawFit fit_offset_power(const std::vector<double>& x, const std::vector<double>& y,
                        const std::vector<double>& sx, const std::vector<double>& sy, double sign) {
  const std::size_t n = x.size();
  if (y.size() != n) throw InputError("fit: x and y of different lengths");
  if (n < 4)
    throw InputError("fit y = c + d x^e needs at least 4 points, got " + std::to_string(n));
  for (double v : x)
    if (!(v > 0)) throw InputError("fit y = c + d x^e needs x > 0");
  const bool w = weighted_ok(sx, sy, n);
  // start: best linear fit over a grid of exponents
  double best = std::numeric_limits<double>::infinity(), c0 = 0, d0 = 0, e0 = 0.5;
  for (double e = 0.05; e <= 2.0001; e += 0.05) {
    std::vector<double> t(n);
    for (std::size_t i = 0; i < n; ++i) t[i] = std::pow(x[i], e);
    double c, d;
    const double ss = linear_fit(t, y, c, d);
    if (ss < best) {
      best = ss;
      c0 = c;
      d0 = d;
      e0 = e;
    }
  }
  LmProblem prob;
  prob.n_residuals = n;
  prob.start = {c0, d0, e0};
  prob.residuals = [&](const double* p, double* r) {
    for (std::size_t i = 0; i < n; ++i) {
      const double xe = std::pow(x[i], p[2]);
      const double f = p[0] + p[1] * xe;
      double s = 1;
      if (w) {
        const double df = p[1] * p[2] * xe / x[i];
        s = std::sqrt(sy[i] * sy[i] + df * df * sx[i] * sx[i]);
      }
      r[i] = (y[i] - f) / s;
    }
  };
  const auto res = levmar(prob, !w);
  LawFit out;
  out.value = {res.p[0], sign * res.p[1], res.p[2]};
  out.error = res.err;
  out.chi2 = res.chi2;
  out.chi2_red = res.chi2_red;
  out.dof = res.dof;
  out.n_points = n;
  out.weighted = w;
  out.converged = res.converged;
  out.message = res.message;
  return out;
}

LawFit fit_power(const std::vector<double>& x, const std::vector<double>& y,
                 const std::vector<double>& sx, const std::vector<double>& sy) {
  const std::size_t n = x.size();
  if (n < 3) throw InputError("fit y = G x^g needs at least 3 points, got " + std::to_string(n));
  for (std::size_t i = 0; i < n; ++i)
    if (!(x[i] > 0 && y[i] > 0)) throw InputError("fit y = G x^g needs x > 0 and y > 0");
  const bool w = weighted_ok(sx, sy, n);
  std::vector<double> lx(n), ly(n);
  for (std::size_t i = 0; i < n; ++i) {
    lx[i] = std::log(x[i]);
    ly[i] = std::log(y[i]);
  }
  double c0, d0;
  linear_fit(lx, ly, c0, d0);
  LmProblem prob;
  prob.n_residuals = n;
  prob.start = {c0, d0};
  prob.residuals = [&](const double* p, double* r) {
    for (std::size_t i = 0; i < n; ++i) {
      double s = 1;
      if (w) s = std::hypot(sy[i] / y[i], p[1] * sx[i] / x[i]);  // errors of the logs
      r[i] = (ly[i] - p[0] - p[1] * lx[i]) / s;
    }
  };
  const auto res = levmar(prob, !w);
  LawFit out;
  const double G = std::exp(res.p[0]);
  out.value = {G, res.p[1]};
  out.error = {G * res.err[0], res.err[1]};
  out.chi2 = res.chi2;
  out.chi2_red = res.chi2_red;
  out.dof = res.dof;
  out.n_points = n;
  out.weighted = w;
  out.converged = res.converged;
  out.message = res.message;
  return out;
}

std::vector<LawFit> fit_homogeneous_laws(const std::vector<Point>& pts, bool weighted) {
  if (pts.size() < 4)
    throw InputError("fit: need at least 4 homogeneous state points, got " +
                     std::to_string(pts.size()));
  std::vector<double> J, mu, phi, th, sJ, smu, sphi, sth;
  for (const auto& p : pts) {
    J.push_back(p.J);
    mu.push_back(p.mu);
    phi.push_back(p.phi);
    th.push_back(p.theta);
    sJ.push_back(p.J_err);
    smu.push_back(p.mu_err);
    sphi.push_back(p.phi_err);
    sth.push_back(p.theta_err);
  }
  const std::vector<double> none;
  auto W = [&](const std::vector<double>& v) -> const std::vector<double>& {
    return weighted ? v : none;
  };
  std::vector<LawFit> out;
  LawFit f = fit_offset_power(J, mu, W(sJ), W(smu), 1.0);
  f.name = "mu_J";
  f.formula = "mu = mu_J + A J^alpha";
  f.names = {"mu_J", "A", "alpha"};
  out.push_back(f);
  f = fit_offset_power(J, phi, W(sJ), W(sphi), -1.0);
  f.name = "phi_J";
  f.formula = "phi = phi_J^H - B J^beta";
  f.names = {"phi_J^H", "B", "beta"};
  out.push_back(f);
  f = fit_power(J, th, W(sJ), W(sth));
  f.name = "theta_J";
  f.formula = "Theta_s = G J^gamma";
  f.names = {"G", "gamma"};
  out.push_back(f);
  f = fit_offset_power(th, phi, W(sth), W(sphi), -1.0);
  f.name = "phi_Theta";
  f.formula = "phi = phi_J^H - D Theta_s^delta";
  f.names = {"phi_J^H", "D", "delta"};
  out.push_back(f);
  return out;
}

double eval_law(const LawFit& f, double x) {
  if (f.name == "theta_J") return f.value[0] * std::pow(x, f.value[1]);
  if (f.name == "mu_J") return f.value[0] + f.value[1] * std::pow(x, f.value[2]);
  return f.value[0] - f.value[1] * std::pow(x, f.value[2]);
}

}  // namespace densus::analysis
