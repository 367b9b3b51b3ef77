#include "profiles/profiles.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "core/error.hpp"
#include "core/steady_state.hpp"
#include "core/text_io.hpp"
#include "profiles/drag_length.hpp"
#include "profiles/slab_overlap.hpp"
#include "profiles/velocity_fluctuation.hpp"

namespace densus::analysis {

namespace {
// layout of one bin's sample vector
constexpr std::size_t kN = 0, kPhi = 1, kPhiOv = 2, kUx = 3, kDu = 4, kSig = 5, kBinDim = 14;
// layout of the box sample vector
constexpr std::size_t bPhi = 0, bDu = 1, bSig = 2, bDim = 11;
constexpr std::size_t kDiag[3] = {0, 4, 8};

double wrap(double y, double ly) {
  double w = std::fmod(y, ly);
  return w < 0 ? w + ly : w;
}
}  // namespace

std::size_t bins_for_width(double bin_width, double ly) {
  require(std::isfinite(bin_width) && bin_width > 0 && bin_width <= ly, "bin_width", bin_width,
          "0 < bin_width <= Ly = " + format_number(ly));
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(ly / bin_width)));
}

ProfileAccumulator::ProfileAccumulator(const SlabGeometry& g, double delta)
    : g_(g), delta_(delta), box_(bDim), row_(kBinDim) {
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
  const double w = g_.width(), vb = g_.bin_volume(), vbox = g_.lx * g_.ly * g_.lz;
  std::size_t alone = 0;
  const auto du = velocity_fluctuation(p.y, p.uy, p.uz, g_.ly, delta_, &alone);
  alone_ += alone;
  records_ += n;
  std::vector<double> acc(nb * kBinDim, 0.0);
  std::vector<double> boxrow(bDim, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    auto b = static_cast<std::size_t>(std::floor(wrap(p.y[i], g_.ly) / w));
    b = std::min(b, nb - 1);
    double* r = &acc[b * kBinDim];
    r[kN] += 1;
    r[kPhi] += p.volume[i] / vb;
    r[kUx] += p.ux[i];
    r[kDu] += du[i];
    for (std::size_t q = 0; q < 9; ++q) {
      r[kSig + q] += p.stress[9 * i + q] / vb;
      boxrow[bSig + q] += p.stress[9 * i + q] / vbox;
    }
    boxrow[bPhi] += p.volume[i] / vbox;
    boxrow[bDu] += du[i] / static_cast<double>(n);
  }
  std::vector<double> ov(nb, 0.0);
  for (std::size_t s = 0; s < p.sphere_y.size(); ++s) {
    const double r = p.sphere_r[s];
    const double vs = 4.0 / 3.0 * std::numbers::pi * r * r * r;
    add_sphere_to_bins(wrap(p.sphere_y[s], g_.ly), r, g_.ly, nb, p.sphere_volume[s] / vs, ov);
  }
  if (pairs) {
    const auto ls = line_split_stress(*pairs, g_);
    for (std::size_t b = 0; b < nb; ++b)
      for (std::size_t q = 0; q < 9; ++q) acc[b * kBinDim + kSig + q] = ls[b * 9 + q];
  }
  for (std::size_t b = 0; b < nb; ++b) {
    acc[b * kBinDim + kPhiOv] = ov[b] / vb;
    bins_[b].push(&acc[b * kBinDim]);
  }
  box_.push(boxrow.data());
}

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
  auto resize = [nb](Column& c) {
    c.value.assign(nb, std::nan(""));
    c.error.assign(nb, std::nan(""));
  };
  for (Column* c : {&r.n, &r.phi, &r.phi_overlap, &r.ux, &r.gammadot, &r.du, &r.P_local, &r.P,
                    &r.mu, &r.J, &r.theta})
    resize(*c);
  r.sigma.assign(nb * 9, 0.0);
  r.sigma_err.assign(nb * 9, 0.0);
  r.y.resize(nb);
  auto err = [&r](const BlockingAccumulator& acc, const std::vector<double>& g) {
    const auto e = acc.error(g);
    if (!e.plateau) r.plateau_all = false;
    return e.error;
  };

  // whole box
  {
    const auto m = box_.means();
    ProfileSummary& s = r.box;
    s.phi = m[bPhi];
    s.du = m[bDu];
    s.du_err = err(box_, [] {
      std::vector<double> g(bDim, 0.0);
      g[bDu] = 1;
      return g;
    }());
    for (std::size_t q = 0; q < 9; ++q) {
      s.sigma[q] = m[bSig + q];
      std::vector<double> g(bDim, 0.0);
      g[bSig + q] = 1;
      s.sigma_err[q] = err(box_, g);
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
    s.P_err = err(box_, gp);
    s.mu = s.sigma[1] / s.P;
    s.mu_err = err(box_, gm);
    s.theta = eta * s.du / (a * s.P);
    s.theta_err = err(box_, gt);
    s.gammadot = gammadot_imposed;
    s.J = eta * std::abs(gammadot_imposed) / s.P;
    s.J_err = std::abs(s.J) * s.P_err / std::abs(s.P);
  }

  const double w = g_.width();
  std::vector<double> ux_err(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    r.y[b] = (static_cast<double>(b) + 0.5) * w;
    const auto& acc = bins_[b];
    const auto m = acc.means();
    auto grad = [](std::initializer_list<std::pair<std::size_t, double>> l) {
      std::vector<double> g(kBinDim, 0.0);
      for (auto [i, v] : l) g[i] += v;
      return g;
    };
    r.n.value[b] = m[kN];
    r.n.error[b] = err(acc, grad({{kN, 1}}));
    r.phi.value[b] = m[kPhi];
    r.phi.error[b] = err(acc, grad({{kPhi, 1}}));
    r.phi_overlap.value[b] = m[kPhiOv];
    r.phi_overlap.error[b] = err(acc, grad({{kPhiOv, 1}}));
    for (std::size_t q = 0; q < 9; ++q) {
      r.sigma[b * 9 + q] = m[kSig + q];
      r.sigma_err[b * 9 + q] = err(acc, grad({{kSig + q, 1}}));
    }
    const double pl = -(m[kSig] + m[kSig + 4] + m[kSig + 8]) / 3;
    r.P_local.value[b] = pl;
    r.P_local.error[b] =
        err(acc, grad({{kSig, -1.0 / 3}, {kSig + 4, -1.0 / 3}, {kSig + 8, -1.0 / 3}}));
    if (m[kN] > 0) {
      const double ux = m[kUx] / m[kN], du = m[kDu] / m[kN];
      r.ux.value[b] = ux;
      r.ux.error[b] = err(acc, grad({{kUx, 1 / m[kN]}, {kN, -ux / m[kN]}}));
      r.du.value[b] = du;
      r.du.error[b] = err(acc, grad({{kDu, 1 / m[kN]}, {kN, -du / m[kN]}}));
    }
    const double sxy = m[kSig + 1];
    if (mode == PressureMode::local) {
      r.P.value[b] = pl;
      r.P.error[b] = r.P_local.error[b];
      const double g3 = sxy / (3 * pl * pl);
      r.mu.value[b] = sxy / pl;
      r.mu.error[b] =
          err(acc, grad({{kSig + 1, 1 / pl}, {kSig, g3}, {kSig + 4, g3}, {kSig + 8, g3}}));
      if (m[kN] > 0) {
        const double du = m[kDu] / m[kN];
        const double c = eta / (a * pl);
        const double t3 = eta * du / (a * 3 * pl * pl);
        r.theta.value[b] = c * du;
        r.theta.error[b] = err(acc, grad({{kDu, c / m[kN]},
                                          {kN, -c * du / m[kN]},
                                          {kSig, t3},
                                          {kSig + 4, t3},
                                          {kSig + 8, t3}}));
      }
    } else {
      const double P = r.box.P, dP = r.box.P_err;
      r.P.value[b] = P;
      r.P.error[b] = dP;
      r.mu.value[b] = sxy / P;
      r.mu.error[b] = std::hypot(r.sigma_err[b * 9 + 1] / P, sxy * dP / (P * P));
      r.theta.value[b] = eta * r.du.value[b] / (a * P);
      r.theta.error[b] = std::hypot(eta * r.du.error[b] / (a * P), r.theta.value[b] * dP / P);
    }
  }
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
  if (!std::isfinite(gammadot_imposed)) {  // inhomogeneous: no imposed rate for the box
    r.box.J = std::nan("");
    r.box.J_err = std::nan("");
  }
  return r;
}

namespace {

// Lens volume of two spheres (radii r1, r2, centre distance d); 0 when apart.
double lens_volume(double r1, double r2, double d) {
  if (d >= r1 + r2) return 0.0;
  const double rmin = std::min(r1, r2);
  if (d <= std::abs(r1 - r2)) return 4.0 / 3.0 * std::numbers::pi * rmin * rmin * rmin;
  const double s = r1 + r2 - d;
  return std::numbers::pi * s * s * (d * d + 2 * d * (r1 + r2) - 3 * (r1 - r2) * (r1 - r2)) /
         (12 * d);
}

double min_image(double d, double l) { return d - l * std::round(d / l); }

// A number as %g prints it (std::to_string gives 30 digits for 1e30 and 0.000000 for 1e-7).
std::string fmt_g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

std::vector<double> migration_amplitude(const RunReader& run, double ly) {
  const std::size_t ns = std::max<std::size_t>(2, static_cast<std::size_t>(std::lround(ly / 4)));
  const auto& rad = run.radius();
  std::vector<double> out(run.n_snapshots()), c(ns);
  Frame f;
  for (std::size_t k = 0; k < run.n_snapshots(); ++k) {
    run.read(k, ParticleSet::spheres, f);
    std::fill(c.begin(), c.end(), 0.0);
    double total = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      auto s = static_cast<std::size_t>(
          std::floor(wrap(f.position[3 * i + 1], ly) / ly * static_cast<double>(ns)));
      s = std::min(s, ns - 1);
      const double v = rad[i] * rad[i] * rad[i];
      c[s] += v;
      total += v;
    }
    const double mean = total / static_cast<double>(ns);
    double ss = 0;
    for (double x : c) ss += (x - mean) * (x - mean);
    out[k] = mean > 0 ? std::sqrt(ss / static_cast<double>(ns)) / mean : 0.0;
  }
  return out;
}

ProfileResult compute_profiles(const RunReader& run, const ProfileOptions& opt,
                               ProfileRunInfo& info) {
  const auto& prm = run.parameters();
  const auto& box = run.box();
  SlabGeometry g{box[0], box[1], box[2], bins_for_width(opt.bin_width, box[1])};
  require(opt.stride >= 1, "stride", static_cast<double>(opt.stride), ">= 1");
  if (run.n_snapshots() == 0)
    throw InputError(run.filename() + ": the file holds no complete snapshot");

  info = ProfileRunInfo{};
  info.source = run.filename();
  info.flow = prm.flow();
  info.homogeneous = prm.homogeneous();
  info.shear_rate = prm.number("shear_rate", std::nan(""));
  info.kappa = prm.number("kappa", std::nan(""));
  info.phi_bar = prm.number("phi", std::nan(""));
  info.mu_p = prm.number("mu_p", std::nan(""));
  info.n_snapshots_in_file = run.n_snapshots();
  for (const auto& w : run.warnings()) info.notes.push_back(w);
  if (info.flow == "unknown")
    info.notes.push_back("/parameters@flow missing: treated as inhomogeneous");
  const double eta = prm.number("eta", 1.0);
  const double a = prm.number("radius_small", 1.0);

  // particle set
  ParticleMode mode = opt.particles;
  if (mode == ParticleMode::automatic)
    mode = run.has_bodies() ? ParticleMode::bodies : ParticleMode::spheres;
  if ((mode == ParticleMode::bodies || mode == ParticleMode::members) && !run.has_bodies())
    throw InputError("--particles " +
                     std::string(mode == ParticleMode::bodies ? "bodies" : "members") +
                     ": the file has no /particles/bodies and /particles/all/body");
  info.particles = mode == ParticleMode::bodies    ? "bodies"
                   : mode == ParticleMode::members ? "members"
                                                   : "spheres";

  // steady state
  const auto& times = run.snapshot_times();
  if (opt.t_start) {
    info.t_start = *opt.t_start;
    info.t_start_method = "user";
  } else if (run.has_observable("pressure") && run.has_observable("mu")) {
    const auto P = run.observable("pressure"), mu = run.observable("mu");
    const auto sp = mser_start(P.time, P.value), sm = mser_start(mu.time, mu.value);
    info.t_start = std::max(sp.start_time, sm.start_time);
    info.steady_state_reliable = sp.reliable && sm.reliable;
    info.t_start_method = "MSER-5 on /observables/pressure and /observables/mu";
    if (!info.homogeneous) {
      // shear-induced migration is slower than P and mu: the phi profile keeps changing
      // after they have settled, so the start is also MSER's on the migration amplitude
      const auto m = migration_amplitude(run, box[1]);
      const auto sg = mser_start(times, m);
      if (sg.start_time > info.t_start) info.t_start = sg.start_time;
      info.steady_state_reliable = info.steady_state_reliable && sg.reliable;
      info.t_start_method =
          "MSER-5 on /observables/pressure, /observables/mu and the migration amplitude";
    }
  } else {
    // no observables: box P and mu from the per-particle stresses of every snapshot
    std::vector<double> pv, mv;
    Frame f;
    for (std::size_t k = 0; k < run.n_snapshots(); ++k) {
      run.read(k, ParticleSet::spheres, f);
      double s[9] = {};
      for (std::size_t i = 0; i < f.size(); ++i)
        for (std::size_t q = 0; q < 9; ++q) s[q] += f.stress[9 * i + q];
      const double P = -(s[0] + s[4] + s[8]) / 3;
      pv.push_back(P);
      mv.push_back(P != 0 ? s[1] / P : 0.0);
    }
    const auto sp = mser_start(times, pv), sm = mser_start(times, mv);
    info.t_start = std::max(sp.start_time, sm.start_time);
    info.steady_state_reliable = sp.reliable && sm.reliable;
    info.t_start_method = "MSER-5 on box P and mu from the snapshots (no /observables)";
  }
  if (!info.steady_state_reliable)
    info.notes.push_back(
        "steady state not clearly reached: MSER minimum at the edge of its "
        "search range (run longer, or set --t-start)");
  info.t_end = opt.t_end;
  std::vector<std::size_t> frames;
  for (std::size_t k = 0; k < times.size(); ++k)
    if (times[k] >= info.t_start && times[k] <= opt.t_end) frames.push_back(k);
  std::vector<std::size_t> chosen;
  for (std::size_t k = 0; k < frames.size(); k += opt.stride) chosen.push_back(frames[k]);
  if (chosen.empty())
    throw InputError("--t-start/--t-end: the time window [" + fmt_g(info.t_start) + ", " +
                     fmt_g(opt.t_end) + "] holds no snapshot; the file covers [" +
                     fmt_g(times.front()) + ", " + fmt_g(times.back()) + "]");
  info.n_frames = chosen.size();
  if (std::isfinite(opt.t_end) == false) info.t_end = times[chosen.back()];

  if (opt.stress == StressBinning::line)
    info.notes.push_back(
        "--stress line requested, but run files store per-particle stresses "
        "S_i only, not pair forces: fell back to binning S_i by particle centre "
        "(the library's line_split_stress() takes pair forces when available)");
  info.stress_binning = "centre";

  // static per-particle data
  const auto& rad = run.radius();
  const std::size_t ns = rad.size();
  std::vector<double> sphere_volume(ns);
  for (std::size_t i = 0; i < ns; ++i)
    sphere_volume[i] = 4.0 / 3.0 * std::numbers::pi * rad[i] * rad[i] * rad[i];
  std::vector<double> body_volume;
  std::vector<std::size_t> members_per_body;
  Frame members, bodies;
  if (mode != ParticleMode::spheres) {
    // union volume of each rod from the first chosen frame: sum of member volumes less the
    // pairwise lens overlaps (exact when no three members overlap, i.e. spacing >= a)
    run.read(chosen.front(), ParticleSet::spheres, members);
    const std::size_t nbod = run.n_bodies();
    body_volume.assign(nbod, 0.0);
    members_per_body.assign(nbod, 0);
    std::vector<std::vector<std::size_t>> list(nbod);
    for (std::size_t i = 0; i < ns; ++i)
      if (run.body()[i] >= 0) list[static_cast<std::size_t>(run.body()[i])].push_back(i);
    for (std::size_t b = 0; b < nbod; ++b) {
      members_per_body[b] = list[b].size();
      for (std::size_t x = 0; x < list[b].size(); ++x) {
        const std::size_t i = list[b][x];
        body_volume[b] += sphere_volume[i];
        for (std::size_t z = x + 1; z < list[b].size(); ++z) {
          const std::size_t j = list[b][z];
          double d2 = 0;
          for (std::size_t c = 0; c < 3; ++c) {
            const double d =
                min_image(members.position[3 * j + c] - members.position[3 * i + c], box[c]);
            d2 += d * d;
          }
          body_volume[b] -= lens_volume(rad[i], rad[j], std::sqrt(d2));
        }
      }
    }
  }

  ProfileAccumulator acc(g, opt.delta);
  ParticleData pd;
  for (std::size_t k : chosen) {
    run.read(k, ParticleSet::spheres, members);
    // member/free-sphere volumes (members carry an equal share of their rod's union volume)
    std::vector<double> vol(ns);
    for (std::size_t i = 0; i < ns; ++i) {
      const auto b = run.body().empty() ? -1 : run.body()[i];
      vol[i] = b < 0 ? sphere_volume[i]
                     : body_volume[static_cast<std::size_t>(b)] /
                           static_cast<double>(members_per_body[static_cast<std::size_t>(b)]);
    }
    pd.sphere_y.resize(ns);
    for (std::size_t i = 0; i < ns; ++i) pd.sphere_y[i] = members.position[3 * i + 1];
    pd.sphere_r = rad;
    pd.sphere_volume = vol;
    const Frame* f = &members;
    if (mode == ParticleMode::bodies) {
      run.read(k, ParticleSet::bodies, bodies);
      f = &bodies;
      // free spheres (body -1) are not in /particles/bodies by the format: bodies only
      pd.volume = body_volume;
    } else {
      pd.volume = vol;
    }
    const std::size_t n = f->size();
    pd.y.resize(n);
    pd.ux.resize(n);
    pd.uy.resize(n);
    pd.uz.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      pd.y[i] = f->position[3 * i + 1];
      pd.ux[i] = f->velocity[3 * i];
      pd.uy[i] = f->velocity[3 * i + 1];
      pd.uz[i] = f->velocity[3 * i + 2];
    }
    pd.stress = f->stress;
    if (pd.volume.size() != n)
      throw InputError(run.filename() + ": body volumes do not match /particles/bodies");
    acc.add(pd);
  }
  if (acc.alone_fraction() > 0.1)
    info.notes.push_back(std::to_string(static_cast<int>(100 * acc.alone_fraction())) +
                         "% of the particles had no neighbour within +-delta in y, so their du is "
                         "0: raise --delta or use a larger box");
  const double gd = info.homogeneous ? info.shear_rate : std::nan("");
  if (info.homogeneous && !std::isfinite(gd))
    throw InputError(run.filename() + ": simple_shear run without /parameters@shear_rate");
  auto result = acc.result(eta, a, opt.pressure, gd);
  // the drag acts on every sphere (free or member) with its own radius; phi counts the free
  // spheres' volumes and the rods' union volumes
  double solid = 0, radii = 0;
  for (std::size_t i = 0; i < ns; ++i) {
    radii += rad[i];
    if (run.body().empty() || run.body()[i] < 0) solid += sphere_volume[i];
  }
  for (const double v : body_volume) solid += v;
  result.drag_length = drag_length(solid, radii, a);
  return result;
}

}  // namespace densus::analysis
