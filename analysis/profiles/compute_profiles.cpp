#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "core/error.hpp"
#include "core/steady_state.hpp"
#include "profiles/drag_length.hpp"
#include "profiles/profile_steps.hpp"
#include "profiles/profile_sums.hpp"
#include "profiles/profiles.hpp"
#include "profiles/slab_overlap.hpp"

namespace densus::analysis {

namespace profile_steps {

std::string fmt_g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace profile_steps

using namespace profile_steps;

std::vector<double> migration_amplitude(const RunReader& run, double ly) {
  std::vector<double> out(run.n_snapshots()), y(run.n_particles());
  Frame f;
  for (std::size_t k = 0; k < run.n_snapshots(); ++k) {
    run.read(k, ParticleSet::spheres, f);
    for (std::size_t i = 0; i < f.size(); ++i) y[i] = f.position[3 * i + 1];
    out[k] = profile::migration_amplitude(y, run.radius(), ly);
  }
  return out;
}

namespace profile_steps {

void describe_run(const RunReader& run, ProfileRunInfo& info) {
  const auto& prm = run.parameters();
  info = ProfileRunInfo{};
  info.source = run.filename();
  info.flow = prm.flow();
  info.homogeneous = prm.homogeneous();
  info.shear_rate = prm.number(params::find("shear_rate"));
  info.kappa = prm.number(params::find("kappa"));
  info.phi_bar = prm.number(params::find("phi"));
  info.mu_p = prm.number(params::find("mu_p"));
  info.n_snapshots_in_file = run.n_snapshots();
  for (const auto& w : run.warnings()) info.notes.push_back(w);
  if (info.flow == "unknown")
    info.notes.push_back("/parameters@flow missing: treated as inhomogeneous");
}

ParticleMode particle_mode(const RunReader& run, const ProfileOptions& opt, ProfileRunInfo& info) {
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
  return mode;
}

void steady_start(const RunReader& run, const ProfileOptions& opt, const StartInputs& in,
                  ProfileRunInfo& info) {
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
      const auto m = in.migration();
      const auto sg = mser_start(m.time, m.value);
      if (sg.start_time > info.t_start) info.t_start = sg.start_time;
      info.steady_state_reliable = info.steady_state_reliable && sg.reliable;
      info.t_start_method =
          "MSER-5 on /observables/pressure, /observables/mu and the migration amplitude";
    }
  } else {
    // no observables: box P and mu of the frames, and MSER's start on them
    std::vector<double> t, pv, mv;
    in.box_pressure_mu(t, pv, mv);
    const auto sp = mser_start(t, pv), sm = mser_start(t, mv);
    info.t_start = std::max(sp.start_time, sm.start_time);
    info.steady_state_reliable = sp.reliable && sm.reliable;
    info.t_start_method = "MSER-5 on box P and mu from " + in.frames + " (no /observables)";
  }
  if (!info.steady_state_reliable)
    info.notes.push_back(
        "steady state not clearly reached: MSER minimum at the edge of its "
        "search range (run longer, or set --t-start)");
}

std::vector<std::size_t> window_frames(const std::vector<double>& times, const ProfileOptions& opt,
                                       const std::string& noun, ProfileRunInfo& info) {
  info.t_end = opt.t_end;
  std::vector<std::size_t> frames;
  for (std::size_t k = 0; k < times.size(); ++k)
    if (times[k] >= info.t_start && times[k] <= opt.t_end) frames.push_back(k);
  std::vector<std::size_t> chosen;
  for (std::size_t k = 0; k < frames.size(); k += opt.stride) chosen.push_back(frames[k]);
  if (chosen.empty())
    throw InputError("--t-start/--t-end: the time window [" + fmt_g(info.t_start) + ", " +
                     fmt_g(opt.t_end) + "] holds no " + noun + "; the file covers [" +
                     fmt_g(times.front()) + ", " + fmt_g(times.back()) + "]");
  info.n_frames = chosen.size();
  if (std::isfinite(opt.t_end) == false) info.t_end = times[chosen.back()];
  return chosen;
}

// Per bin of a run with walls: 2 = reaches outside the gap, 1 = within one large diameter
// (2 x the largest radius) of a wall plane, 0 = the gap's interior (profiles.hpp).
std::vector<int> wall_regions(const RunReader& run, const SlabGeometry& g) {
  const auto& prm = run.parameters();
  const double yb = prm.number(params::find("y_bottom")), yt = prm.number(params::find("y_top"));
  double amax = 0;
  for (const double a : run.radius()) amax = std::max(amax, a);
  const double w = g.width();
  std::vector<int> region(g.nbins, 0);
  for (std::size_t b = 0; b < g.nbins; ++b) {
    const double lo = static_cast<double>(b) * w, hi = lo + w;
    if (lo < yb - 1e-9 || hi > yt + 1e-9)
      region[b] = 2;
    else if (lo < yb + 2 * amax || hi > yt - 2 * amax)
      region[b] = 1;
  }
  return region;
}

void prepare(ProfileAccumulator& acc, const RunReader& run, const SlabGeometry& g,
             const ProfileOptions& opt) {
  if (run.has_walls() && opt.pressure == PressureMode::uniform)
    acc.use_interior_pressure(wall_regions(run, g));
}

ProfileResult finish(const ProfileAccumulator& acc, const RunReader& run, ProfileRunInfo& info,
                     const ProfileOptions& opt) {
  const auto& prm = run.parameters();
  const double eta = prm.number(params::find("eta"));
  const double a = prm.number(params::find("radius_small"));
  if (acc.alone_fraction() > 0.1)
    info.notes.push_back(std::to_string(static_cast<int>(100 * acc.alone_fraction())) +
                         "% of the particles had no neighbour within +-delta in y, so their du is "
                         "0: raise --delta or use a larger box");
  const double gd = info.homogeneous ? info.shear_rate : std::nan("");
  if (info.homogeneous && !std::isfinite(gd))
    throw InputError(run.filename() + ": simple_shear run without /parameters@shear_rate");
  auto result = acc.result(eta, a, opt.pressure, gd);
  if (run.has_walls()) {
    result.wall_region = wall_regions(run, result.geometry);
    result.walls = wall_record_of_run(run, info.t_start, info.t_end);
    info.notes.push_back(
        "walls: wall particles excluded; /profiles/wall_region marks the bins in a wall layer "
        "(2) and within one large diameter of a wall plane (1); whole-box values are over the "
        "box volume, wall layers included");
    if (result.walls.n_samples == 0)
      info.notes.push_back(
          "walls: no wall_stress_bottom/top or drag_force samples in the window: the "
          "momentum balance against the walls (`balance`) cannot be checked");
    if (opt.pressure == PressureMode::uniform)
      info.notes.push_back(result.pressure_region == "gap interior"
                               ? "walls: the uniform P is the gap interior's (the bins of "
                                 "wall_region 0), not the whole box's"
                               : "walls: no bin of the gap's interior (wall_region 0): the "
                                 "uniform P is the whole box's, diluted by the wall layers");
  }
  return result;
}

}  // namespace profile_steps

namespace {

// The union volume of each rod from one frame (profile::rod_union_volumes).
void rod_volumes(const RunReader& run, const Frame& members, const std::array<double, 3>& box,
                 std::vector<double>& body_volume, std::vector<std::size_t>& members_per_body) {
  body_volume = profile::rod_union_volumes(members.position, run.radius(), run.body(),
                                           run.n_bodies(), box, members_per_body);
}

// The static volumes of the particles: each sphere's, and each rod's union volume.
struct Volumes {
  std::vector<double> sphere, body;
  std::vector<std::size_t> members_per_body;
};

// Runs with walls: the wall particles leave the frame (the profiles are the suspension's);
// per_particle: the binned particles are the spheres (not the rods' centres), so they go too.
void drop_wall_particles(const std::vector<std::int32_t>& wall, bool per_particle,
                         ParticleData& pd) {
  auto keep = [&](std::vector<double>& v, std::size_t width) {
    std::size_t to = 0;
    for (std::size_t i = 0; i < wall.size(); ++i) {
      if (wall[i] != 0) continue;
      for (std::size_t c = 0; c < width; ++c) v[width * to + c] = v[width * i + c];
      ++to;
    }
    v.resize(width * to);
  };
  for (auto* v : {&pd.sphere_y, &pd.sphere_r, &pd.sphere_volume}) keep(*v, 1);
  if (!per_particle) return;
  for (auto* v : {&pd.y, &pd.ux, &pd.uy, &pd.uz, &pd.volume}) keep(*v, 1);
  keep(pd.stress, 9);
}

// One snapshot as the accumulator takes it: member/free-sphere volumes (members carry an
// equal share of their rod's union volume), the particles binned (bodies or spheres), and a
// pressure-imposed run's snapshot scaled onto the mean height.
void frame_data(const RunReader& run, std::size_t k, ParticleMode mode,
                const std::array<double, 3>& box, const Volumes& v, Frame& members, Frame& bodies,
                ParticleData& pd) {
  const auto& rad = run.radius();
  const std::size_t ns = rad.size();
  run.read(k, ParticleSet::spheres, members);
  std::vector<double> vol(ns);
  for (std::size_t i = 0; i < ns; ++i) {
    const auto b = run.body().empty() ? -1 : run.body()[i];
    vol[i] = b < 0 ? v.sphere[i]
                   : v.body[static_cast<std::size_t>(b)] /
                         static_cast<double>(v.members_per_body[static_cast<std::size_t>(b)]);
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
    pd.volume = v.body;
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
  if (run.dynamic_box()) {
    const double scale = box[1] / run.box_height(k);
    for (auto* x : {&pd.y, &pd.sphere_y, &pd.volume, &pd.sphere_volume, &pd.stress})
      for (double& y : *x) y *= scale;
  }
  if (pd.volume.size() != n)
    throw InputError(run.filename() + ": body volumes do not match /particles/bodies");
  if (run.has_walls()) drop_wall_particles(run.wall(), mode != ParticleMode::bodies, pd);
}

}  // namespace

double profile_steps::drag_length_of(const RunReader& run, const std::vector<double>& body_volume,
                                     double a) {
  const auto& rad = run.radius();
  double solid = 0, radii = 0;
  for (std::size_t i = 0; i < rad.size(); ++i) {
    if (run.has_walls() && run.wall()[i] != 0) continue;  // no drag on wall particles
    radii += rad[i];
    if (run.body().empty() || run.body()[i] < 0)
      solid += 4.0 / 3.0 * std::numbers::pi * rad[i] * rad[i] * rad[i];
  }
  for (const double x : body_volume) solid += x;
  return drag_length(solid, radii, a);
}

namespace {

// The profiles from the snapshots.
ProfileResult from_snapshots(const RunReader& run, const ProfileOptions& opt, ParticleMode mode,
                             ProfileRunInfo& info) {
  auto box = run.box();
  if (run.n_snapshots() == 0)
    throw InputError(run.filename() + ": the file holds no complete snapshot");
  StartInputs in;
  in.migration = [&] { return Series{run.snapshot_times(), migration_amplitude(run, box[1])}; };
  in.box_pressure_mu = [&](std::vector<double>& t, std::vector<double>& pv,
                           std::vector<double>& mv) {
    t = run.snapshot_times();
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
  };
  steady_start(run, opt, in, info);
  const std::vector<std::size_t> chosen =
      window_frames(run.snapshot_times(), opt, "snapshot", info);
  // Pressure-imposed runs: the box height changes from snapshot to snapshot. Each snapshot is
  // mapped affinely onto the mean height of the window (y, volumes and stresses scaled by
  // Ly_mean / Ly_k), so that a bin holds the same fraction of the box in every snapshot and
  // its phi and stress are those of the snapshot's own volume.
  if (run.dynamic_box()) {
    double sum = 0;
    for (std::size_t k : chosen) sum += run.box_height(k);
    box[1] = sum / static_cast<double>(chosen.size());
    info.notes.push_back("pressure-imposed run: box height " + fmt_g(box[1]) +
                         " on average over the window; snapshots mapped onto it affinely");
    info.phi_bar = std::nan("");  // the start's phi; the result is the box phi below
  }
  SlabGeometry g{box[0], box[1], box[2], bins_for_width(opt.bin_width, box[1])};
  const auto& rad = run.radius();
  Volumes v;
  v.sphere.resize(rad.size());
  for (std::size_t i = 0; i < rad.size(); ++i)
    v.sphere[i] = 4.0 / 3.0 * std::numbers::pi * rad[i] * rad[i] * rad[i];
  Frame members, bodies;
  if (mode != ParticleMode::spheres) {
    run.read(chosen.front(), ParticleSet::spheres, members);
    rod_volumes(run, members, box, v.body, v.members_per_body);
  }
  ProfileAccumulator acc(g, opt.delta);
  prepare(acc, run, g, opt);
  ParticleData pd;
  for (std::size_t k : chosen) {
    frame_data(run, k, mode, box, v, members, bodies, pd);
    acc.add(pd);
  }
  auto result = finish(acc, run, info, opt);
  const double a = run.parameters().number(params::find("radius_small"));
  result.drag_length = drag_length_of(run, v.body, a);
  return result;
}

}  // namespace

namespace {

// Why the in-run sums cannot give the profiles asked for (empty: they can).
std::string sums_unfit(const ProfileSums& s, const ProfileOptions& opt) {
  if (opt.delta_given && std::abs(opt.delta - s.delta()) > 1e-12 * s.delta())
    return "--delta " + profile_steps::fmt_g(opt.delta) + " differs from their du window " +
           profile_steps::fmt_g(s.delta());
  const std::size_t want = bins_for_width(opt.bin_width, s.box()[1]);
  if (want == 0 || s.nbins() % want != 0)
    return "--bin-width " + profile_steps::fmt_g(opt.bin_width) + " does not merge their " +
           std::to_string(s.nbins()) + " bins";
  return "";
}

}  // namespace

ProfileResult compute_profiles(const RunReader& run, const ProfileOptions& opt,
                               ProfileRunInfo& info) {
  require(opt.stride >= 1, "stride", static_cast<double>(opt.stride), ">= 1");
  // automatic: the sums where they hold more samples than the snapshots (at the same samples
  // both give the same profiles), not for a box whose height changes, where the snapshots
  // are mapped onto the window's mean height and the sums were binned in each sample's own
  // box; nor where the sums cannot give what was asked (another --delta, or a --bin-width
  // whose bin count does not divide theirs) and the file holds snapshots enough for a
  // window: those come from the snapshots, with a note (with fewer, the sums' refusal says
  // what to ask instead).
  std::string unfit;
  bool sums = opt.source == ProfileSource::sums;
  if (opt.source == ProfileSource::automatic && run.has_profile_sums() && !run.dynamic_box()) {
    const ProfileSums s(run);
    unfit = sums_unfit(s, opt);
    constexpr std::size_t kEnoughSnapshots = 10;
    sums = s.samples() > run.n_snapshots() &&
           (unfit.empty() || run.n_snapshots() < kEnoughSnapshots);
  }
  if (opt.source == ProfileSource::sums && !run.has_profile_sums())
    throw InputError("--source sums: " + run.filename() +
                     " has no /observables/profile_sums (the run was made without "
                     "--profile-every); use --source snapshots");
  describe_run(run, info);
  if (!sums && !unfit.empty() && run.n_snapshots() > 0)
    info.notes.push_back("profiles from the snapshots, not the in-run sums: " + unfit);
  const ParticleMode mode = particle_mode(run, opt, info);
  if (opt.stress == StressBinning::line)
    info.notes.push_back(
        "--stress line requested, but run files store per-particle stresses "
        "S_i only, not pair forces: fell back to binning S_i by particle centre "
        "(the library's line_split_stress() takes pair forces when available)");
  info.stress_binning = "centre";
  if (sums) {
    info.data = "in-run sums";
    return profiles_from_sums(run, opt, mode, info);
  }
  info.data = "snapshots";
  return from_snapshots(run, opt, mode, info);
}

}  // namespace densus::analysis
