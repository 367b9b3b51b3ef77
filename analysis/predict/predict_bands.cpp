#include "predict/predict_bands.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

#include "core/error.hpp"
#include "core/text_io.hpp"
#include "laws/resampling.hpp"
#include "predict/closure_calibration.hpp"

namespace densus::analysis {

DataRange data_range(const std::vector<Point>& pts) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  DataRange d{inf, -inf, inf, -inf, inf, -inf, inf, -inf};
  for (const auto& p : pts) {
    d.J_lo = std::min(d.J_lo, p.J);
    d.J_hi = std::max(d.J_hi, p.J);
    d.mu_lo = std::min(d.mu_lo, p.mu);
    d.mu_hi = std::max(d.mu_hi, p.mu);
    d.theta_lo = std::min(d.theta_lo, p.theta);
    d.theta_hi = std::max(d.theta_hi, p.theta);
    d.phi_lo = std::min(d.phi_lo, p.phi);
    d.phi_hi = std::max(d.phi_hi, p.phi);
  }
  return d;
}

std::vector<std::string> physical_violations(const PredictResult& r, const DataRange& d,
                                             double phi_jam, double measured_P) {
  std::vector<std::string> out;
  // J and mu vanish at the stagnation planes (sigma_xy = 0 there by symmetry), so fine bins
  // legitimately go below the data: only their upper ends are checked; Theta_s both ways
  auto check = [&](const char* name, const std::vector<double>& v, double lo, double hi) {
    if (v.empty() || !(hi >= lo)) return;
    const auto [mn, mx] = std::minmax_element(v.begin(), v.end());
    if ((lo > 0 && *mn < lo / kRangeSlack) || *mx > hi * kRangeSlack)
      out.push_back(std::string(name) + " of the prediction spans [" + format_number(*mn) + ", " +
                    format_number(*mx) + "], outside the range the relations were fitted on [" +
                    format_number(lo) + ", " + format_number(hi) + "] by more than a factor " +
                    format_number(kRangeSlack));
  };
  check("J", r.J, 0.0, d.J_hi);
  check("mu", r.mu, 0.0, d.mu_hi);
  check("Theta_s", r.theta, d.theta_lo, d.theta_hi);
  if (!r.phi.empty()) {
    const double pm = *std::max_element(r.phi.begin(), r.phi.end());
    if (pm >= phi_jam - 1e-6)
      out.push_back("phi of the prediction reaches " + format_number(pm) +
                    ", the jamming point of the closure (" + format_number(phi_jam) + ")");
  }
  if (measured_P > 0 && std::isfinite(measured_P) &&
      (r.P > kPressureFactor * measured_P || r.P < measured_P / kPressureFactor))
    out.push_back("P = " + format_number(r.P) +
                  " differs from the measured P = " + format_number(measured_P) +
                  " by more than a factor " + format_number(kPressureFactor));
  return out;
}

CollapseSpec spec_of_laws(const std::vector<LawFit>& laws, System system) {
  CollapseSpec s = paper_spec(system);
  for (const auto& l : laws) {
    if (l.name == "F1b") {
      s.f1b_exponent = l.get("e");
      s.f1b_s = l.get("s");
      if (l.error.size() > 2 && l.error[2] == 0 && jamming_point_fixed(l))
        s.phi_JIH = l.value[2];  // fixed in collapse
    } else if (l.name == "F2") {
      s.f2_p = l.get("p");
      s.f2_q = l.get("q");
      s.break_hi = l.get("J_hi");
      s.break_lo = l.get("J_lo");
    } else if (l.name == "F3") {
      s.f3_r = l.get("r");
      s.f3_phi_power = l.get("k");
    }
  }
  return s;
}

namespace {
double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto k = static_cast<std::size_t>(pos);
  const double t = pos - static_cast<double>(k);
  return k + 1 < v.size() ? v[k] * (1 - t) + v[k + 1] * t : v[k];
}
// The profiles of the replicas or draws that solved, bin by bin, and the 16/84 % quantiles.
struct BandSamples {
  explicit BandSamples(std::size_t bins) : phi(bins), J(bins), mu(bins), th(bins), u(bins) {}
  std::vector<std::vector<double>> phi, J, mu, th, u;
  std::vector<double> P, tau_bottom, tau_top;  // the wall stresses: walls only
  void add(const PredictResult& r) {
    for (std::size_t l = 0; l < phi.size(); ++l) {
      phi[l].push_back(r.phi[l]);
      J[l].push_back(r.J[l]);
      mu[l].push_back(r.mu[l]);
      th[l].push_back(r.theta[l]);
      if (!r.u.empty()) u[l].push_back(r.u[l]);
    }
    P.push_back(r.P);
    if (!r.u.empty()) {
      tau_bottom.push_back(r.wall_stress_bottom);
      tau_top.push_back(r.wall_stress_top);
    }
  }
};

// The walls' quantities (u, the wall stresses) where the samples have them.
void summarise_walls(PredictBands& b, const BandSamples& s) {
  if (s.tau_bottom.size() < 2) return;
  for (const auto& ul : s.u) {
    b.u_lo.push_back(quantile(ul, 0.16));
    b.u_hi.push_back(quantile(ul, 0.84));
  }
  b.tau_bottom_lo = quantile(s.tau_bottom, 0.16);
  b.tau_bottom_hi = quantile(s.tau_bottom, 0.84);
  b.tau_top_lo = quantile(s.tau_top, 0.16);
  b.tau_top_hi = quantile(s.tau_top, 0.84);
}

void summarise(PredictBands& b, const BandSamples& s, std::size_t fit_fail, std::size_t solve_fail,
               const std::string& last) {
  const std::size_t n = s.phi.size();
  b.n_ok = s.P.size();
  if (fit_fail + solve_fail > 0)
    b.note = std::to_string(fit_fail) + " failed to fit, " + std::to_string(solve_fail) +
             " to solve (last: " + last.substr(0, 160) + ")";
  if (b.n_ok < 2) return;
  for (std::size_t l = 0; l < n; ++l) {
    b.phi_lo.push_back(quantile(s.phi[l], 0.16));
    b.phi_hi.push_back(quantile(s.phi[l], 0.84));
    b.J_lo.push_back(quantile(s.J[l], 0.16));
    b.J_hi.push_back(quantile(s.J[l], 0.84));
    b.mu_lo.push_back(quantile(s.mu[l], 0.16));
    b.mu_hi.push_back(quantile(s.mu[l], 0.84));
    b.theta_lo.push_back(quantile(s.th[l], 0.16));
    b.theta_hi.push_back(quantile(s.th[l], 0.84));
  }
  b.P_lo = quantile(s.P, 0.16);
  b.P_hi = quantile(s.P, 0.84);
  summarise_walls(b, s);
}
}  // namespace

PredictBands prediction_bands(const std::vector<Point>& pts, const std::vector<LawFit>& laws,
                              System system, ClosureMode mode, double phi_JH, double blend_width,
                              const PredictInput& in, const PredictResult& central,
                              std::size_t n_replicas, bool calibrate, unsigned seed) {
  PredictBands b;
  b.n_requested = n_replicas;
  if (n_replicas == 0) return b;
  const CollapseSpec spec = spec_of_laws(laws, system);
  std::mt19937 gen(seed);
  const std::size_t n = central.phi.size();
  BandSamples samples(n);
  std::size_t fit_fail = 0, solve_fail = 0;
  std::string last;
  PredictInput rin = in;
  rin.phi_start = central.phi;
  rin.P_start = central.P;
  rin.c_start = central.c;
  for (std::size_t k = 0; k < n_replicas; ++k) {
    const auto sample = resample_within_sets(pts, gen);
    std::vector<LawFit> rl;
    try {
      rl = fit_master_curves(sample, spec, phi_JH);
    } catch (const InputError& e) {
      ++fit_fail;
      last = e.what();
      continue;
    }
    try {
      bool largest = false;
      if (calibrate) {
        const auto cal = calibrate_closure(rl, sample, system, mode, phi_JH, blend_width);
        rl = cal.laws;
        largest = cal.largest_root;
      }
      Closure cl(rl, system, mode, phi_JH, blend_width);
      if (calibrate)
        cl.set_largest_root(largest);
      else
        choose_root_rule(cl, sample);
      cl.restrict_to_data(data_range(sample).phi_lo, in.phi_bar);
      samples.add(predict_profiles(rin, cl));
    } catch (const InputError& e) {
      ++solve_fail;
      last = e.what();
    }
  }
  summarise(b, samples, fit_fail, solve_fail, last);
  return b;
}

ClosureScatter closure_scatter(const Closure& cl, const std::vector<Point>& pts) {
  ClosureScatter s;
  std::vector<int> sets;
  std::vector<std::array<double, 3>> res;
  for (const auto& p : pts) {
    double J, mu, th;
    if (p.homogeneous || !(p.J > 0 && p.mu > 0 && p.theta > 0) || !cl.eval(p.phi, J, mu, th))
      continue;
    sets.push_back(p.set);
    res.push_back({std::log(J / p.J), std::log(mu / p.mu), std::log(th / p.theta)});
  }
  s.n_points = res.size();
  std::vector<int> ids = sets;
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  s.n_sets = ids.size();
  if (s.n_points < 2) return s;
  for (int q = 0; q < 3; ++q) {
    double sb = 0, sw = 0;
    for (int id : ids) {
      double m = 0;
      std::size_t n = 0;
      for (std::size_t i = 0; i < res.size(); ++i)
        if (sets[i] == id) m += res[i][static_cast<std::size_t>(q)], ++n;
      m /= static_cast<double>(n);
      sb += m * m;
      for (std::size_t i = 0; i < res.size(); ++i)
        if (sets[i] == id) sw += std::pow(res[i][static_cast<std::size_t>(q)] - m, 2);
    }
    // one degree of freedom each for the calibration's overall level and each run's mean
    const double nb = static_cast<double>(std::max<std::size_t>(s.n_sets, 2) - 1);
    const double nw = static_cast<double>(std::max(s.n_points, s.n_sets + 1) - s.n_sets);
    s.between[q] = std::sqrt(sb / nb);
    s.within[q] = std::sqrt(sw / nw);
  }
  return s;
}

namespace {
// The band [lo, hi] about the central value c widened by s in quadrature on either side (in the
// coordinates the caller chose: phi, or ln of J, mu, Theta_s).
void widen(double c, double& lo, double& hi, double s) {
  const double dl = std::max(c - lo, 0.0), dh = std::max(hi - c, 0.0);
  lo = c - std::hypot(dl, s);
  hi = c + std::hypot(dh, s);
}
void widen_log(double c, double& lo, double& hi, double s) {
  if (!(c > 0 && lo > 0 && hi > 0)) return;
  double l = std::log(lo), h = std::log(hi);
  widen(std::log(c), l, h, s);
  lo = std::exp(l);
  hi = std::exp(h);
}
}  // namespace

PredictBands prediction_bands_cov(const CalibrationResult& cal, const std::vector<Point>& pts,
                                  System system, ClosureMode mode, double phi_JH,
                                  double blend_width, const PredictInput& in,
                                  const PredictResult& central, std::size_t n_draws, unsigned seed,
                                  const ClosureScatter* scatter) {
  PredictBands b;
  b.method = "draws from the calibrated closure's parameter covariance";
  b.n_requested = n_draws;
  const std::size_t np = cal.coords.size();
  if (n_draws == 0) return b;
  if (np == 0 || cal.cov.size() != np * np) {
    b.note = "no covariance (the closure was not calibrated)";
    return b;
  }
  Eigen::MatrixXd C(np, np);
  for (std::size_t i = 0; i < np; ++i)
    for (std::size_t j = 0; j < np; ++j) C(i, j) = cal.cov[i * np + j];
  Eigen::LDLT<Eigen::MatrixXd> ldlt(C);  // semi-definite covariances (degenerate directions)
  if (ldlt.info() != Eigen::Success) {
    b.note = "the calibration covariance could not be factorised";
    return b;
  }
  // C = P^T L D L^T P: a draw is q + P^T L sqrt(D) z
  const Eigen::VectorXd d = ldlt.vectorD().cwiseMax(0.0).cwiseSqrt();
  const Eigen::MatrixXd L = ldlt.matrixL();
  std::mt19937 gen(seed);
  std::normal_distribution<double> nd;
  const std::size_t n = central.phi.size();
  BandSamples samples(n);
  std::size_t solve_fail = 0;
  std::string last;
  PredictInput rin = in;
  rin.phi_start = central.phi;
  rin.P_start = central.P;
  rin.c_start = central.c;
  for (std::size_t k = 0; k < n_draws; ++k) {
    Eigen::VectorXd z(np);
    for (std::size_t i = 0; i < np; ++i) z(static_cast<Eigen::Index>(i)) = nd(gen);
    const Eigen::VectorXd dq = ldlt.transpositionsP().transpose() * (L * d.cwiseProduct(z));
    std::vector<double> q = cal.q;
    for (std::size_t i = 0; i < np; ++i) q[i] += dq(static_cast<Eigen::Index>(i));
    double off[3] = {0, 0, 0};
    if (scatter)
      for (int i = 0; i < 3; ++i) off[i] = scatter->between[i] * nd(gen);
    try {
      Closure cl(laws_at(cal, q), system, mode, phi_JH, blend_width);
      cl.set_largest_root(cal.largest_root);
      cl.set_offsets(off[0], off[1], off[2]);
      cl.restrict_to_data(data_range(pts).phi_lo, in.phi_bar);
      samples.add(predict_profiles(rin, cl));
    } catch (const InputError& e) {
      ++solve_fail;
      last = e.what();
    }
  }
  summarise(b, samples, 0, solve_fail, last);
  if (!b.note.empty()) b.note = "covariance draws: " + b.note;
  if (scatter && b.n_ok >= 2) {
    b.with_scatter = true;
    b.scatter = *scatter;
    b.method += " and the closure's scatter about its IH points";
    Closure c0(cal.laws, system, mode, phi_JH, blend_width);
    c0.set_largest_root(cal.largest_root);
    c0.restrict_to_data(data_range(pts).phi_lo, in.phi_bar);
    for (std::size_t l = 0; l < n; ++l) {
      widen_log(central.J[l], b.J_lo[l], b.J_hi[l], scatter->within[0]);
      widen_log(central.mu[l], b.mu_lo[l], b.mu_hi[l], scatter->within[1]);
      widen_log(central.theta[l], b.theta_lo[l], b.theta_hi[l], scatter->within[2]);
      // phi: a bin whose ln J lies off the curve by e sits off it in phi by e/|dlnJ/dphi|
      const double ph = central.phi[l];
      const double h = 1e-4 * (c0.phi_max() - c0.phi_min());
      const double a = std::max(c0.phi_min(), ph - h), z = std::min(c0.phi_max() - 1e-9, ph + h);
      double Ja, Jz, mm, tt;
      if (z > a && c0.eval(a, Ja, mm, tt) && c0.eval(z, Jz, mm, tt) && Ja > 0 && Jz > 0) {
        const double slope = std::abs(std::log(Jz / Ja) / (z - a));
        if (slope > 0) widen(ph, b.phi_lo[l], b.phi_hi[l], scatter->within[0] / slope);
      }
    }
  }
  return b;
}

}  // namespace densus::analysis
