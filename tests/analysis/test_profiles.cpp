// Coarse-graining on synthetic runs with known fields: phi (both estimators), u_x, gammadot,
// du, stress, P, mu, J, Theta_s; homogeneous whole-box values; rods by body and by member.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>

#include "profile_io.hpp"
#include "profiles.hpp"
#include "run_reader.hpp"
#include "slab_overlap.hpp"
#include "synthetic_run.hpp"
#include "velocity_fluctuation.hpp"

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

Layered make_layered(const std::string& fn, int frames, const std::string& flow = "sinusoidal") {
  Layered L;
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
  opt.particles = ParticleMode::members;
  const auto rm = compute_profiles(rr, opt, info);
  EXPECT_NEAR(rm.n.value[0], 4, 1e-12);
  EXPECT_NEAR(rm.phi.value[0], 2 * vu / vb, 1e-12);
  EXPECT_NEAR(rm.P_local.value[1], 4.0 / vb, 1e-12);
}
