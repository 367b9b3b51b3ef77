#include "profiles/profile_average.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <tuple>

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
  auto regions = [](const ProfileResult& x) {
    std::string t;
    for (int v : x.wall_region) t += static_cast<char>('0' + v);
    return t.empty() ? std::string("none (no walls)") : t;
  };
  if (regions(a.result) != regions(b.result))
    fail("wall_region (bins in a wall layer 2, near a wall 1, interior 0)", regions(a.result),
         regions(b.result));
  if (a.result.pressure_region != b.result.pressure_region)
    fail("pressure_region", a.result.pressure_region, b.result.pressure_region);
  if (a.info.flow != b.info.flow) fail("flow", a.info.flow, b.info.flow);
  if (a.info.homogeneous != b.info.homogeneous)
    fail("homogeneous", a.info.homogeneous ? "yes" : "no", b.info.homogeneous ? "yes" : "no");
  if (a.info.particles != b.info.particles) fail("particles", a.info.particles, b.info.particles);
  num("phi_bar", a.info.phi_bar, b.info.phi_bar);
  num("mu_p", a.info.mu_p, b.info.mu_p);
  num("kappa", a.info.kappa, b.info.kappa);
  num("shear_rate", a.info.shear_rate, b.info.shear_rate);
}

// Weighted means over the runs of one column, bin or whole-box value (buffers reused).
class RunMeans {
 public:
  explicit RunMeans(const std::vector<ProfileInput>& runs)
      : runs_(runs), q_(runs.size()), e_(runs.size()) {}
  std::size_t size() const { return runs_.size(); }
  const ProfileResult& result(std::size_t k) const { return runs_[k].result; }

  // any quantity: value(k) and error(k) of run k
  template <class V, class E>
  Mean of(V value, E error, const std::vector<double>& weights) {
    for (std::size_t k = 0; k < q_.size(); ++k) {
      q_[k] = value(result(k));
      e_[k] = error(result(k));
    }
    return combine(q_, e_, weights);
  }
  Mean column(Column ProfileResult::*col, std::size_t b, const std::vector<double>& weights) {
    return of([&](const ProfileResult& r) { return (r.*col).value[b]; },
              [&](const ProfileResult& r) { return (r.*col).error[b]; }, weights);
  }
  Mean box(double ProfileSummary::*v, double ProfileSummary::*ve,
           const std::vector<double>& weights) {
    return of([&](const ProfileResult& r) { return r.box.*v; },
              [&](const ProfileResult& r) { return r.box.*ve; }, weights);
  }

 private:
  const std::vector<ProfileInput>& runs_;
  std::vector<double> q_, e_;
};

void assign(Column& c, std::size_t b, const Mean& m) {
  c.value[b] = m.value;
  c.error[b] = m.error;
}

void check_runs(const std::vector<ProfileInput>& runs) {
  if (runs.empty()) throw InputError("profiles: no runs to average");
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto& r = runs[k].result;
    if (r.n_frames == 0)
      throw InputError("profiles: " + runs[k].info.source + " averages no snapshots");
    const std::size_t nb = r.geometry.nbins;
    if (r.y.size() != nb || r.sigma.size() != 9 * nb)
      throw InputError("profiles: " + runs[k].info.source + ": columns of the wrong length");
    if (k > 0) check_match(runs[0], runs[k], runs[k].info.source);
  }
}

// The result's geometry and settings (the first run's), columns sized and empty.
ProfileResult empty_average(const std::vector<ProfileInput>& runs) {
  const auto& r0 = runs[0].result;
  const std::size_t nb = r0.geometry.nbins;
  ProfileResult r;
  r.geometry = r0.geometry;
  r.delta = r0.delta;
  r.eta = r0.eta;
  r.a = r0.a;
  r.pressure = r0.pressure;
  r.pressure_region = r0.pressure_region;
  r.wall_region = r0.wall_region;  // the same in every run (check_match)
  r.y = r0.y;
  r.n_frames = 0;
  r.plateau_all = true;
  for (const auto& in : runs) {
    r.n_frames += in.result.n_frames;
    r.plateau_all = r.plateau_all && in.result.plateau_all;
  }
  for (Column* c : {&r.n, &r.phi, &r.phi_overlap, &r.ux, &r.gammadot, &r.du, &r.P_local, &r.P,
                    &r.mu, &r.J, &r.theta}) {
    c->value.assign(nb, std::nan(""));
    c->error.assign(nb, std::nan(""));
  }
  r.sigma.assign(9 * nb, 0.0);
  r.sigma_err.assign(9 * nb, 0.0);
  return r;
}

// Whole box: the stress components averaged, P, mu, Theta_s and J derived from them; their
// errors from the runs' own derived values.
void average_box(RunMeans& m, const std::vector<double>& w, ProfileResult& r) {
  ProfileSummary& s = r.box;
  const double eta = r.eta, a = r.a;
  s.phi = m.of([](const ProfileResult& x) { return x.box.phi; },
               [](const ProfileResult&) { return 0.0; }, w)
              .value;
  s.phi_err = m.box(&ProfileSummary::phi, &ProfileSummary::phi_err, w).error;
  const auto du = m.box(&ProfileSummary::du, &ProfileSummary::du_err, w);
  s.du = du.value;
  s.du_err = du.error;
  for (std::size_t c = 0; c < 9; ++c) {
    const auto sc = m.of([&](const ProfileResult& x) { return x.box.sigma[c]; },
                         [&](const ProfileResult& x) { return x.box.sigma_err[c]; }, w);
    s.sigma[c] = sc.value;
    s.sigma_err[c] = sc.error;
  }
  s.P = -(s.sigma[0] + s.sigma[4] + s.sigma[8]) / 3;
  s.P_err = m.box(&ProfileSummary::P, &ProfileSummary::P_err, w).error;
  s.mu = s.sigma[1] / s.P;
  s.mu_err = m.box(&ProfileSummary::mu, &ProfileSummary::mu_err, w).error;
  s.theta = eta * s.du / (a * s.P);
  s.theta_err = m.box(&ProfileSummary::theta, &ProfileSummary::theta_err, w).error;
  s.gammadot = m.result(0).box.gammadot;
  if (std::isfinite(s.gammadot)) {
    s.J = eta * std::abs(s.gammadot) / s.P;
    s.J_err = m.box(&ProfileSummary::J, &ProfileSummary::J_err, w).error;
  } else {
    s.J = std::nan("");
    s.J_err = std::nan("");
  }
}

// Bins, the linear columns: snapshot weights; per-particle ratios (u_x, du) with weights
// w_k n_k,b, which gives the pooled <sum u>/<n>.
void average_linear_bins(RunMeans& m, const std::vector<double>& w, ProfileResult& r) {
  std::vector<double> W(m.size());
  for (std::size_t b = 0; b < r.geometry.nbins; ++b) {
    assign(r.n, b, m.column(&ProfileResult::n, b, w));
    assign(r.phi, b, m.column(&ProfileResult::phi, b, w));
    assign(r.phi_overlap, b, m.column(&ProfileResult::phi_overlap, b, w));
    assign(r.P_local, b, m.column(&ProfileResult::P_local, b, w));
    for (std::size_t c = 0; c < 9; ++c) {
      const auto sc = m.of([&](const ProfileResult& x) { return x.sigma[9 * b + c]; },
                           [&](const ProfileResult& x) { return x.sigma_err[9 * b + c]; }, w);
      r.sigma[9 * b + c] = sc.value;
      r.sigma_err[9 * b + c] = sc.error;
    }
    for (std::size_t k = 0; k < m.size(); ++k) {
      const double n = m.result(k).n.value[b];
      W[k] = std::isfinite(n) && n > 0 ? w[k] * n : 0.0;
    }
    assign(r.ux, b, m.column(&ProfileResult::ux, b, W));
    assign(r.du, b, m.column(&ProfileResult::du, b, W));
  }
}

// Bins, the derived columns: the single-run formulas on the averaged columns; errors from the
// runs' own derived columns.
void derive_bins(RunMeans& m, const std::vector<double>& w, ProfileResult& r) {
  const std::size_t nb = r.geometry.nbins;
  const double bw = r.geometry.width(), eta = r.eta, a = r.a;
  for (std::size_t b = 0; b < nb; ++b) {
    const std::size_t up = (b + 1) % nb, dn = (b + nb - 1) % nb;
    const auto gd = m.column(&ProfileResult::gammadot, b, w);
    r.gammadot.value[b] = nb < 3 ? 0.0 : (r.ux.value[up] - r.ux.value[dn]) / (2 * bw);
    r.gammadot.error[b] = nb < 3 ? 0.0 : gd.error;
    if (r.pressure == PressureMode::local) {
      r.P.value[b] = r.P_local.value[b];
      r.P.error[b] = r.P_local.error[b];
    } else if (r.pressure_region != "box") {  // walls: the runs' gap-interior P, averaged
      assign(r.P, b, m.column(&ProfileResult::P, b, w));
    } else {
      r.P.value[b] = r.box.P;
      r.P.error[b] = r.box.P_err;
    }
    const double P = r.P.value[b];
    r.mu.value[b] = r.sigma[9 * b + 1] / P;
    r.mu.error[b] = m.column(&ProfileResult::mu, b, w).error;
    r.J.value[b] = eta * std::abs(r.gammadot.value[b]) / P;
    r.J.error[b] = m.column(&ProfileResult::J, b, w).error;
    r.theta.value[b] = eta * r.du.value[b] / (a * P);
    r.theta.error[b] = m.column(&ProfileResult::theta, b, w).error;
  }
}

// Bookkeeping: the first run's, with every run's window kept.
ProfileRunInfo merged_info(const std::vector<ProfileInput>& runs) {
  ProfileRunInfo info = runs[0].info;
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
  info.source = "mean of " + std::to_string(runs.size()) + " runs (" + names + ")";
  info.t_start_method = "per run (averaged_t_start): " + runs[0].info.t_start_method;
  return info;
}

// l_d depends on the composition only; seeds of one state point share it, so a difference
// beyond rounding is reported and the runs' weighted mean kept.
void average_drag_length(const std::vector<ProfileInput>& runs, const std::vector<double>& w,
                         ProfileResult& r, ProfileRunInfo& info) {
  double ld = 0, wsum = 0, ld_min = runs[0].result.drag_length, ld_max = ld_min;
  for (std::size_t k = 0; k < runs.size(); ++k) {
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
}

// Runs with walls: the same walls in every run (else not one state point), the bins' wall
// regions the first run's, the wall stresses averaged with weights of their sample counts.
void check_walls(const ProfileInput& a, const ProfileInput& b, const std::string& name_b) {
  const auto &wa = a.result.walls, &wb = b.result.walls;
  auto fail = [&](const std::string& what) {
    throw InputError("profiles: " + name_b + " cannot be averaged with " + a.info.source +
                     ": their walls differ (" + what + ")");
  };
  if (wa.on != wb.on) fail(wa.on ? "the second has none" : "the first has none");
  if (!wa.on) return;
  if (wa.flow != wb.flow) fail("flow " + wb.flow + " against " + wa.flow);
  for (auto [va, vb, what] :
       {std::tuple{wa.y_bottom, wb.y_bottom, "y_bottom"}, std::tuple{wa.y_top, wb.y_top, "y_top"},
        std::tuple{wa.v_bottom, wb.v_bottom, "v_bottom"}, std::tuple{wa.v_top, wb.v_top, "v_top"},
        std::tuple{wa.u_max, wb.u_max, "u_max"}})
    if (!same(va, vb))
      fail(std::string(what) + " " + format_number(vb) + " against " + format_number(va));
  if (wa.flow_samples != wb.flow_samples) fail("the tabulated flow's samples");
  if (a.result.wall_region != b.result.wall_region) fail("the bins' wall_region");
}

void average_walls(const std::vector<ProfileInput>& runs, ProfileResult& r) {
  const auto& w0 = runs[0].result.walls;
  r.wall_region = runs[0].result.wall_region;
  if (!w0.on) return;
  for (std::size_t k = 1; k < runs.size(); ++k) check_walls(runs[0], runs[k], runs[k].info.source);
  r.walls = w0;
  std::vector<double> W, q(runs.size()), e(runs.size());
  r.walls.n_samples = 0;
  for (const auto& in : runs) {
    W.push_back(static_cast<double>(in.result.walls.n_samples));
    r.walls.n_samples += in.result.walls.n_samples;
  }
  for (VectorMean WallRecord::*m : {&WallRecord::bottom, &WallRecord::top, &WallRecord::drag})
    for (std::size_t c = 0; c < 3; ++c) {
      for (std::size_t k = 0; k < runs.size(); ++k) {
        q[k] = (runs[k].result.walls.*m).value[c];
        e[k] = (runs[k].result.walls.*m).error[c];
      }
      const Mean mean = combine(q, e, W);
      (r.walls.*m).value[c] = mean.value;
      (r.walls.*m).error[c] = mean.error;
    }
}

}  // namespace

ProfileResult average_profiles(const std::vector<ProfileInput>& runs, ProfileRunInfo& info) {
  check_runs(runs);
  std::vector<double> w(runs.size());
  for (std::size_t k = 0; k < runs.size(); ++k) w[k] = static_cast<double>(runs[k].result.n_frames);
  ProfileResult r = empty_average(runs);
  RunMeans means(runs);
  average_box(means, w, r);
  average_linear_bins(means, w, r);
  derive_bins(means, w, r);
  info = merged_info(runs);
  average_drag_length(runs, w, r, info);
  average_walls(runs, r);
  return r;
}

}  // namespace densus::analysis
