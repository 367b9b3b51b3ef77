// The per-frame sums shared by the engine's in-run sampler and the analysis
// (common/profile/frame_sums.hpp), and the merging of stored bins (profiles/profile_sums.hpp):
// the accumulator gives the same profiles from a frame's sums as from the frame; merged bins
// equal binning the frame directly in the coarser bins; the exact overlap conserves volume.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "profile/frame_sums.hpp"
#include "profiles/profile_sums.hpp"
#include "profiles/profiles.hpp"

using namespace densus::analysis;
namespace profile = densus::profile;

namespace {

// n random spheres (radii 1 and 1.4) in a box lx x ly x lz with random velocities and stresses.
ParticleData random_frame(std::size_t n, double ly, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  ParticleData p;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = i % 2 ? 1.4 : 1.0;
    p.y.push_back(ly * u(rng));
    p.ux.push_back(u(rng) - 0.5);
    p.uy.push_back(u(rng) - 0.5);
    p.uz.push_back(u(rng) - 0.5);
    for (int q = 0; q < 9; ++q) p.stress.push_back(u(rng) - 0.5);
    p.volume.push_back(4.0 / 3.0 * std::numbers::pi * r * r * r);
    p.sphere_r.push_back(r);
  }
  p.sphere_y = p.y;
  p.sphere_volume = p.volume;
  return p;
}

}  // namespace

TEST(ProfileSums, AccumulatorGivesTheSameProfilesFromSumsAsFromFrames) {
  const SlabGeometry g{6, 24, 6, 12};
  ProfileAccumulator from_frames(g, 0.4), from_sums(g, 0.4);
  profile::FrameSums s;
  for (unsigned k = 0; k < 40; ++k) {
    const auto p = random_frame(60, g.ly, k);
    from_frames.add(p);
    profile::frame_sums(p, g, 0.4, s);
    from_sums.add_sums(s.bins.data(), s.box.data(), s.alone, p.y.size());
  }
  const auto a = from_frames.result(1, 1, PressureMode::local, std::nan(""));
  const auto b = from_sums.result(1, 1, PressureMode::local, std::nan(""));
  for (std::size_t i = 0; i < g.nbins; ++i) {
    EXPECT_EQ(a.phi_overlap.value[i], b.phi_overlap.value[i]);
    EXPECT_EQ(a.mu.value[i], b.mu.value[i]);
    EXPECT_EQ(a.mu.error[i], b.mu.error[i]);
    EXPECT_EQ(a.theta.error[i], b.theta.error[i]);
  }
  EXPECT_EQ(from_frames.alone_fraction(), from_sums.alone_fraction());
}

TEST(ProfileSums, MergedBinsEqualTheCoarserBinning) {
  const SlabGeometry fine{6, 24, 6, 12}, coarse{6, 24, 6, 4};
  const auto p = random_frame(80, fine.ly, 7);
  profile::FrameSums f, c;
  profile::frame_sums(p, fine, 0.4, f);
  profile::frame_sums(p, coarse, 0.4, c);
  merge_bins(f.bins, fine.nbins, 3);
  ASSERT_EQ(f.bins.size(), c.bins.size());
  for (std::size_t k = 0; k < c.bins.size(); ++k)
    EXPECT_NEAR(f.bins[k], c.bins[k], 1e-12 * (1 + std::abs(c.bins[k]))) << k;
  // every sphere's volume is in the bins, in whole (exact caps, periodic in y)
  double overlap = 0, centre = 0, solid = 0;
  for (std::size_t b = 0; b < coarse.nbins; ++b) {
    overlap += c.bins[b * profile::kBinColumns + profile::kPhiOv] * coarse.bin_volume();
    centre += c.bins[b * profile::kBinColumns + profile::kPhi] * coarse.bin_volume();
  }
  for (const double v : p.volume) solid += v;
  EXPECT_NEAR(overlap, solid, 1e-10 * solid);
  EXPECT_NEAR(centre, solid, 1e-10 * solid);
}

TEST(ProfileSums, BadInputNamesWhatIsWrong) {
  const SlabGeometry g{6, 24, 6, 12};
  auto p = random_frame(10, g.ly, 1);
  profile::FrameSums s;
  EXPECT_THROW(profile::frame_sums(p, g, 12.0, s), std::invalid_argument);  // delta >= Ly/2
  p.volume.pop_back();
  EXPECT_THROW(profile::frame_sums(p, g, 0.4, s), std::invalid_argument);
}
