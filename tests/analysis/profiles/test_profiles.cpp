// Coarse-graining on synthetic runs with known fields: phi (both estimators), u_x, gammadot,
// du, stress, P, mu, J, Theta_s; homogeneous whole-box values; rods by body and by member.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>

#include "core/error.hpp"
#include "core/steady_state.hpp"
#include "h5/h5.hpp"
#include "profiles/profile_average.hpp"
#include "profiles/profile_io.hpp"
#include "profiles/profiles.hpp"
#include "profiles/run_reader.hpp"
#include "profiles/slab_overlap.hpp"
#include "profiles/velocity_fluctuation.hpp"
#include "synthetic_run.hpp"

using namespace densus::analysis;
using densus::testing::SyntheticFrame;
using densus::testing::SyntheticRun;
using densus::testing::SyntheticWriter;

namespace {
// per process: other checkouts on the same machine run these tests at the same time, and a
// shared name let one test read another's half-written file (seen as a flaky failure)
std::string tmp(const std::string& n) {
  return (std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_" + n)).string();
}

// Layered configuration: in bin b (width 1, Ly = 10) there are 2*(1 + b % 3) particles of
// radius 0.3 at y = b + 0.5, with u_x = U0 sin(2 pi y / Ly), (u_y, u_z) = +-(v, w) in pairs,
// and per-particle stress S with S_xx = S_yy = S_zz = -p, S_xy = s.
struct Layered {
  SyntheticRun run;
  std::vector<int> count;
  double U0 = 0.3, v = 0.02, w = 0.01, p = 2.0, s = 0.5, r = 0.3;
  SyntheticFrame frame(double t) const {
    SyntheticFrame f;
    f.time = t;
    for (int b = 0; b < 10; ++b)
      for (int k = 0; k < count[static_cast<std::size_t>(b)]; ++k) {
        const double y = b + 0.5;
        f.position.insert(f.position.end(), {0.5 + 0.9 * k, y, 1.0 + 0.3 * (k % 2)});
        const double sg = k % 2 ? -1.0 : 1.0;
        f.velocity.insert(f.velocity.end(),
                          {U0 * std::sin(2 * std::numbers::pi * y / 10), sg * v, sg * w});
        f.stress.insert(f.stress.end(), {-p, s, 0, s, -p, 0, 0, 0, -p});
      }
    return f;
  }
};

Layered make_layered(const std::string& fn, int frames, const std::string& flow = "sinusoidal",
                     double U0 = 0.3) {
  Layered L;
  L.U0 = U0;
  L.run.flow = flow;
  L.run.shear_rate = flow == "simple_shear" ? 0.01 : 0.0;
  for (int b = 0; b < 10; ++b) L.count.push_back(2 * (1 + b % 3));
  int n = 0;
  for (int c : L.count) n += c;
  L.run.radius.assign(static_cast<std::size_t>(n), L.r);
  SyntheticWriter w(fn, L.run);
  for (int k = 0; k < frames; ++k) w.append_frame(L.frame(k));
  return L;
}
}  // namespace

TEST(Profiles, KnownFieldsGiveExactProfiles) {
  const auto fn = tmp("densus_an_layered.h5");
  const auto L = make_layered(fn, 6);
  RunReader run(fn);
  ProfileOptions opt;
  opt.t_start = 0.0;
  ProfileRunInfo info;
  const auto r = compute_profiles(run, opt, info);
  ASSERT_EQ(r.geometry.nbins, 10u);
  EXPECT_EQ(info.n_frames, 6u);
  const double vb = 4 * 1 * 4, vs = 4.0 / 3.0 * std::numbers::pi * L.r * L.r * L.r;
  double ntot = 0;
  for (int c : L.count) ntot += c;
  const double Pbox = ntot * L.p / (4 * 10 * 4);
  EXPECT_NEAR(r.box.P, Pbox, 1e-12);
  for (std::size_t b = 0; b < 10; ++b) {
    const double n = L.count[b], bb = static_cast<double>(b);
    EXPECT_NEAR(r.n.value[b], n, 1e-12);
    EXPECT_NEAR(r.phi.value[b], n * vs / vb, 1e-12);
    EXPECT_NEAR(r.phi_overlap.value[b], n * vs / vb, 1e-12);  // spheres inside their bin
    const double ux = L.U0 * std::sin(2 * std::numbers::pi * (bb + 0.5) / 10);
    EXPECT_NEAR(r.ux.value[b], ux, 1e-12);
    const double up = L.U0 * std::sin(2 * std::numbers::pi * (bb + 1.5) / 10);
    const double dn = L.U0 * std::sin(2 * std::numbers::pi * (bb - 0.5) / 10);
    EXPECT_NEAR(r.gammadot.value[b], (up - dn) / 2, 1e-12);
    EXPECT_NEAR(r.du.value[b], std::hypot(L.v, L.w), 1e-12);
    EXPECT_NEAR(r.P_local.value[b], n * L.p / vb, 1e-12);
    EXPECT_NEAR(r.P.value[b], Pbox, 1e-12);  // uniform pressure (paper)
    EXPECT_NEAR(r.sigma[9 * b + 1], n * L.s / vb, 1e-12);
    EXPECT_NEAR(r.mu.value[b], n * L.s / vb / Pbox, 1e-12);
    EXPECT_NEAR(r.J.value[b], std::abs(up - dn) / 2 / Pbox, 1e-12);
    EXPECT_NEAR(r.theta.value[b], std::hypot(L.v, L.w) / Pbox, 1e-12);
    EXPECT_NEAR(r.phi.error[b], 0.0, 1e-12);  // identical frames: no fluctuation
  }
  // local pressure mode: mu = s/p in every bin
  opt.pressure = PressureMode::local;
  const auto rl = compute_profiles(run, opt, info);
  for (std::size_t b = 0; b < 10; ++b) EXPECT_NEAR(rl.mu.value[b], L.s / L.p, 1e-12);
  // round trip through the profile file
  write_profiles_h5(tmp("densus_an_layered.profiles.h5"), r, info);
  ProfileResult back;
  ProfileRunInfo binfo;
  read_profiles_h5(tmp("densus_an_layered.profiles.h5"), back, binfo);
  EXPECT_EQ(back.J.value, r.J.value);
  EXPECT_EQ(binfo.flow, "sinusoidal");
  // l_d from the radii (all 0.3 here: <a^3>/(a^2 <a>) = 0.09 with a = 1), kept in the file;
  // a file without it reads as NaN with a note saying so
  EXPECT_NEAR(r.drag_length, 0.09, 1e-12);
  EXPECT_NEAR(back.drag_length, 0.09, 1e-12);
  {
    densus::h5::File f(tmp("densus_an_layered.profiles.h5"), densus::h5::File::Mode::read_write);
    H5Adelete(f.root().id(), "drag_length");
  }
  read_profiles_h5(tmp("densus_an_layered.profiles.h5"), back, binfo);
  EXPECT_TRUE(std::isnan(back.drag_length));
  EXPECT_NE(std::find(binfo.notes.begin(), binfo.notes.end(), std::string(kNoDragLength)),
            binfo.notes.end());
}

TEST(Profiles, HomogeneousRunGivesWholeBoxValues) {
  const auto fn = tmp("densus_an_homog.h5");
  const auto L = make_layered(fn, 4, "simple_shear");
  RunReader run(fn);
  ProfileOptions opt;
  opt.t_start = 0.0;
  ProfileRunInfo info;
  const auto r = compute_profiles(run, opt, info);
  double ntot = 0;
  for (int c : L.count) ntot += c;
  const double V = 160, Pbox = ntot * L.p / V;
  EXPECT_TRUE(info.homogeneous);
  EXPECT_NEAR(r.box.phi, ntot * 4.0 / 3.0 * std::numbers::pi * std::pow(L.r, 3) / V, 1e-12);
  EXPECT_NEAR(r.box.J, 0.01 / Pbox, 1e-12);
  EXPECT_NEAR(r.box.mu, L.s / L.p, 1e-12);
  EXPECT_NEAR(r.box.theta, std::hypot(L.v, L.w) / Pbox, 1e-12);
}

TEST(Profiles, SlabOverlapIsExact) {
  const double r = 0.5, V = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  EXPECT_NEAR(sphere_slab_volume(1.0, r, 0.0, 1.0), V / 2, 1e-14);
  EXPECT_NEAR(sphere_slab_volume(1.0, r, -5, 5), V, 1e-14);
  // cap of height h: pi h^2 (3r - h)/3
  const double h = 0.2;
  EXPECT_NEAR(sphere_slab_volume(0.0, r, r - h, 10), std::numbers::pi * h * h * (3 * r - h) / 3,
              1e-14);
  // periodic: a sphere at y = 0.1 in 10 bins of width 1 puts its lower cap into bin 9
  std::vector<double> bins(10, 0.0);
  add_sphere_to_bins(0.1, r, 10.0, 10, 1.0, bins);
  const double cap = std::numbers::pi * 0.4 * 0.4 * (3 * r - 0.4) / 3;
  EXPECT_NEAR(bins[9], cap, 1e-14);
  EXPECT_NEAR(bins[0], V - cap, 1e-14);
  double sum = 0;
  for (double v : bins) sum += v;
  EXPECT_NEAR(sum, V, 1e-14);
}

TEST(Profiles, VelocityFluctuationMatchesBruteForce) {
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> U(0, 1);
  const std::size_t n = 400;
  const double ly = 7, delta = 0.3;
  std::vector<double> y(n), uy(n), uz(n);
  for (std::size_t i = 0; i < n; ++i) {
    y[i] = ly * U(gen);
    uy[i] = U(gen) - 0.5;
    uz[i] = 2 * U(gen);
  }
  const auto du = velocity_fluctuation(y, uy, uz, ly, delta);
  for (std::size_t i = 0; i < n; ++i) {
    double my = 0, mz = 0, c = 0;
    for (std::size_t j = 0; j < n; ++j) {
      double d = std::abs(y[j] - y[i]);
      d = std::min(d, ly - d);
      if (d <= delta) {
        my += uy[j];
        mz += uz[j];
        ++c;
      }
    }
    EXPECT_NEAR(du[i], std::hypot(uy[i] - my / c, uz[i] - mz / c), 1e-12);
  }
}

TEST(Profiles, RodsByBodyAndByMember) {
  // 4 dimers (two spheres radius 1, spacing 1) lying along x at y = 2.5, 2.5, 7.5, 7.5
  SyntheticRun run;
  run.lx = 10;
  run.ly = 10;
  run.lz = 10;
  run.radius.assign(8, 1.0);
  run.body = {0, 0, 1, 1, 2, 2, 3, 3};
  SyntheticFrame f, fb;
  const double ys[4] = {2.5, 2.5, 7.5, 7.5}, zs[4] = {2, 7, 2, 7};
  for (int b = 0; b < 4; ++b) {
    for (int m = 0; m < 2; ++m) {
      f.position.insert(f.position.end(), {4.0 + m, ys[b], zs[b]});
      f.velocity.insert(f.velocity.end(), {0.1 * b, 0, 0});
      f.stress.insert(f.stress.end(), {-1, 0, 0, 0, -1, 0, 0, 0, -1});
    }
    fb.position.insert(fb.position.end(), {4.5, ys[b], zs[b]});
    fb.velocity.insert(fb.velocity.end(), {0.1 * b, 0, 0});
    fb.stress.insert(fb.stress.end(), {-2, 0, 0, 0, -2, 0, 0, 0, -2});
  }
  const auto fn = tmp("densus_an_rods.h5");
  {
    SyntheticWriter w(fn, run);
    w.append_frame(f, &fb);
    w.append_frame(f, &fb);
  }
  RunReader rr(fn);
  ASSERT_TRUE(rr.has_bodies());
  ProfileOptions opt;
  opt.t_start = 0.0;
  opt.bin_width = 5;
  ProfileRunInfo info;
  const auto rb = compute_profiles(rr, opt, info);
  EXPECT_EQ(info.particles, "bodies");
  // union volume of two unit spheres one radius apart: 2 V - lens(d = 1)
  const double V1 = 4.0 / 3.0 * std::numbers::pi, lens = std::numbers::pi * 1 * 1 * (1 + 4) / 12;
  const double vu = 2 * V1 - lens * 1.0;  // pi (2r-d)^2 (d^2 + 4 d r)/(12 d) at r = 1, d = 1
  const double vb = 10 * 5 * 10;
  EXPECT_NEAR(rb.phi.value[0], 2 * vu / vb, 1e-12);
  EXPECT_NEAR(rb.phi_overlap.value[0], 2 * vu / vb, 1e-12);
  EXPECT_NEAR(rb.n.value[0], 2, 1e-12);
  EXPECT_NEAR(rb.ux.value[1], 0.25, 1e-12);
  // l_d: union volume over the drag of both members, 3 vu / (4 pi 2) = 27/32 (AR 1.5)
  EXPECT_NEAR(rb.drag_length, 27.0 / 32, 1e-12);
  opt.particles = ParticleMode::members;
  const auto rm = compute_profiles(rr, opt, info);
  EXPECT_NEAR(rm.n.value[0], 4, 1e-12);
  EXPECT_NEAR(rm.phi.value[0], 2 * vu / vb, 1e-12);
  EXPECT_NEAR(rm.P_local.value[1], 4.0 / vb, 1e-12);
}

TEST(Profiles, SteadyStateWaitsForMigration) {
  // P and mu are steady from the start, but the particles only gather into layers (density
  // 1 + 0.8 cos(4 pi y/Ly), two layers as in the Kolmogorov flow's migration) from frame 60
  // on: the window must start there, not at P's and mu's start
  SyntheticRun run;
  run.ly = 32;  // slabs of 4, a quarter of the layers' period
  const std::size_t n = 600;
  run.radius.assign(n, 0.5);
  const auto fn = tmp("densus_an_migration.h5");
  std::mt19937 g(11);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> z(0, 1);
  {
    SyntheticWriter w(fn, run);
    for (int k = 0; k < 200; ++k) {
      SyntheticFrame f;
      f.time = k;
      for (std::size_t i = 0; i < n; ++i) {
        double y = run.ly * u(g);
        if (k >= 60)  // rejection sampling of the layered density
          while (u(g) * 1.8 > 1 + 0.8 * std::cos(4 * std::numbers::pi * y / run.ly))
            y = run.ly * u(g);
        f.position.insert(f.position.end(), {run.lx * u(g), y, run.lz * u(g)});
        f.velocity.insert(f.velocity.end(), {0.01 * z(g), 0.01 * z(g), 0.01 * z(g)});
        const double p = 1 + 0.05 * z(g), sxy = 0.3 + 0.02 * z(g);
        f.stress.insert(f.stress.end(), {-p, sxy, 0, sxy, -p, 0, 0, 0, -p});
      }
      w.append_frame(f);
    }
  }
  RunReader rr(fn);
  const auto m = migration_amplitude(rr, run.ly);
  ASSERT_EQ(m.size(), 200u);
  double before = 0, after = 0;
  for (std::size_t k = 0; k < 60; ++k) before += m[k] / 60;
  for (std::size_t k = 60; k < 200; ++k) after += m[k] / 140;
  EXPECT_GT(after, 2 * before);
  // P and mu alone: a start near 0
  const auto P = rr.observable("pressure"), mu = rr.observable("mu");
  EXPECT_LT(
      std::max(mser_start(P.time, P.value).start_time, mser_start(mu.time, mu.value).start_time),
      30.0);
  ProfileOptions opt;
  ProfileRunInfo info;
  (void)compute_profiles(rr, opt, info);
  EXPECT_GE(info.t_start, 55.0);
  EXPECT_LE(info.t_start, 80.0);
  EXPECT_TRUE(info.steady_state_reliable);
  EXPECT_NE(info.t_start_method.find("migration amplitude"), std::string::npos);
}

// ---- averages over runs (seeds) of one state point: profile_average.hpp ----

namespace {
// n spheres of radius 0.5 at random places in 4 x 10 x 4 (new places every frame), u_x =
// U0 sin(2 pi y/Ly) plus noise, noisy stresses: a run whose bins fluctuate.
std::string noisy_run(const std::string& name, std::size_t n, int frames, unsigned seed,
                      double U0) {
  SyntheticRun run;
  run.radius.assign(n, 0.5);
  const auto fn = tmp(name);
  std::mt19937 g(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> z(0, 1);
  SyntheticWriter w(fn, run);
  for (int k = 0; k < frames; ++k) {
    SyntheticFrame f;
    f.time = k;
    for (std::size_t i = 0; i < n; ++i) {
      const double y = 10 * u(g);
      f.position.insert(f.position.end(), {4 * u(g), y, 4 * u(g)});
      f.velocity.insert(
          f.velocity.end(),
          {U0 * std::sin(2 * std::numbers::pi * y / 10) + 0.01 * z(g), 0.01 * z(g), 0.01 * z(g)});
      const double sxy = 0.2 + 0.05 * z(g);
      f.stress.insert(f.stress.end(),
                      {-1 + 0.1 * z(g), sxy, 0, sxy, -1 + 0.1 * z(g), 0, 0, 0, -1 + 0.1 * z(g)});
    }
    w.append_frame(f);
  }
  return fn;
}

ProfileInput profile_of(const std::string& fn) {
  RunReader run(fn);
  ProfileOptions opt;
  opt.t_start = 0.0;
  ProfileInput in;
  in.result = compute_profiles(run, opt, in.info);
  return in;
}

ProfileInput layered_profile(const std::string& name, double U0,
                             const std::string& flow = "sinusoidal") {
  make_layered(tmp(name), 5, flow, U0);
  return profile_of(tmp(name));
}

const Column ProfileResult::*const kAllColumns[] = {
    &ProfileResult::n,        &ProfileResult::phi, &ProfileResult::phi_overlap, &ProfileResult::ux,
    &ProfileResult::gammadot, &ProfileResult::du,  &ProfileResult::P_local,     &ProfileResult::P,
    &ProfileResult::mu,       &ProfileResult::J,   &ProfileResult::theta};
}  // namespace

TEST(ProfileAverage, ARunAveragedWithItselfIsThatRun) {
  const auto a = profile_of(noisy_run("densus_avg_self.h5", 60, 12, 7, 0.2));
  ProfileRunInfo info;
  const auto r = average_profiles({a, a}, info);
  ASSERT_EQ(r.geometry.nbins, a.result.geometry.nbins);
  EXPECT_EQ(r.n_frames, 2 * a.result.n_frames);
  EXPECT_EQ(info.averaged_from.size(), 2u);
  for (const auto col : kAllColumns)
    for (std::size_t b = 0; b < r.y.size(); ++b) {
      const double v = (a.result.*col).value[b], e = (a.result.*col).error[b];
      EXPECT_NEAR((r.*col).value[b], v, 1e-12 * (1 + std::abs(v)));
      // two independent samples of the same values: no spread, block errors / sqrt 2
      // (P, uniform, is the box value in every bin)
      EXPECT_NEAR((r.*col).error[b], e / std::sqrt(2.0), 1e-12 * (1 + e));
    }
  for (std::size_t q = 0; q < 9 * r.y.size(); ++q)
    EXPECT_NEAR(r.sigma[q], a.result.sigma[q], 1e-12);
  EXPECT_NEAR(r.box.phi, a.result.box.phi, 1e-14);
  EXPECT_NEAR(r.box.P, a.result.box.P, 1e-12);
  EXPECT_NEAR(r.box.mu, a.result.box.mu, 1e-12);
  EXPECT_NEAR(r.box.theta, a.result.box.theta, 1e-12);
  EXPECT_NEAR(r.box.P_err, a.result.box.P_err / std::sqrt(2.0), 1e-12);
}

TEST(ProfileAverage, ConservesMass) {
  // runs of different particle numbers and lengths: the averaged phi profile holds the
  // averaged solid volume, n the averaged particle number
  const auto a = profile_of(noisy_run("densus_avg_m1.h5", 60, 8, 1, 0.2));
  const auto b = profile_of(noisy_run("densus_avg_m2.h5", 75, 4, 2, 0.25));
  ProfileRunInfo info;
  const auto r = average_profiles({a, b}, info);
  const double wa = 8, wb = 4;
  const double phi_box = (wa * a.result.box.phi + wb * b.result.box.phi) / (wa + wb);
  EXPECT_NEAR(r.box.phi, phi_box, 1e-14);
  double sum_ov = 0, sum_c = 0, sum_n = 0;
  for (std::size_t k = 0; k < r.y.size(); ++k) {
    sum_ov += r.phi_overlap.value[k];
    sum_c += r.phi.value[k];
    sum_n += r.n.value[k];
  }
  const double nb = static_cast<double>(r.y.size());
  EXPECT_NEAR(sum_ov / nb, phi_box, 1e-13);  // exact overlap: every sphere's volume counted once
  EXPECT_NEAR(sum_c / nb, phi_box, 1e-13);   // by centre: every sphere in one bin
  EXPECT_NEAR(sum_n, (wa * 60 + wb * 75) / (wa + wb), 1e-11);
  EXPECT_EQ(info.n_frames, 12u);
  EXPECT_NE(info.source.find("mean of 2 runs"), std::string::npos);
  // derived columns from the averaged ones, as for one run of the pooled snapshots
  for (std::size_t k = 0; k < r.y.size(); ++k) {
    EXPECT_NEAR(r.mu.value[k], r.sigma[9 * k + 1] / r.box.P, 1e-12);
    EXPECT_NEAR(r.J.value[k], std::abs(r.gammadot.value[k]) / r.box.P, 1e-12);
    EXPECT_NEAR(r.theta.value[k], r.du.value[k] / r.box.P, 1e-12);
    const double na = a.result.n.value[k] * wa, nbb = b.result.n.value[k] * wb;
    EXPECT_NEAR(r.ux.value[k],
                (na * a.result.ux.value[k] + nbb * b.result.ux.value[k]) / (na + nbb), 1e-12);
  }
  // the average survives the profile file (and is marked as one)
  const auto fn = tmp("densus_avg_m.profiles.h5");
  write_profiles_h5(fn, r, info);
  ProfileResult back;
  ProfileRunInfo binfo;
  read_profiles_h5(fn, back, binfo);
  EXPECT_EQ(back.phi_overlap.value, r.phi_overlap.value);
  EXPECT_EQ(back.J.error, r.J.error);
  EXPECT_EQ(binfo.n_frames, 12u);
  // averaging the runs' profile files gives the same as averaging them in memory (the box
  // stress, from which the box P and mu follow, is read back too)
  ProfileInput fa, fb;
  write_profiles_h5(tmp("densus_avg_m1.profiles.h5"), a.result, a.info);
  write_profiles_h5(tmp("densus_avg_m2.profiles.h5"), b.result, b.info);
  read_profiles_h5(tmp("densus_avg_m1.profiles.h5"), fa.result, fa.info);
  read_profiles_h5(tmp("densus_avg_m2.profiles.h5"), fb.result, fb.info);
  ProfileRunInfo finfo;
  const auto rf = average_profiles({fa, fb}, finfo);
  EXPECT_NEAR(rf.box.P, r.box.P, 1e-12);
  EXPECT_GT(rf.box.P, 0);
  EXPECT_NEAR(rf.box.mu, r.box.mu, 1e-12);
  EXPECT_EQ(finfo.n_snapshots_in_file, info.n_snapshots_in_file);
  for (std::size_t k = 0; k < r.y.size(); ++k) {
    EXPECT_NEAR(rf.J.value[k], r.J.value[k], 1e-12);
    EXPECT_NEAR(rf.mu.value[k], r.mu.value[k], 1e-12);
  }
}

TEST(ProfileAverage, ErrorIsTheLargerOfBlockErrorAndSeedSpread) {
  // steady layered runs (block errors 0) that differ in U0: the error of u_x is the spread
  const auto a = layered_profile("densus_avg_l1.h5", 0.3);
  const auto b = layered_profile("densus_avg_l2.h5", 0.4);
  ProfileRunInfo info;
  const auto r = average_profiles({a, b}, info);
  for (std::size_t k = 0; k < r.y.size(); ++k) {
    const double ua = a.result.ux.value[k], ub = b.result.ux.value[k];
    EXPECT_NEAR(r.ux.value[k], (ua + ub) / 2, 1e-14);
    EXPECT_NEAR(r.ux.error[k], std::abs(ua - ub) / 2, 1e-14);  // s / sqrt(K), K = 2
    EXPECT_NEAR(r.phi.error[k], 0.0, 1e-14);                   // same layers: no spread
  }
  // noisy runs of one state point: never below the block error
  const auto c = profile_of(noisy_run("densus_avg_n1.h5", 60, 10, 3, 0.2));
  const auto d = profile_of(noisy_run("densus_avg_n2.h5", 60, 10, 4, 0.2));
  const auto s = average_profiles({c, d}, info);
  for (std::size_t k = 0; k < s.y.size(); ++k) {
    const double blk = std::hypot(c.result.phi.error[k], d.result.phi.error[k]) / 2;
    const double spr = std::abs(c.result.phi.value[k] - d.result.phi.value[k]) / 2;
    EXPECT_NEAR(s.phi.error[k], std::max(blk, spr), 1e-14);
  }
}

TEST(ProfileAverage, RefusesRunsOfDifferentStatePoints) {
  const auto a = profile_of(noisy_run("densus_avg_r1.h5", 40, 4, 5, 0.2));
  auto b = a;
  b.info.source = "other.h5";
  b.info.kappa = 0.2;
  ProfileRunInfo info;
  try {
    (void)average_profiles({a, b}, info);
    FAIL() << "different kappa averaged";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("other.h5 cannot be averaged"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("kappa"), std::string::npos);
  }
  const auto h = layered_profile("densus_avg_h.h5", 0.3, "simple_shear");
  EXPECT_THROW((void)average_profiles({a, h}, info), InputError);
  RunReader run(tmp("densus_avg_r1.h5"));
  ProfileOptions opt;
  opt.t_start = 0.0;
  opt.bin_width = 2;
  ProfileInput wide;
  wide.result = compute_profiles(run, opt, wide.info);
  EXPECT_THROW((void)average_profiles({a, wide}, info), InputError);  // 5 bins, not 10
  EXPECT_THROW((void)average_profiles({}, info), InputError);
}
