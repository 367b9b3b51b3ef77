// The wall-bounded prediction end to end (pipeline.hpp): the geometry read from the run file
// behind --measured, the bins across the gap, and the RMS errors over all bins and without the
// near-wall ones, on a synthetic Couette profile that is the exact solution away from the
// walls and off by a known amount in the layers next to them.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "h5/h5.hpp"
#include "output/figures.hpp"
#include "output/prediction_results.hpp"
#include "predict/pipeline.hpp"
#include "profiles/profile_io.hpp"
#include "test_relations.hpp"

using namespace densus::analysis;

namespace {
const double kLy = 40, kYb = 4.2, kYt = 35.8, kV = 0.05, kPhi = 0.58;

std::string temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("densus_wallpred_" + name)).string();
}

// A run file with only what predict reads of a wall-bounded run: /parameters, and the walls'
// shear stresses at t = 0..4, 1 + k + shift on the bottom wall and -(k + shift) on the top.
std::string write_run_file(const std::string& name = "run.h5", double shift = 0, double y_top = kYt,
                           double phi_gap = kPhi) {
  const std::string f = temp(name);
  densus::h5::File file(f, densus::h5::File::Mode::create);
  const auto p = file.root().create_group("parameters");
  p.set_attr("flow", "couette");
  p.set_attr("walls", "couette");
  p.set_attr("y_bottom", kYb);
  p.set_attr("y_top", y_top);
  p.set_attr("wall_speed", kV);
  p.set_attr("phi_gap", phi_gap);
  p.set_attr("Ly", kLy);
  // the profile's window [1, 3] averages 2..4 and -1..-3 (shift 0)
  const auto obs = file.root().create_group("observables");
  const auto tb = densus::h5::TimeSeries::create<double>(obs, "wall_stress_bottom", {3});
  const auto tt = densus::h5::TimeSeries::create<double>(obs, "wall_stress_top", {3});
  for (int k = 0; k <= 4; ++k) {
    const double vb[3] = {1.0 + k + shift, 0, 0}, vt[3] = {-1.0 * k - shift, 0, 0};
    tb.append(k, k, vb);
    tt.append(k, k, vt);
  }
  return f;
}

Closure closure() {
  return Closure(test::relations_for_test(), System::spheres, ClosureMode::f1b, 0.6);
}

// 40 bins of width 1: the closure's state at phi 0.58 and u = U in the gap; phi 0.05 lower
// in the measured bins within 1.5 of a wall plane and inside the walls. With `seeds`, the
// profile is their average, each run over its own window (`windows`: t_start, t_end pairs).
// With `record`, the profile carries its walls (/walls, as `profiles` writes for a
// wall-bounded run) and its source is a seed average's, no run file.
std::string write_profile(const std::string& run, const std::vector<std::string>& seeds = {},
                          const std::vector<double>& windows = {}, bool record = false) {
  ProfileResult r;
  r.geometry = {10, kLy, 10, 40};
  double J, mu, th;
  closure().eval(kPhi, J, mu, th);
  const double P = 2 * kV / (kYt - kYb) / J;  // the Couette solution's, eta = 1
  Column* cols[] = {&r.n,       &r.phi, &r.phi_overlap, &r.ux, &r.gammadot, &r.du,
                    &r.P_local, &r.P,   &r.mu,          &r.J,  &r.theta};
  for (auto* c : cols) c->value.assign(40, 0.0), c->error.assign(40, 0.01);
  r.sigma.assign(9 * 40, 0.0);
  r.sigma_err.assign(9 * 40, 0.0);
  for (std::size_t k = 0; k < 40; ++k) {
    const double y = static_cast<double>(k) + 0.5;
    r.y.push_back(y);
    const bool near = y - kYb < 1.5 || kYt - y < 1.5;
    r.phi.value[k] = r.phi_overlap.value[k] = near ? kPhi - 0.05 : kPhi;
    const double s = std::clamp((y - kYb) / (kYt - kYb), 0.0, 1.0);
    r.ux.value[k] = kV * (2 * s - 1);
    r.J.value[k] = J;
    r.mu.value[k] = mu;
    r.theta.value[k] = th;
    r.P_local.value[k] = r.P.value[k] = P;
  }
  r.box.phi = kPhi * (kYt - kYb) / kLy;
  r.box.P = P;
  if (record) {
    r.walls.on = true;
    r.walls.flow = "couette";
    r.walls.y_bottom = kYb;
    r.walls.y_top = kYt;
    r.walls.v_bottom = -kV;
    r.walls.v_top = kV;
    r.walls.n_samples = 3;
    r.walls.bottom.value = {2.5, 0, 0};
    r.walls.top.value = {-1.5, 0, 0};
  }
  ProfileRunInfo info;
  info.source = record ? "mean of 2 runs (a.h5, b.h5)" : run;
  info.flow = "couette";
  info.t_start = 1;
  info.t_end = 3;
  info.averaged_from = seeds;
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    info.averaged_t_start.push_back(windows.at(2 * k));
    info.averaged_t_end.push_back(windows.at(2 * k + 1));
    info.averaged_n_frames.push_back(10);
  }
  if (!seeds.empty()) info.source = "mean of " + std::to_string(seeds.size()) + " runs";
  const std::string f = temp(seeds.empty() ? "prof.h5" : "prof_avg.h5");
  write_profiles_h5(f, r, info);
  return f;
}

std::vector<Point> points_of(const Closure& cl) {
  std::vector<Point> pts;
  for (int k = 0; k <= 18; ++k) {
    Point p;
    p.phi = 0.45 + 0.01 * k;
    cl.eval(p.phi, p.J, p.mu, p.theta);
    p.homogeneous = k % 2 == 0;
    p.set = k % 3;
    pts.push_back(p);
  }
  return pts;
}

PredictOptions options(const std::string& measured) {
  PredictOptions o;
  o.relations = "test relations";
  o.measured = measured;
  o.closure = "f1b";
  o.calibrate = "no";
  o.bands = 0;
  o.drag_length = 1;
  return o;
}

PredictRelations relations() {
  PredictRelations rel;
  rel.laws = test::relations_for_test();
  rel.phi_JH = 0.6;
  rel.points = points_of(closure());
  return rel;
}
}  // namespace

TEST(PredictWallsPipeline, GeometryFromTheRunAndRmsWithoutTheNearWallBins) {
  const auto prof = write_profile(write_run_file());
  const auto out = run_prediction(relations(), options(prof));
  const auto& w = out.walls;
  ASSERT_TRUE(w.on);
  EXPECT_EQ(w.flow, "couette");
  EXPECT_DOUBLE_EQ(w.y_bottom, kYb);
  EXPECT_DOUBLE_EQ(w.v_top, kV);
  EXPECT_DOUBLE_EQ(out.phi_bar, kPhi);  // the run's phi_gap, not the whole box's
  const auto& r = out.result;
  ASSERT_EQ(r.y.size(), 32u);  // round(31.6 / 1): bins as wide as the measured ones
  EXPECT_NEAR(r.y.front(), kYb + 31.6 / 64, 1e-12);
  // bins within 2.8 of a wall plane: centres below 7.0 or above 33.0, three at each wall
  std::size_t near = 0;
  for (double v : w.near_wall) near += v != 0;
  EXPECT_EQ(near, 6u);
  EXPECT_EQ(w.n_core, 26u);
  // away from the walls the prediction is the measured profile; with them phi is off
  EXPECT_LT(w.rms_abs_phi, 1e-9);
  EXPECT_LT(w.rms_J, 1e-6);
  EXPECT_LT(w.rms_mu, 1e-9);
  EXPECT_LT(w.rms_abs_u, 1e-9);
  EXPECT_GT(out.rms_abs_phi, 0.01);
  EXPECT_NEAR(r.wall_stress_bottom, -r.wall_stress_top, 1e-12);
  EXPECT_DOUBLE_EQ(w.measured_tau_bottom, 3.0);
  EXPECT_DOUBLE_EQ(w.measured_tau_top, -2.0);
  // the result files keep the walls: read back, and said in the text
  const std::string text = write_prediction_files(temp("pred"), out);
  EXPECT_NE(text.find("away from the walls (26 of 32 bins"), std::string::npos) << text;
  EXPECT_NE(text.find("wall shear stresses"), std::string::npos) << text;
  const auto back = read_prediction_h5(temp("pred") + ".h5");
  ASSERT_TRUE(back.walls.on);
  EXPECT_EQ(back.walls.n_core, 26u);
  EXPECT_DOUBLE_EQ(back.walls.rms_abs_phi, w.rms_abs_phi);
  EXPECT_DOUBLE_EQ(back.result.wall_stress_top, r.wall_stress_top);
  EXPECT_EQ(back.result.u, r.u);
  EXPECT_EQ(back.walls.near_wall, w.near_wall);
  // the figure: a velocity panel, guides at the walls and the near-wall layers' edges
  const auto fig = figure_prediction(back);
  ASSERT_EQ(fig.panels.size(), 5u);
  EXPECT_EQ(fig.panels[0].vlines, (std::vector<double>{kYb, kYb + 2.8, kYt - 2.8, kYt}));
  EXPECT_NE(fig.panels[4].title.find("u_x"), std::string::npos);
}

TEST(PredictWallsPipeline, GeometryAndWallStressesFromTheProfilesWalls) {
  const auto prof = write_profile("", {}, {}, true);
  const auto out = run_prediction(relations(), options(prof));
  const auto& w = out.walls;
  ASSERT_TRUE(w.on);
  EXPECT_EQ(w.flow, "couette");
  EXPECT_EQ(w.source, prof + " /walls");
  EXPECT_DOUBLE_EQ(w.y_top, kYt);
  EXPECT_DOUBLE_EQ(w.v_bottom, -kV);
  EXPECT_NEAR(out.phi_bar, kPhi, 1e-12);  // the gap's phi from the box's suspension volume
  EXPECT_EQ(out.result.y.size(), 32u);
  EXPECT_LT(w.rms_abs_phi, 1e-9);
  EXPECT_DOUBLE_EQ(w.measured_tau_bottom, 2.5);
  EXPECT_DOUBLE_EQ(w.measured_tau_top, -1.5);
}

// A seed average of two runs: the geometry from the runs (their phi_gap averaged), the
// measured wall stresses the mean of each run's own window; runs of other walls refused.
TEST(PredictWallsPipeline, SeedAverageReadsItsRunsAndAveragesTheirWallStresses) {
  const auto a = write_run_file("seed1.h5", 0, kYt, 0.58);
  const auto b = write_run_file("seed2.h5", 2, kYt, 0.56);
  // a over [1, 3]: 3 and -2; b over [0, 2]: 4 and -3
  const auto out = run_prediction(relations(), options(write_profile("", {a, b}, {1, 3, 0, 2})));
  ASSERT_TRUE(out.walls.on);
  EXPECT_DOUBLE_EQ(out.walls.y_top, kYt);
  EXPECT_NEAR(out.phi_bar, 0.57, 1e-12);
  EXPECT_DOUBLE_EQ(out.walls.measured_tau_bottom, 3.5);
  EXPECT_DOUBLE_EQ(out.walls.measured_tau_top, -2.5);
  EXPECT_NE(out.walls.source.find("the first of 2 runs averaged"), std::string::npos);
  const auto c = write_run_file("seed3.h5", 0, kYt - 1, 0.58);
  try {
    run_prediction(relations(), options(write_profile("", {a, c}, {1, 3, 1, 3})));
    ADD_FAILURE() << "an average of runs with different walls was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("averages runs of different walls"), std::string::npos)
        << e.what();
  }
}

TEST(PredictWallsPipeline, ExplicitWallsOverrideAndBadGapsAreRefused) {
  auto o = options("");
  o.phi_bar = kPhi;
  o.ly = kLy;
  o.walls = {kYb, kYt};
  o.wall_flow = "couette";
  o.wall_velocity = {-kV, kV};
  o.nbins = 16;
  const auto out = run_prediction(relations(), o);
  EXPECT_EQ(out.result.y.size(), 16u);
  EXPECT_FALSE(out.has_measured);
  auto refused = [&](PredictOptions b, const std::string& what) {
    try {
      run_prediction(relations(), b);
      ADD_FAILURE() << "accepted: " << what;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  auto b = o;
  b.walls = {kYb, 45};
  refused(b, "--walls Y1 (top of the gap) = 45 is out of range");
  b.walls = {20, 10};
  refused(b, "--walls Y1 (top wall plane) = 10 is out of range");
  b = o;
  b.nbins = 3;
  refused(b, "--nbins");
  b = o;
  b.wall_velocity.clear();
  refused(b, "--wall-velocity");
  b = o;
  b.no_slip_offset = 20;
  refused(b, "--no-slip-offset = 20 is out of range");
  // a channel of an odd bin count centres a bin on the centre line, where the shear changes
  // sign and the bin's J* vanishes for any phi (the balance does not converge there)
  b = o;
  b.wall_flow = "channel";
  b.wall_velocity = {0, 0};
  b.u_max = 0.05;
  b.nbins = 31;
  refused(b, "--nbins 31 puts a bin's centre on the channel's centre line");
}
