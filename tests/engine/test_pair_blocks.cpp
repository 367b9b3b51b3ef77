// The block ordering of the squeeze pairs (integrate/pair_blocks.hpp) that lets the
// Gauss-Seidel passes run on several threads: the blocks of one colour touch disjoint
// particles, every pair is kept, and the threaded result equals the one-thread result bit
// for bit.
#include <gtest/gtest.h>
#include <omp.h>

#include <set>

#include "helpers.hpp"
#include "integrate/pair_blocks.hpp"

using namespace densus;

namespace {
// N 1000 (threads are used from kMinParallel on), phi 0.56, sheared past a Lees-Edwards
// offset so that pairs cross the sheared boundary.
test::ShearSystem sheared_1000() {
  auto sys = test::sheared_packing(1000, 0.56, 0.2, 0.05, 3, false, "implicit");
  sys.scene.run(200);
  return sys;
}

std::shared_ptr<LubricationSplitting> splitting_of(const Scene& s) {
  return std::dynamic_pointer_cast<SplitIntegrator>(s.integrator())->squeeze();
}
}  // namespace

TEST(PairBlocks, BlocksOfOneColourTouchDisjointParticlesAndEveryPairIsKept) {
  const int threads_before = omp_get_max_threads();
  omp_set_num_threads(1);
  auto sys = sheared_1000();
  omp_set_num_threads(threads_before);
  const auto split = splitting_of(sys.scene);
  ASSERT_TRUE(split);
  EXPECT_NE(sys.scene.box.le_offset(), 0.0);
  const PairBlocks& blk = split->blocks();
  const auto& ordered = split->ordered_pairs();
  // Box edge ~24.6, pairs up to 3.5 long: 6 blocks in y and in z, four colours.
  EXPECT_EQ(blk.blocks_y(), 6);
  EXPECT_EQ(blk.blocks_z(), 6);
  EXPECT_EQ(blk.colours(), 4);
  EXPECT_EQ(blk.pair_begin(blk.blocks()), ordered.size());
  // The same pairs as the pair loop listed (as a set of slots).
  std::multiset<std::int64_t> listed, kept;
  for (const auto& q : sys.pairs->squeeze_pairs()) listed.insert(q.slot);
  for (const auto& q : ordered) kept.insert(q.slot);
  EXPECT_EQ(listed, kept);
  int pairs_across_boundary = 0;
  for (int c = 0; c < blk.colours(); ++c) {
    std::vector<int> owner(static_cast<std::size_t>(sys.scene.particles.size()), -1);
    for (int b = blk.first_block(c); b < blk.first_block(c + 1); ++b)
      for (std::size_t k = blk.pair_begin(b); k < blk.pair_begin(b + 1); ++k)
        for (const auto i : {ordered[k].i, ordered[k].j}) {
          auto& o = owner[static_cast<std::size_t>(i)];
          EXPECT_TRUE(o == -1 || o == b) << "particle " << i << " in blocks " << o << ", " << b;
          o = b;
          const double dy =
              sys.scene.particles.x[ordered[k].j].y() - sys.scene.particles.x[ordered[k].i].y();
          if (std::abs(dy) > 0.5 * sys.scene.box.edges().y()) ++pairs_across_boundary;
        }
  }
  EXPECT_GT(pairs_across_boundary, 0);
}

TEST(PairBlocks, ThreadedPassesGiveTheOneThreadResultBitForBit) {
  // Two identical states (built on one thread); the force engines on one thread, then the
  // splitting on 1 or 2 threads. (The pair loop itself sums per-thread buffers, so a whole
  // step differs in the last bits between thread counts.)
  const int threads_before = omp_get_max_threads();
  auto split_on = [](int threads) {
    omp_set_num_threads(1);
    auto sys = sheared_1000();
    Scene& s = sys.scene;
    std::fill(s.particles.f.begin(), s.particles.f.end(), Vec3::Zero());
    std::fill(s.particles.t.begin(), s.particles.t.end(), Vec3::Zero());
    s.sums.clear();
    s.forces[0]->apply(s);  // PairForces
    s.forces[1]->apply(s);  // StokesDrag
    omp_set_num_threads(threads);
    const auto split = splitting_of(s);
    split->apply(s);
    return std::make_pair(split->impulses(), s.particles.f);
  };
  // Three threads: the blocks' counting sort splits the list into three parts.
  const auto [j1, f1] = split_on(1);
  for (const int threads : {2, 3}) {
    SCOPED_TRACE(threads);
    const auto [j2, f2] = split_on(threads);
    ASSERT_GT(j1.size(), 1000u);
    ASSERT_EQ(j1.size(), j2.size());
    for (std::size_t k = 0; k < j1.size(); ++k) ASSERT_EQ(j1[k], j2[k]) << k;
    for (std::size_t i = 0; i < f1.size(); ++i) ASSERT_EQ(f1[i], f2[i]) << i;
  }
  omp_set_num_threads(threads_before);
}
