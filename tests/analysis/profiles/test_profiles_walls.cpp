// Profiles of a run with walls (docs/walls.md): the wall particles left out, the bins' wall
// regions, and the uniform P of the gap's interior rather than of the whole box.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "profiles/profile_average.hpp"
#include "profiles/profile_io.hpp"
#include "profiles/profiles.hpp"
#include "profiles/run_reader.hpp"
#include "synthetic_run.hpp"

using namespace densus::analysis;
using densus::testing::SyntheticFrame;
using densus::testing::SyntheticRun;
using densus::testing::SyntheticWriter;

namespace {
std::string tmp(const std::string& n) {  // per process: checkouts share the machine
  return (std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_" + n)).string();
}

// In bin b (width 1, Ly = 10) 2 (1 + b % 3) particles of radius 0.3 at y = b + 0.5, u_x
// sinusoidal, (u_y, u_z) = +-(v, w) in pairs, per-particle stress S_xx = S_yy = S_zz = -p,
// S_xy = s; those of bins 0 and 9 are the walls' (planes at y 1 and 9).
struct WallLayers {
  SyntheticRun run;
  std::vector<int> count;
  double v = 0.02, w = 0.01, p = 2.0, s = 0.5, r = 0.3;
  WallLayers() {
    run.flow = "channel";
    run.y_bottom = 1;
    run.y_top = 9;
    for (int b = 0; b < 10; ++b) {
      count.push_back(2 * (1 + b % 3));
      for (int k = 0; k < count.back(); ++k) {
        run.radius.push_back(r);
        run.wall.push_back(b == 0 ? 1 : (b == 9 ? 2 : 0));
      }
    }
  }
  SyntheticFrame frame(double t) const {
    SyntheticFrame f;
    f.time = t;
    for (int b = 0; b < 10; ++b)
      for (int k = 0; k < count[static_cast<std::size_t>(b)]; ++k) {
        const double y = b + 0.5, sg = k % 2 ? -1.0 : 1.0;
        f.position.insert(f.position.end(), {0.5 + 0.9 * k, y, 1.0 + 0.3 * (k % 2)});
        f.velocity.insert(f.velocity.end(), {0.1 * std::sin(0.6 * y), sg * v, sg * w});
        f.stress.insert(f.stress.end(), {-p, s, 0, s, -p, 0, 0, 0, -p});
      }
    return f;
  }
};
}  // namespace

// A run with walls: the particles of bins 0 and 9 are wall particles (wall planes at y 1 and 9,
// radius 0.3, so bins 1 and 8 are the near-wall layers and 2..7 the gap's interior). The
// uniform P is the interior bins' mean stress, not the whole box's (diluted by the wall
// layers' volume), in the run's profile, its file and an average of seeds.
TEST(ProfilesWithWalls, UniformPressureIsTheGapInteriors) {
  const auto fn = tmp("densus_an_walls.h5");
  const WallLayers L;
  {
    SyntheticWriter w(fn, L.run);
    for (int k = 0; k < 5; ++k) w.append_frame(L.frame(k));
  }
  RunReader run(fn);
  ProfileOptions opt;
  opt.t_start = 0.0;
  ProfileRunInfo info;
  const auto r = compute_profiles(run, opt, info);
  const double vb = 4 * 1 * 4;
  double interior = 0, suspension = 0;
  for (int b = 1; b <= 8; ++b) suspension += L.count[static_cast<std::size_t>(b)];
  for (int b = 2; b <= 7; ++b) interior += L.count[static_cast<std::size_t>(b)] * L.p / vb;
  const double Pgap = interior / 6;
  EXPECT_EQ(r.pressure_region, "gap interior");
  EXPECT_EQ(r.wall_region, (std::vector<int>{2, 1, 0, 0, 0, 0, 0, 0, 1, 2}));
  EXPECT_NEAR(r.box.P, suspension * L.p / (4 * 10 * 4), 1e-12);  // the whole box, walls out
  for (std::size_t b = 0; b < 10; ++b) {
    const double n = b == 0 || b == 9 ? 0.0 : L.count[b];
    EXPECT_NEAR(r.P_local.value[b], n * L.p / vb, 1e-12);
    EXPECT_NEAR(r.P.value[b], Pgap, 1e-12);
    EXPECT_NEAR(r.mu.value[b], n * L.s / vb / Pgap, 1e-12);
  }
  for (std::size_t b = 1; b < 9; ++b)
    EXPECT_NEAR(r.theta.value[b], std::hypot(L.v, L.w) / Pgap, 1e-12);
  // local pressure: the bins' own P, nothing else changes
  opt.pressure = PressureMode::local;
  ProfileRunInfo linfo;
  const auto rl = compute_profiles(run, opt, linfo);
  EXPECT_EQ(rl.pressure_region, "box");
  for (std::size_t b = 1; b < 9; ++b) EXPECT_NEAR(rl.mu.value[b], L.s / L.p, 1e-12);
  // the file keeps where P came from; an average of seeds keeps the interior P
  const auto pf = tmp("densus_an_walls.profiles.h5");
  write_profiles_h5(pf, r, info);
  ProfileInput back;
  read_profiles_h5(pf, back.result, back.info);
  EXPECT_EQ(back.result.pressure_region, "gap interior");
  EXPECT_EQ(back.result.wall_region, r.wall_region);
  ProfileRunInfo ainfo;
  const auto avg = average_profiles({back, back}, ainfo);
  EXPECT_EQ(avg.pressure_region, "gap interior");
  EXPECT_EQ(avg.wall_region, r.wall_region);
  for (std::size_t b = 1; b < 9; ++b) {
    EXPECT_NEAR(avg.P.value[b], Pgap, 1e-12);
    EXPECT_NEAR(avg.mu.value[b], r.mu.value[b], 1e-12);
  }
  // a periodic run and a wall run are no seeds of one state point
  ProfileInput periodic = back;
  periodic.result.pressure_region = "box";
  EXPECT_THROW(average_profiles({back, periodic}, ainfo), InputError);
  periodic.result.wall_region.clear();
  EXPECT_THROW(average_profiles({back, periodic}, ainfo), InputError);
}
