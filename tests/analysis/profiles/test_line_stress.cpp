// The Irving–Kirkwood line split conserves momentum bin by bin: the jump of the
// method-of-planes traction across each bin equals the net pair force on the particles whose
// centres lie in it, the line-split bin stress is the bin average of that traction, and the
// bins add up to the total virial.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "profiles/line_stress.hpp"

using namespace densus::analysis;

namespace {
std::vector<PairForce> random_pairs(std::size_t n, const SlabGeometry& g, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> U(0, 1), S(-1, 1);
  std::vector<PairForce> pairs;
  for (std::size_t k = 0; k < n; ++k) {
    PairForce p;
    p.yi = g.ly * U(gen);
    p.r = {2.5 * S(gen), 2.8 * S(gen), 2.5 * S(gen)};  // spans up to ~3 bins
    p.force = {S(gen), S(gen), S(gen)};
    pairs.push_back(p);
  }
  return pairs;
}
double wrap(double y, double ly) {
  double w = std::fmod(y, ly);
  return w < 0 ? w + ly : w;
}
}  // namespace

TEST(LineStress, PlaneStressJumpBalancesForceOnEachBin) {
  const SlabGeometry g{5, 12, 5, 12};
  const auto pairs = random_pairs(300, g, 7);
  const double area = g.lx * g.lz, w = g.width();
  for (std::size_t b = 0; b < g.nbins; ++b) {
    const double bb = static_cast<double>(b);
    const double y0 = bb * w + 1e-9, y1 = (bb + 1) * w + 1e-9;  // planes avoid exact endpoints
    // net pair force on particles whose centres lie in (y0, y1]
    double f[3] = {0, 0, 0};
    for (const auto& p : pairs) {
      const double yi = wrap(p.yi, g.ly), yj = wrap(p.yi + p.r[1], g.ly);
      auto inside = [&](double y) { return y > y0 && y <= y1; };
      for (int c = 0; c < 3; ++c) {
        if (inside(yj)) f[c] += p.force[static_cast<std::size_t>(c)];  // force on j
        if (inside(yi)) f[c] -= p.force[static_cast<std::size_t>(c)];  // reaction on i
      }
    }
    const auto t0 = plane_stress(pairs, g, y0), t1 = plane_stress(pairs, g, y1);
    for (std::size_t c = 0; c < 3; ++c) EXPECT_NEAR(area * (t1[c] - t0[c]), f[c], 1e-10);
  }
}

TEST(LineStress, BinStressIsBinAverageOfPlaneStress) {
  const SlabGeometry g{4, 10, 6, 5};
  const auto pairs = random_pairs(120, g, 11);
  const auto s = line_split_stress(pairs, g);
  const double w = g.width();
  const int m = 4000;  // midpoint quadrature of the piecewise-constant traction
  for (std::size_t b = 0; b < g.nbins; ++b) {
    double avg[3] = {0, 0, 0};
    for (int k = 0; k < m; ++k) {
      const auto t = plane_stress(pairs, g, static_cast<double>(b) * w + (k + 0.5) * w / m);
      for (std::size_t c = 0; c < 3; ++c) avg[c] += t[c] / m;
    }
    for (std::size_t c = 0; c < 3; ++c)
      EXPECT_NEAR(s[9 * b + 3 + c], avg[c], 2e-3 * (1 + std::abs(avg[c])));
  }
}

TEST(LineStress, BinsSumToVirialAndPairsInsideOneBinStayThere) {
  const SlabGeometry g{4, 10, 6, 10};
  const auto pairs = random_pairs(200, g, 5);
  const auto s = line_split_stress(pairs, g), c = centre_split_stress(pairs, g);
  for (std::size_t q = 0; q < 9; ++q) {
    double tot = 0, totc = 0, vir = 0;
    for (std::size_t b = 0; b < g.nbins; ++b) {
      tot += s[9 * b + q] * g.bin_volume();
      totc += c[9 * b + q] * g.bin_volume();
    }
    for (const auto& p : pairs) vir += -p.r[q / 3] * p.force[q % 3];
    EXPECT_NEAR(tot, vir, 1e-10);
    EXPECT_NEAR(totc, vir, 1e-10);
  }
  PairForce p;
  p.yi = 3.2;
  p.r = {1.0, 0.5, 0.0};
  p.force = {0.0, 2.0, 0.0};
  const auto one = line_split_stress({p}, g);
  EXPECT_NEAR(one[9 * 3 + 4], -0.5 * 2.0 / g.bin_volume(), 1e-14);
  // a pair spanning y = 9.5 .. 10.5 splits half into bin 9 and half into bin 0
  p.yi = 9.5;
  p.r = {0, 1.0, 0};
  const auto two = line_split_stress({p}, g);
  EXPECT_NEAR(two[9 * 9 + 4], -0.5 * 2.0 / g.bin_volume(), 1e-14);
  EXPECT_NEAR(two[0 * 9 + 4], -0.5 * 2.0 / g.bin_volume(), 1e-14);
}
