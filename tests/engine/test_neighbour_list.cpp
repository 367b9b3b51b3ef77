// The cell + Verlet list finds exactly the pairs a brute-force search finds, with and
// without a Lees-Edwards offset, and carries pair state across rebuilds.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "helpers.hpp"

using namespace densus;

namespace {
std::set<std::pair<Index, Index>> brute_force(const Particles& p, const Box& box, double gap_rel,
                                              double skin) {
  std::set<std::pair<Index, Index>> out;
  for (Index i = 0; i < p.size(); ++i)
    for (Index j = i + 1; j < p.size(); ++j) {
      Vec3 d = p.x[j] - p.x[i];
      box.minimum_image(d);
      const double range =
          p.radius[i] + p.radius[j] + gap_rel * std::min(p.radius[i], p.radius[j]) + skin;
      if (d.norm() < range) out.insert({i, j});
    }
  return out;
}
std::set<std::pair<Index, Index>> listed(const NeighbourList& nl) {
  std::set<std::pair<Index, Index>> out;
  for (Index i = 0; i + 1 < static_cast<Index>(nl.offsets().size()); ++i)
    for (auto k = nl.offsets()[i]; k < nl.offsets()[i + 1]; ++k) out.insert({i, nl.partners()[k]});
  return out;
}
}  // namespace

TEST(NeighbourList, MatchesBruteForceWithLeesEdwardsOffsets) {
  // The cell range rc is 2 x 1.4 + 0.5 x 1.4 + 0.3 = 3.8 with the radii below, so the 13 x 17 x 9
  // box has 3, 4 and 2 cells (2 in z: the cells on both sides of a particle are one cell, seen
  // through two images), and the 7.7 x 7.9 x 7.8 box 2 in every direction (its x range spans
  // three cells at most offsets).
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  for (const Vec3& edges : {Vec3(13.0, 17.0, 9.0), Vec3(7.7, 7.9, 7.8)})
    for (double offset : {0.0, 1.7, 3.65, 6.3, 11.9}) {
      Box box(edges.x(), edges.y(), edges.z());
      box.set_le_offset(offset);
      Particles p;
      const int count = edges.x() > 10 ? 400 : 60;
      for (int i = 0; i < count; ++i)
        p.add(edges.cwiseProduct(Vec3(u(rng), u(rng), u(rng))), i % 2 ? 1.4 : 1.0, 1.0);
      NeighbourList nl(0.3, 0.5);
      nl.build(p, box);
      const auto expected = brute_force(p, box, 0.5, 0.3);
      EXPECT_EQ(listed(nl), expected) << "box " << edges.x() << ", offset " << offset;
      EXPECT_EQ(nl.pair_count(), expected.size());
      // CSR rows ascending (the state carry-over merges rows; the loops rely on i < j)
      for (Index i = 0; i < p.size(); ++i)
        for (auto k = nl.offsets()[i]; k + 1 < nl.offsets()[i + 1]; ++k)
          ASSERT_LT(nl.partners()[k], nl.partners()[k + 1]);
    }
}

TEST(NeighbourList, RebuildTriggerAndStateCarriedOver) {
  Box box(12, 12, 12);
  Particles p;
  p.add(Vec3(5, 5, 5), 1, 1);
  p.add(Vec3(7.1, 5, 5), 1, 1);
  p.add(Vec3(9.3, 5, 5), 1, 1);
  NeighbourList nl(0.3, 0.5);
  nl.build(p, box);
  ASSERT_EQ(nl.pair_count(), 2u);  // (0,1), (1,2)
  nl.set_pair_state(1, 0, Vec3(1, 2, 3));
  EXPECT_FALSE(nl.needs_rebuild(p, box));
  p.x[2].x() += 0.16;  // 2 * 0.16 > skin
  EXPECT_TRUE(nl.needs_rebuild(p, box));
  nl.build(p, box);
  EXPECT_EQ(nl.pair_state()[0], Vec3(1, 2, 3));
  EXPECT_EQ(nl.pair_state()[1], Vec3::Zero());
  // The sheared boundary alone also triggers a rebuild.
  box.set_le_offset(0.11);
  EXPECT_TRUE(nl.needs_rebuild(p, box));
  EXPECT_THROW(nl.set_pair_state(0, 2, Vec3::Zero()), InputError);
}

TEST(NeighbourList, RejectsBoxSmallerThanTwiceTheRange) {
  Box box(5, 20, 20);
  Particles p;
  p.add(Vec3(1, 1, 1), 1.4, 1);
  NeighbourList nl(0.3, 0.5);
  EXPECT_THROW(nl.build(p, box), InputError);
}
