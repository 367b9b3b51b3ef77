#include "profiles/profile_average.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/error.hpp"
#include "core/text_io.hpp"

namespace densus::analysis {

namespace {

bool same(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::abs(a - b) <= 1e-9 * std::max({1.0, std::abs(a), std::abs(b)});
}

// Weighted mean of values q_k (weights W_k) and its error: the larger of the propagated
// errors e_k and the standard error from the spread of the q_k (profile_average.hpp).
struct Mean {
  double value = std::nan(""), error = std::nan("");
};

Mean combine(const std::vector<double>& q, const std::vector<double>& e,
             const std::vector<double>& W) {
  const std::size_t K = q.size();
  double sw = 0, sq = 0;
  for (std::size_t k = 0; k < K; ++k) {
    if (!(W[k] > 0) || !std::isfinite(q[k])) continue;
    sw += W[k];
    sq += W[k] * q[k];
  }
  Mean m;
  if (!(sw > 0)) return m;
  m.value = sq / sw;
  double blk = 0, spr = 0;
  std::size_t used = 0;
  for (std::size_t k = 0; k < K; ++k) {
    if (!(W[k] > 0) || !std::isfinite(q[k])) continue;
    ++used;
    if (std::isfinite(e[k])) blk += W[k] * W[k] * e[k] * e[k];
    const double d = q[k] - m.value;
    spr += W[k] * W[k] * d * d;
  }
  blk = std::sqrt(blk) / sw;
  spr = used > 1 ? std::sqrt(spr * static_cast<double>(used) / static_cast<double>(used - 1)) / sw
                 : 0.0;
  m.error = std::max(blk, spr);
  return m;
}

std::string base(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

// Throws unless run k matches run 0 in everything that makes them one state point.
void check_match(const ProfileInput& a, const ProfileInput& b, const std::string& name_b) {
  const auto& ga = a.result.geometry;
  const auto& gb = b.result.geometry;
  auto fail = [&](const std::string& what, const std::string& va, const std::string& vb) {
    throw InputError("profiles: " + name_b + " cannot be averaged with " + a.info.source + ": " +
                     what + " " + vb + " against " + va +
                     " (averaging needs runs of one state point: same box, bins, flow and "
                     "material)");
  };
  auto num = [&](const std::string& what, double va, double vb) {
    if (!same(va, vb)) fail(what, format_number(va), format_number(vb));
  };
  if (ga.nbins != gb.nbins) fail("nbins", std::to_string(ga.nbins), std::to_string(gb.nbins));
  num("Lx", ga.lx, gb.lx);
  num("Ly", ga.ly, gb.ly);
  num("Lz", ga.lz, gb.lz);
  num("delta", a.result.delta, b.result.delta);
  num("eta", a.result.eta, b.result.eta);
  num("a", a.result.a, b.result.a);
  if (a.result.pressure != b.result.pressure)
    fail("pressure", a.result.pressure == PressureMode::uniform ? "uniform" : "local",
         b.result.pressure == PressureMode::uniform ? "uniform" : "local");
  if (a.info.flow != b.info.flow) fail("flow", a.info.flow, b.info.flow);
  if (a.info.homogeneous != b.info.homogeneous)
    fail("homogeneous", a.info.homogeneous ? "yes" : "no", b.info.homogeneous ? "yes" : "no");
  if (a.info.particles != b.info.particles) fail("particles", a.info.particles, b.info.particles);
  num("phi_bar", a.info.phi_bar, b.info.phi_bar);
  num("mu_p", a.info.mu_p, b.info.mu_p);
  num("kappa", a.info.kappa, b.info.kappa);
  num("shear_rate", a.info.shear_rate, b.info.shear_rate);
}

}  // namespace

ProfileResult average_profiles(const std::vector<ProfileInput>& runs, ProfileRunInfo& info) {
  if (runs.empty()) throw InputError("profiles: no runs to average");
  const std::size_t K = runs.size();
  for (std::size_t k = 0; k < K; ++k) {
    const auto& r = runs[k].result;
    if (r.n_frames == 0)
      throw InputError("profiles: " + runs[k].info.source + " averages no snapshots");
    const std::size_t nb = r.geometry.nbins;
    if (r.y.size() != nb || r.sigma.size() != 9 * nb)
      throw InputError("profiles: " + runs[k].info.source + ": columns of the wrong length");
    if (k > 0) check_match(runs[0], runs[k], runs[k].info.source);
  }
  const auto& r0 = runs[0].result;
  const std::size_t nb = r0.geometry.nbins;
  std::vector<double> w(K);
  for (std::size_t k = 0; k < K; ++k) w[k] = static_cast<double>(runs[k].result.n_frames);

  ProfileResult r;
  r.geometry = r0.geometry;
  r.delta = r0.delta;
  r.eta = r0.eta;
  r.a = r0.a;
  r.pressure = r0.pressure;
  r.y = r0.y;
  r.n_frames = 0;
  r.plateau_all = true;
  for (const auto& in : runs) {
    r.n_frames += in.result.n_frames;
    r.plateau_all = r.plateau_all && in.result.plateau_all;
  }
  const double eta = r.eta, a = r.a;

  std::vector<double> q(K), e(K), W(K);
  // column c of every run at bin b, weights W
  auto column = [&](Column ProfileResult::*col, std::size_t b, const std::vector<double>& wt) {
    for (std::size_t k = 0; k < K; ++k) {
      q[k] = (runs[k].result.*col).value[b];
      e[k] = (runs[k].result.*col).error[b];
    }
    return combine(q, e, wt);
  };
  auto assign = [](Column& c, std::size_t b, const Mean& m) {
    c.value[b] = m.value;
    c.error[b] = m.error;
  };
  for (Column* c : {&r.n, &r.phi, &r.phi_overlap, &r.ux, &r.gammadot, &r.du, &r.P_local, &r.P,
                    &r.mu, &r.J, &r.theta}) {
    c->value.assign(nb, std::nan(""));
    c->error.assign(nb, std::nan(""));
  }
  r.sigma.assign(9 * nb, 0.0);
  r.sigma_err.assign(9 * nb, 0.0);

  // whole box
  {
    ProfileSummary& s = r.box;
    auto box = [&](double ProfileSummary::*v, double ProfileSummary::*ve) {
      for (std::size_t k = 0; k < K; ++k) {
        q[k] = runs[k].result.box.*v;
        e[k] = runs[k].result.box.*ve;
      }
      return combine(q, e, w);
    };
    std::vector<double> zero(K, 0.0);
    for (std::size_t k = 0; k < K; ++k) q[k] = runs[k].result.box.phi;
    s.phi = combine(q, zero, w).value;
    const auto phi = box(&ProfileSummary::phi, &ProfileSummary::phi_err);
    s.phi_err = phi.error;
    const auto du = box(&ProfileSummary::du, &ProfileSummary::du_err);
    s.du = du.value;
    s.du_err = du.error;
    for (std::size_t c = 0; c < 9; ++c) {
      for (std::size_t k = 0; k < K; ++k) {
        q[k] = runs[k].result.box.sigma[c];
        e[k] = runs[k].result.box.sigma_err[c];
      }
      const auto m = combine(q, e, w);
      s.sigma[c] = m.value;
      s.sigma_err[c] = m.error;
    }
    s.P = -(s.sigma[0] + s.sigma[4] + s.sigma[8]) / 3;
    s.P_err = box(&ProfileSummary::P, &ProfileSummary::P_err).error;
    s.mu = s.sigma[1] / s.P;
    s.mu_err = box(&ProfileSummary::mu, &ProfileSummary::mu_err).error;
    s.theta = eta * s.du / (a * s.P);
    s.theta_err = box(&ProfileSummary::theta, &ProfileSummary::theta_err).error;
    s.gammadot = r0.box.gammadot;
    if (std::isfinite(s.gammadot)) {
      s.J = eta * std::abs(s.gammadot) / s.P;
      s.J_err = box(&ProfileSummary::J, &ProfileSummary::J_err).error;
    } else {
      s.J = std::nan("");
      s.J_err = std::nan("");
    }
  }

  // bins: the linear columns first, with the snapshot weights
  for (std::size_t b = 0; b < nb; ++b) {
    assign(r.n, b, column(&ProfileResult::n, b, w));
    assign(r.phi, b, column(&ProfileResult::phi, b, w));
    assign(r.phi_overlap, b, column(&ProfileResult::phi_overlap, b, w));
    assign(r.P_local, b, column(&ProfileResult::P_local, b, w));
    for (std::size_t c = 0; c < 9; ++c) {
      for (std::size_t k = 0; k < K; ++k) {
        q[k] = runs[k].result.sigma[9 * b + c];
        e[k] = runs[k].result.sigma_err[9 * b + c];
      }
      const auto m = combine(q, e, w);
      r.sigma[9 * b + c] = m.value;
      r.sigma_err[9 * b + c] = m.error;
    }
    // per-particle ratio estimators: weights w_k n_k,b (the pooled <sum u>/<n>)
    for (std::size_t k = 0; k < K; ++k) {
      const double n = runs[k].result.n.value[b];
      W[k] = std::isfinite(n) && n > 0 ? w[k] * n : 0.0;
    }
    assign(r.ux, b, column(&ProfileResult::ux, b, W));
    assign(r.du, b, column(&ProfileResult::du, b, W));
  }
  // derived columns by the single-run formulas; errors from the runs' own derived columns
  const double bw = r.geometry.width();
  for (std::size_t b = 0; b < nb; ++b) {
    const std::size_t up = (b + 1) % nb, dn = (b + nb - 1) % nb;
    const auto gd = column(&ProfileResult::gammadot, b, w);
    r.gammadot.value[b] = nb < 3 ? 0.0 : (r.ux.value[up] - r.ux.value[dn]) / (2 * bw);
    r.gammadot.error[b] = nb < 3 ? 0.0 : gd.error;
    if (r.pressure == PressureMode::local) {
      r.P.value[b] = r.P_local.value[b];
      r.P.error[b] = r.P_local.error[b];
    } else {
      r.P.value[b] = r.box.P;
      r.P.error[b] = r.box.P_err;
    }
    const double P = r.P.value[b];
    r.mu.value[b] = r.sigma[9 * b + 1] / P;
    r.mu.error[b] = column(&ProfileResult::mu, b, w).error;
    r.J.value[b] = eta * std::abs(r.gammadot.value[b]) / P;
    r.J.error[b] = column(&ProfileResult::J, b, w).error;
    r.theta.value[b] = eta * r.du.value[b] / (a * P);
    r.theta.error[b] = column(&ProfileResult::theta, b, w).error;
  }

  // bookkeeping: the first run's, with every run's window kept
  info = runs[0].info;
  info.notes.clear();
  info.averaged_from.clear();
  info.averaged_t_start.clear();
  info.averaged_t_end.clear();
  info.averaged_n_frames.clear();
  std::string names;
  info.n_frames = 0;
  info.n_snapshots_in_file = 0;
  info.steady_state_reliable = true;
  for (const auto& in : runs) {
    names += (names.empty() ? "" : ", ") + base(in.info.source);
    info.averaged_from.push_back(in.info.source);
    info.averaged_t_start.push_back(in.info.t_start);
    info.averaged_t_end.push_back(in.info.t_end);
    info.averaged_n_frames.push_back(static_cast<std::int64_t>(in.info.n_frames));
    info.n_frames += in.info.n_frames;
    info.n_snapshots_in_file += in.info.n_snapshots_in_file;
    info.steady_state_reliable = info.steady_state_reliable && in.info.steady_state_reliable;
    info.t_start = std::min(info.t_start, in.info.t_start);
    info.t_end = std::max(info.t_end, in.info.t_end);
    for (const auto& n : in.info.notes) info.notes.push_back(base(in.info.source) + ": " + n);
  }
  // l_d depends on the composition only; seeds of one state point share it, so a difference
  // beyond rounding is reported and the runs' weighted mean kept
  double ld = 0, wsum = 0, ld_min = runs[0].result.drag_length, ld_max = ld_min;
  for (std::size_t k = 0; k < K; ++k) {
    const double v = runs[k].result.drag_length;
    ld += w[k] * v;
    wsum += w[k];
    ld_min = std::min(ld_min, v);
    ld_max = std::max(ld_max, v);
  }
  r.drag_length = ld / wsum;  // NaN when any run lacks it
  if (std::isfinite(r.drag_length) && !same(ld_min, ld_max))
    info.notes.push_back("drag_length differs between the runs (" + format_number(ld_min) + " to " +
                         format_number(ld_max) + "): their weighted mean is kept");
  info.source = "mean of " + std::to_string(K) + " runs (" + names + ")";
  info.t_start_method = "per run (averaged_t_start): " + runs[0].info.t_start_method;
  return r;
}

}  // namespace densus::analysis
