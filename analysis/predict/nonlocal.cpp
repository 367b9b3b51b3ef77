#include "predict/nonlocal.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"

namespace densus::analysis {

std::vector<double> nonlocal_kernel(std::size_t n, double dy, double xi) {
  require(xi >= 0, "cooperativity length xi", xi, ">= 0");
  require(dy > 0, "bin width", dy, "> 0");
  if (n == 0) throw InputError("nonlocal closure: no bins");
  // the circulant operator's eigenvalues 1 + (xi/dy)^2 (2 - 2 cos(2 pi k/n)); G's first row is
  // their inverse transformed back (n^2 work, once per grid: the solver applies it many times)
  const double c = (xi / dy) * (xi / dy), w = 2 * std::numbers::pi / static_cast<double>(n);
  std::vector<double> lam_inv(n), g(n, 0.0);
  for (std::size_t k = 0; k < n; ++k)
    lam_inv[k] = 1 / (1 + c * (2 - 2 * std::cos(w * static_cast<double>(k))));
  for (std::size_t m = 0; m < n; ++m) {
    for (std::size_t k = 0; k < n; ++k)
      g[m] += std::cos(w * static_cast<double>((k * m) % n)) * lam_inv[k];
    g[m] /= static_cast<double>(n);
  }
  return g;
}

std::vector<double> nonlocal_apply(const std::vector<double>& kernel,
                                   const std::vector<double>& f) {
  const std::size_t n = f.size();
  if (kernel.size() != n) throw InputError("nonlocal closure: kernel and profile sizes differ");
  std::vector<double> out(n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) out[i] += kernel[(i + n - j) % n] * f[j];
  return out;
}

bool nonlocal_states(const std::vector<double>& kernel, double s, double r, std::vector<double>& J,
                     std::vector<double>& mu, std::vector<double>& theta) {
  for (double t : theta)
    if (!(t > 0)) return false;
  const std::vector<double> nl = nonlocal_apply(kernel, theta);
  for (std::size_t l = 0; l < theta.size(); ++l) {
    const double dt = std::log(nl[l] / theta[l]);
    J[l] *= std::exp(s * dt);
    mu[l] *= std::exp((s - 1) / r * dt);
    theta[l] = nl[l];
  }
  return true;
}

namespace {
// summed squared ln residual of one run at xi, and its number of bins
double run_ss(const XiRun& run, double xi, std::size_t& n_used) {
  const std::vector<double> th =
      nonlocal_apply(nonlocal_kernel(run.theta_local.size(), run.dy, xi), run.theta_local);
  double ss = 0;
  n_used = 0;
  // the same bins at every xi: where the local closure has a Theta_s of its own (a jammed bin,
  // theta_local = 0, is a source of no agitation in G but has no local value to compare)
  for (std::size_t l = 0; l < th.size(); ++l) {
    if (!(run.theta_local[l] > 0 && th[l] > 0 && run.theta_measured[l] > 0)) continue;
    const double d = std::log(th[l] / run.theta_measured[l]);
    ss += d * d;
    ++n_used;
  }
  return ss;
}

struct Scan {
  double xi = 0, ss_min = 0;
};

// minimum of ss(xi) on [0, xi_max]: a grid (ss need not be unimodal), then golden-section
// refinement of the bracket around the best grid point
template <class F>
Scan minimise(F ss, double xi_max) {
  const int grid = 200;
  const double h = xi_max / grid;
  int best = 0;
  double sbest = ss(0.0);
  for (int k = 1; k <= grid; ++k) {
    const double v = ss(k * h);
    if (v < sbest) sbest = v, best = k;
  }
  double a = std::max(0, best - 1) * h, b = std::min(grid, best + 1) * h;
  const double gr = (std::sqrt(5.0) - 1) / 2;
  for (int it = 0; it < 60; ++it) {
    const double c = b - gr * (b - a), d = a + gr * (b - a);
    if (ss(c) < ss(d))
      b = d;
    else
      a = c;
  }
  Scan out;
  out.xi = 0.5 * (a + b);
  out.ss_min = ss(out.xi);
  if (sbest < out.ss_min) out.xi = best * h, out.ss_min = sbest;
  return out;
}
}  // namespace

XiFit fit_cooperativity_length(const std::vector<XiRun>& runs, double xi_max) {
  require(xi_max > 0, "largest xi of the fit", xi_max, "> 0");
  if (runs.empty()) throw InputError("fit of xi: no training runs");
  for (const auto& r : runs)
    if (r.theta_local.size() != r.theta_measured.size() || r.theta_local.size() < 4)
      throw InputError("fit of xi: each run needs >= 4 bins of local and measured Theta_s");
  std::size_t n_all = 0;
  auto total = [&](double xi) {
    double s = 0;
    n_all = 0;
    for (const auto& r : runs) {
      std::size_t n = 0;
      s += run_ss(r, xi, n);
      n_all += n;
    }
    return s;
  };
  XiFit fit;
  const Scan sc = minimise(total, xi_max);
  fit.xi = sc.xi;
  const double ss_min = total(fit.xi);
  fit.bins = n_all;
  if (n_all < 2) throw InputError("fit of xi: fewer than 2 bins with positive Theta_s");
  fit.rms = std::sqrt(ss_min / static_cast<double>(n_all));
  fit.rms_local = std::sqrt(total(0.0) / static_cast<double>(n_all));
  // one residual variance above the minimum, scanned outwards on both sides
  const double target = ss_min * (1 + 1.0 / static_cast<double>(n_all - 1));
  const double step = xi_max / 2000;
  double lo = fit.xi, hi = fit.xi;
  while (lo > 0 && total(lo) < target) lo = std::max(0.0, lo - step);
  while (hi < xi_max && total(hi) < target) hi = std::min(xi_max, hi + step);
  fit.error = 0.5 * (hi - lo);
  for (const auto& r : runs) {
    std::size_t n = 0;
    fit.per_run.push_back(minimise([&](double xi) { return run_ss(r, xi, n); }, xi_max).xi);
  }
  if (runs.size() > 1) {
    double m = 0, v = 0;
    for (double x : fit.per_run) m += x / static_cast<double>(runs.size());
    for (double x : fit.per_run) v += (x - m) * (x - m) / static_cast<double>(runs.size() - 1);
    fit.error = std::max(fit.error, std::sqrt(v / static_cast<double>(runs.size())));
  }
  return fit;
}

XiRun xi_training_run(const Closure& cl, const ProfileResult& r, bool overlap) {
  const auto& phi = overlap ? r.phi_overlap.value : r.phi.value;
  XiRun run;
  run.dy = r.geometry.ly / static_cast<double>(phi.size());
  // a bin at or above the closure's jamming point has no local agitation of its own (its
  // Theta_s comes from its neighbours alone); one below the range is taken at its lower end
  const double span = cl.phi_max() - cl.phi_min();
  const double lo = cl.phi_min() + 1e-6 * span;
  for (std::size_t l = 0; l < phi.size(); ++l) {
    double J, mu, th;
    const bool jammed = !(phi[l] < cl.phi_max());
    const bool ok = !jammed && cl.eval(std::max(phi[l], lo), J, mu, th) && th >= 0;
    run.theta_local.push_back(ok ? th : 0.0);
    run.theta_measured.push_back(l < r.theta.value.size() ? r.theta.value[l] : std::nan(""));
  }
  return run;
}

}  // namespace densus::analysis
