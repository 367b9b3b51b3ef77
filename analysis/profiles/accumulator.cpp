#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <string>

#include "core/error.hpp"
#include "core/text_io.hpp"
#include "profiles/profiles.hpp"

namespace densus::analysis {

namespace {
// the layouts of profile::frame_sums()
using profile::kBinColumns, profile::kN, profile::kPhi, profile::kPhiOv, profile::kUx, profile::kDu,
    profile::kSig;
constexpr std::size_t kBinDim = kBinColumns;
constexpr std::size_t bPhi = profile::kBoxPhi, bDu = profile::kBoxDu, bSig = profile::kBoxSig,
                      bDim = profile::kBoxColumns;
constexpr std::size_t kDiag[3] = {0, 4, 8};

}  // namespace

std::size_t bins_for_width(double bin_width, double ly) {
  require(std::isfinite(bin_width) && bin_width > 0 && bin_width <= ly, "bin_width", bin_width,
          "0 < bin_width <= Ly = " + format_number(ly));
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(ly / bin_width)));
}

ProfileAccumulator::ProfileAccumulator(const SlabGeometry& g, double delta)
    : g_(g), delta_(delta), box_(bDim), interior_sigma_(9) {
  require(g.nbins >= 1, "nbins", static_cast<double>(g.nbins), ">= 1");
  require(std::isfinite(delta) && delta > 0 && 2 * delta < g.ly, "delta", delta,
          "0 < delta < Ly/2");
  bins_.assign(g.nbins, BlockingAccumulator(kBinDim));
}

void ProfileAccumulator::add(const ParticleData& p, const std::vector<PairForce>* pairs) {
  const std::size_t n = p.y.size(), nb = g_.nbins;
  if (p.ux.size() != n || p.uy.size() != n || p.uz.size() != n || p.volume.size() != n ||
      p.stress.size() != 9 * n)
    throw InputError("ProfileAccumulator::add: per-particle arrays of different lengths");
  profile::frame_sums(p, g_, delta_, sums_);
  if (pairs) {
    const auto ls = line_split_stress(*pairs, g_);
    for (std::size_t b = 0; b < nb; ++b)
      for (std::size_t q = 0; q < 9; ++q) sums_.bins[b * kBinDim + kSig + q] = ls[b * 9 + q];
  }
  add_sums(sums_.bins.data(), sums_.box.data(), sums_.alone, n);
}

void ProfileAccumulator::add_sums(const double* bins, const double* box, std::size_t alone,
                                  std::size_t records) {
  alone_ += alone;
  records_ += records;
  for (std::size_t b = 0; b < g_.nbins; ++b) bins_[b].push(bins + b * kBinDim);
  box_.push(box);
  if (!interior_.empty()) {
    double s[9] = {};
    for (const std::size_t b : interior_)
      for (std::size_t q = 0; q < 9; ++q) s[q] += bins[b * kBinDim + kSig + q];
    for (double& x : s) x /= static_cast<double>(interior_.size());
    interior_sigma_.push(s);
  }
}

void ProfileAccumulator::use_interior_pressure(const std::vector<int>& wall_region) {
  if (frames() > 0)
    throw InputError("ProfileAccumulator::use_interior_pressure: frames were added already");
  if (wall_region.size() != g_.nbins)
    throw InputError("ProfileAccumulator::use_interior_pressure: one region per bin needed");
  interior_.clear();
  for (std::size_t b = 0; b < wall_region.size(); ++b)
    if (wall_region[b] == 0) interior_.push_back(b);
}

namespace {

// The block error of f(means) with gradient g; a level without a plateau marks the result.
double error_of(const BlockingAccumulator& acc, const std::vector<double>& g, ProfileResult& r) {
  const auto e = acc.error(g);
  if (!e.plateau) r.plateau_all = false;
  return e.error;
}

// The gradient of a bin quantity: (index, derivative) pairs, the rest 0.
std::vector<double> grad(std::initializer_list<std::pair<std::size_t, double>> l) {
  std::vector<double> g(kBinDim, 0.0);
  for (auto [i, v] : l) g[i] += v;
  return g;
}

std::vector<double> box_unit(std::size_t i) {
  std::vector<double> g(bDim, 0.0);
  g[i] = 1;
  return g;
}

// The whole box: phi, du, the stress and P, mu, Theta_s, J from them.
void box_summary(const BlockingAccumulator& box, double eta, double a, double gammadot_imposed,
                 ProfileResult& r) {
  const auto m = box.means();
  ProfileSummary& s = r.box;
  s.phi = m[bPhi];
  s.phi_err = error_of(box, box_unit(bPhi), r);
  s.du = m[bDu];
  s.du_err = error_of(box, box_unit(bDu), r);
  for (std::size_t q = 0; q < 9; ++q) {
    s.sigma[q] = m[bSig + q];
    s.sigma_err[q] = error_of(box, box_unit(bSig + q), r);
  }
  s.P = -(s.sigma[0] + s.sigma[4] + s.sigma[8]) / 3;
  std::vector<double> gp(bDim, 0.0), gm(bDim, 0.0), gt(bDim, 0.0);
  for (auto d : kDiag) {
    gp[bSig + d] = -1.0 / 3;
    gm[bSig + d] = s.sigma[1] / (3 * s.P * s.P);
    gt[bSig + d] = eta * s.du / (a * 3 * s.P * s.P);
  }
  gm[bSig + 1] = 1 / s.P;
  gt[bDu] = eta / (a * s.P);
  s.P_err = error_of(box, gp, r);
  s.mu = s.sigma[1] / s.P;
  s.mu_err = error_of(box, gm, r);
  s.theta = eta * s.du / (a * s.P);
  s.theta_err = error_of(box, gt, r);
  s.gammadot = gammadot_imposed;
  s.J = eta * std::abs(gammadot_imposed) / s.P;
  s.J_err = std::abs(s.J) * s.P_err / std::abs(s.P);
}

// The uniform pressure is P_u +- dP_u: the box's, or the gap interior's with walls.
struct UniformPressure {
  double P, err;
};

// Bin b's P, mu and Theta_s: with the bin's own pressure (local), or the uniform one.
void bin_stress_ratios(const BlockingAccumulator& acc, const std::vector<double>& m, std::size_t b,
                       double pl, double eta, double a, PressureMode mode, UniformPressure pu,
                       ProfileResult& r) {
  const double sxy = m[kSig + 1];
  if (mode == PressureMode::local) {
    r.P.value[b] = pl;
    r.P.error[b] = r.P_local.error[b];
    const double g3 = sxy / (3 * pl * pl);
    r.mu.value[b] = sxy / pl;
    r.mu.error[b] =
        error_of(acc, grad({{kSig + 1, 1 / pl}, {kSig, g3}, {kSig + 4, g3}, {kSig + 8, g3}}), r);
    if (m[kN] > 0) {
      const double du = m[kDu] / m[kN];
      const double c = eta / (a * pl);
      const double t3 = eta * du / (a * 3 * pl * pl);
      r.theta.value[b] = c * du;
      r.theta.error[b] = error_of(acc,
                                  grad({{kDu, c / m[kN]},
                                        {kN, -c * du / m[kN]},
                                        {kSig, t3},
                                        {kSig + 4, t3},
                                        {kSig + 8, t3}}),
                                  r);
    }
  } else {
    const double P = pu.P, dP = pu.err;
    r.P.value[b] = P;
    r.P.error[b] = dP;
    r.mu.value[b] = sxy / P;
    r.mu.error[b] = std::hypot(r.sigma_err[b * 9 + 1] / P, sxy * dP / (P * P));
    r.theta.value[b] = eta * r.du.value[b] / (a * P);
    r.theta.error[b] = std::hypot(eta * r.du.error[b] / (a * P), r.theta.value[b] * dP / P);
  }
}

// Bin b's means with their errors: n, phi, stress, local P, u_x, du, then P, mu, Theta_s.
void bin_profile(const BlockingAccumulator& acc, std::size_t b, double eta, double a,
                 PressureMode mode, UniformPressure pu, ProfileResult& r) {
  const auto m = acc.means();
  r.n.value[b] = m[kN];
  r.n.error[b] = error_of(acc, grad({{kN, 1}}), r);
  r.phi.value[b] = m[kPhi];
  r.phi.error[b] = error_of(acc, grad({{kPhi, 1}}), r);
  r.phi_overlap.value[b] = m[kPhiOv];
  r.phi_overlap.error[b] = error_of(acc, grad({{kPhiOv, 1}}), r);
  for (std::size_t q = 0; q < 9; ++q) {
    r.sigma[b * 9 + q] = m[kSig + q];
    r.sigma_err[b * 9 + q] = error_of(acc, grad({{kSig + q, 1}}), r);
  }
  const double pl = -(m[kSig] + m[kSig + 4] + m[kSig + 8]) / 3;
  r.P_local.value[b] = pl;
  r.P_local.error[b] =
      error_of(acc, grad({{kSig, -1.0 / 3}, {kSig + 4, -1.0 / 3}, {kSig + 8, -1.0 / 3}}), r);
  if (m[kN] > 0) {
    const double ux = m[kUx] / m[kN], du = m[kDu] / m[kN];
    r.ux.value[b] = ux;
    r.ux.error[b] = error_of(acc, grad({{kUx, 1 / m[kN]}, {kN, -ux / m[kN]}}), r);
    r.du.value[b] = du;
    r.du.error[b] = error_of(acc, grad({{kDu, 1 / m[kN]}, {kN, -du / m[kN]}}), r);
  }
  bin_stress_ratios(acc, m, b, pl, eta, a, mode, pu, r);
}

// The shear rate by centred differences of u_x (periodic) and J from it.
void shear_rate_and_J(double w, double eta, ProfileResult& r) {
  const std::size_t nb = r.y.size();
  for (std::size_t b = 0; b < nb; ++b) {
    const std::size_t up = (b + 1) % nb, dn = (b + nb - 1) % nb;
    if (nb < 3) {
      r.gammadot.value[b] = 0;
      r.gammadot.error[b] = 0;
    } else {
      r.gammadot.value[b] = (r.ux.value[up] - r.ux.value[dn]) / (2 * w);
      r.gammadot.error[b] = std::hypot(r.ux.error[up], r.ux.error[dn]) / (2 * w);
    }
    const double P = r.P.value[b], dP = r.P.error[b];
    const double gd = std::abs(r.gammadot.value[b]);
    r.J.value[b] = eta * gd / P;
    r.J.error[b] = std::hypot(eta * r.gammadot.error[b] / P, r.J.value[b] * dP / P);
  }
}

}  // namespace

ProfileResult ProfileAccumulator::result(double eta, double a, PressureMode mode,
                                         double gammadot_imposed) const {
  if (frames() == 0) throw InputError("profiles: no frames were accumulated (empty time window?)");
  const std::size_t nb = g_.nbins;
  ProfileResult r;
  r.geometry = g_;
  r.delta = delta_;
  r.eta = eta;
  r.a = a;
  r.n_frames = frames();
  r.pressure = mode;
  for (Column* c : {&r.n, &r.phi, &r.phi_overlap, &r.ux, &r.gammadot, &r.du, &r.P_local, &r.P,
                    &r.mu, &r.J, &r.theta}) {
    c->value.assign(nb, std::nan(""));
    c->error.assign(nb, std::nan(""));
  }
  r.sigma.assign(nb * 9, 0.0);
  r.sigma_err.assign(nb * 9, 0.0);
  r.y.resize(nb);
  box_summary(box_, eta, a, gammadot_imposed, r);
  UniformPressure pu{r.box.P, r.box.P_err};
  if (!interior_.empty()) {
    const auto m = interior_sigma_.means();
    pu.P = -(m[0] + m[4] + m[8]) / 3;
    std::vector<double> g(9, 0.0);
    for (auto d : kDiag) g[d] = -1.0 / 3;
    pu.err = error_of(interior_sigma_, g, r);
    r.pressure_region = "gap interior";
  }
  const double w = g_.width();
  for (std::size_t b = 0; b < nb; ++b) {
    r.y[b] = (static_cast<double>(b) + 0.5) * w;
    bin_profile(bins_[b], b, eta, a, mode, pu, r);
  }
  shear_rate_and_J(w, eta, r);
  if (!std::isfinite(gammadot_imposed)) {  // inhomogeneous: no imposed rate for the box
    r.box.J = std::nan("");
    r.box.J_err = std::nan("");
  }
  return r;
}

}  // namespace densus::analysis
