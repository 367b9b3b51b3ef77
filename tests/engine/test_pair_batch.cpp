// The vectorised explicit pair loop (forces/pair_batch.hpp) against the generic loop of
// PairForces: the same forces, torques, virials, contact count and springs, step after step,
// in every case it handles (log term, friction, Lees-Edwards images, bidisperse radii), and
// its active-pair list kept complete as particles move.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <random>

#include "helpers.hpp"

using namespace densus;

namespace {

struct Snapshot {
  std::vector<Vec3> f, t, springs;
  Mat3 wc, wl;
  Index contacts;
  std::vector<SqueezePair> squeeze;  // split mode
};

// One evaluation of the pair laws of `laws` on a copy of the scene's state, with the fast
// path on or off, starting from the springs of `history` (the scene's running pair loop).
Snapshot forces_of(const Scene& s, const PairForces& laws, const PairForces& history, bool fast,
                   bool split = false) {
  Scene c = s;  // shares nothing that the evaluation changes: a fresh PairForces below
  auto p = std::make_shared<PairForces>(laws.lubrication(), laws.contact(), 0.3);
  p->set_fast_path(fast);
  p->update_neighbours(c);
  c.pair_state().set_squeeze_split({split, 1.0});  // as a splitting integrator asks
  // Carry the springs over, so that the contact history is the same in both.
  const auto& from = history.neighbours();
  for (Index i = 0; i < c.particles.size(); ++i)
    for (std::int64_t k = from.offsets()[i]; k < from.offsets()[i + 1]; ++k)
      if (from.pair_state()[k].squaredNorm() > 0)
        p->neighbours().set_pair_state(i, from.partners()[k], from.pair_state()[k]);
  std::fill(c.particles.f.begin(), c.particles.f.end(), Vec3::Zero());
  std::fill(c.particles.t.begin(), c.particles.t.end(), Vec3::Zero());
  c.sums.clear();
  p->apply(c);
  Snapshot out{
      c.particles.f,   c.particles.t,     {}, c.sums.virial_contact, c.sums.virial_lubrication,
      c.sums.contacts, p->squeeze_pairs()};
  const auto& nl = p->neighbours();
  for (Index i = 0; i < c.particles.size(); ++i)
    for (std::int64_t k = nl.offsets()[i]; k < nl.offsets()[i + 1]; ++k)
      out.springs.push_back(nl.pair_state()[k]);
  return out;
}

double max_abs(const std::vector<Vec3>& a) {
  double m = 0;
  for (const Vec3& v : a) m = std::max(m, v.cwiseAbs().maxCoeff());
  return m;
}

double max_diff(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, (a[i] - b[i]).cwiseAbs().maxCoeff());
  return m;
}

void expect_same(const Snapshot& fast, const Snapshot& generic) {
  ASSERT_EQ(fast.f.size(), generic.f.size());
  // Rounding only: the two loops sum in different orders and factor the coefficients
  // differently (libmvec's log is within 4 ulp).
  const double tol = 1e-11;
  EXPECT_LE(max_diff(fast.f, generic.f), tol * max_abs(generic.f));
  EXPECT_LE(max_diff(fast.t, generic.t), tol * std::max(1.0, max_abs(generic.t)));
  EXPECT_LE((fast.wc - generic.wc).cwiseAbs().maxCoeff(),
            tol * generic.wc.cwiseAbs().maxCoeff() + 1e-300);
  EXPECT_LE((fast.wl - generic.wl).cwiseAbs().maxCoeff(),
            tol * generic.wl.cwiseAbs().maxCoeff() + 1e-300);
  EXPECT_EQ(fast.contacts, generic.contacts);
  ASSERT_EQ(fast.springs.size(), generic.springs.size());
  EXPECT_LE(max_diff(fast.springs, generic.springs),
            tol * std::max(1e-12, max_abs(generic.springs)));
  ASSERT_EQ(fast.squeeze.size(), generic.squeeze.size());
  for (std::size_t q = 0; q < fast.squeeze.size(); ++q) {
    const SqueezePair &a = fast.squeeze[q], &b = generic.squeeze[q];
    ASSERT_EQ(a.i, b.i);
    ASSERT_EQ(a.j, b.j);
    ASSERT_EQ(a.slot, b.slot);
    EXPECT_LE((a.n - b.n).cwiseAbs().maxCoeff(), tol);
    EXPECT_NEAR(a.r, b.r, tol * b.r);
    EXPECT_NEAR(a.zeta, b.zeta, tol * b.zeta);
    EXPECT_NEAR(a.shift, b.shift, tol * (1 + std::abs(b.shift)));
  }
}

}  // namespace

TEST(PairBatch, SameForcesAsTheGenericLoopAlongAShearedRun) {
  // Dense, frictional and frictionless, log term on and off: after every few steps of a
  // sheared run (springs loading, sliding at the Coulomb cap, pairs entering and leaving
  // range, images across the sheared boundary) both loops give the same step.
  for (const double mu_p : {0.0, 0.5}) {
    for (const bool log_term : {false, true}) {
      SCOPED_TRACE("mu_p " + std::to_string(mu_p) + " log " + std::to_string(log_term));
      // A fast shear (Stokes number 0.5) so that contacts form within the test's few steps.
      auto sys = test::sheared_packing(300, 0.58, mu_p, 0.5, 7, log_term);
      Index springs_seen = 0, contacts_seen = 0;
      for (int round = 0; round < 6; ++round) {
        sys.scene.run(400);
        const Snapshot fast = forces_of(sys.scene, *sys.pairs, *sys.pairs, true);
        const Snapshot generic = forces_of(sys.scene, *sys.pairs, *sys.pairs, false);
        expect_same(fast, generic);
        contacts_seen += generic.contacts;
        for (const Vec3& s : generic.springs) springs_seen += s.squaredNorm() > 0 ? 1 : 0;
      }
      // The comparison must have covered contacts and, with friction, loaded springs.
      EXPECT_GT(contacts_seen, 100) << contacts_seen;
      if (mu_p > 0) {
        EXPECT_GT(springs_seen, 50);
      }
    }
  }
}

TEST(PairBatch, TheSceneUsesItAndTheActiveListStaysComplete) {
  // A run with the fast path gives the same trajectory as one with the generic loop (to the
  // growth of rounding over the run; implicit: to the Gauss-Seidel tolerance), which fails if
  // the active list ever missed a pair that came into range: the margin test would then drop
  // a force at O(1).
  for (const std::string integrator : {"explicit", "implicit"}) {
    SCOPED_TRACE(integrator);
    auto a = test::sheared_packing(300, 0.56, 0.5, 0.05, 11, true, integrator);
    auto b = test::sheared_packing(300, 0.56, 0.5, 0.05, 11, true, integrator);
    b.pairs->set_fast_path(false);
    const Index steps = integrator == "explicit" ? 3000 : 600;
    a.scene.run(steps);
    b.scene.run(steps);
    // The fast path ran, and rebuilt its active list more often than the neighbour list.
    EXPECT_GT(a.pairs->batch().active().builds(), a.pairs->neighbours().builds());
    EXPECT_GT(a.pairs->batch().active().size(), 0u);
    EXPECT_EQ(b.pairs->batch().active().builds(), 0);
    double dx = 0;
    for (Index i = 0; i < a.scene.particles.size(); ++i) {
      Vec3 d = a.scene.particles.x[i] - b.scene.particles.x[i];
      a.scene.box.minimum_image(d);
      dx = std::max(dx, d.norm());
    }
    const double tol = integrator == "explicit" ? 1e-6 : 1e-4;
    EXPECT_LT(dx, tol) << "largest position difference after " << steps << " steps";
    const auto oa = a.scene.observables(), ob = b.scene.observables();
    EXPECT_NEAR(oa.pressure, ob.pressure, tol * std::abs(ob.pressure));
    EXPECT_NEAR(oa.shear_stress, ob.shear_stress, tol * std::abs(ob.shear_stress));
  }
}

TEST(PairBatch, BidisperseAndContactOnlyAndLubricationOnly) {
  // Radii 1 and 1.4 (the paper's bidisperse packings): pair constants per pair type.
  for (const int laws : {0, 1, 2}) {  // both, contact only, lubrication only
    SCOPED_TRACE("laws " + std::to_string(laws));
    auto sys = test::sheared_packing(300, 0.55, 0.3, 0.05, 5, true);
    ASSERT_GT(
        *std::max_element(sys.scene.particles.radius.begin(), sys.scene.particles.radius.end()),
        *std::min_element(sys.scene.particles.radius.begin(), sys.scene.particles.radius.end()));
    sys.scene.run(600);
    std::optional<LubricationParams> lub = sys.pairs->lubrication();
    std::optional<ContactParams> con = sys.pairs->contact();
    if (laws == 1) lub.reset();
    if (laws == 2) con.reset();
    const PairForces only(lub, con, 0.3);
    expect_same(forces_of(sys.scene, only, *sys.pairs, true),
                forces_of(sys.scene, only, *sys.pairs, false));
  }
}

TEST(PairBatch, NotUsedWhereItDoesNotApply) {
  // Per-particle stress and the ambient-strain form stay with the generic loop (the fast
  // path computes neither).
  auto sys = test::sheared_packing(200, 0.5, 0.2, 0.05, 3);
  EXPECT_TRUE(sys.pairs->batch().handles(sys.scene));
  LubricationParams amb;
  amb.ambient_strain = true;
  const PairForces ambient(amb, ContactParams{}, 0.3);
  EXPECT_FALSE(ambient.batch().handles(sys.scene));
}

TEST(PairBatch, SplitSqueezeListsTheSamePairsAsTheGenericLoop) {
  // The implicit integrator's pair loop: no squeeze force, the pairs in lubrication range
  // listed for the splitting passes (with their normal, gap resistance and Lees-Edwards
  // image velocity), the log term and contacts applied as forces.
  for (const bool log_term : {false, true}) {
    SCOPED_TRACE("log " + std::to_string(log_term));
    auto sys = test::sheared_packing(300, 0.58, 0.5, 0.5, 9, log_term, "implicit");
    Index listed = 0, across = 0;
    for (int round = 0; round < 4; ++round) {
      sys.scene.run(100);
      const Snapshot fast = forces_of(sys.scene, *sys.pairs, *sys.pairs, true, true);
      const Snapshot generic = forces_of(sys.scene, *sys.pairs, *sys.pairs, false, true);
      expect_same(fast, generic);
      listed += static_cast<Index>(generic.squeeze.size());
      for (const SqueezePair& q : generic.squeeze) across += q.shift != 0 ? 1 : 0;
    }
    EXPECT_GT(listed, 1000);
    EXPECT_GT(across, 10);  // pairs across the sheared boundary were compared too
  }
}

TEST(PairBatch, ActiveListHoldsEveryPairInReachAsParticlesMove) {
  // The rebuild criterion itself, at a fixed margin: particles random-walk (steps of 0.0005
  // or 0.01 a, every 17th 3x faster: rattlers) while the Lees-Edwards offset advances 0.01 a
  // per step; after every update the active list must hold every listed pair within
  // interaction reach. Fails if the test drops its offset term, or allows 10x the margin
  // (both checked by hand; 3x passes: 2 max|displacement| is a worst case that random
  // walks rarely reach).
  auto sys = test::sheared_packing(300, 0.56, 0.2, 0.05, 13);
  Scene& s = sys.scene;
  const auto lub = sys.pairs->lubrication();
  NeighbourList nl(0.3, lub->h_out);
  ActivePairs act(0.06, /*adaptive=*/false);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> gauss(0.0, 1.0);
  s.box.set_le_velocity(1.0);
  Index checked = 0;
  for (int step = 0; step < 600; ++step) {
    const double size = step % 100 < 70 ? 0.0005 : 0.01;  // slow: the offset dominates
    for (Index i = 0; i < s.particles.size(); ++i) {
      const Vec3 v(gauss(rng), gauss(rng), gauss(rng));
      s.particles.x[i] += (i % 17 == 0 ? 3.0 : 1.0) * size * v;
      s.box.wrap(s.particles.x[i], s.particles.v[i], s.particles.image[i]);
    }
    s.box.advance(0.01);
    act.update(nl, s.particles, s.box, lub);
    for (Index i = 0; i < s.particles.size(); ++i)
      for (std::int64_t k = nl.offsets()[i]; k < nl.offsets()[i + 1]; ++k) {
        const Index j = nl.partners()[k];
        Vec3 d = s.particles.x[j] - s.particles.x[i];
        s.box.minimum_image(d);
        const double ai = s.particles.radius[i], aj = s.particles.radius[j];
        const double reach = ai + aj + lub->h_out * std::min(ai, aj);
        if (d.squaredNorm() >= reach * reach) continue;
        ++checked;
        const auto first = act.i.begin(), last = act.i.begin() + static_cast<long>(act.size());
        bool found = false;
        for (auto it = std::lower_bound(first, last, static_cast<std::int32_t>(i));
             it != last && *it == i && !found; ++it)
          found = act.j[static_cast<std::size_t>(it - act.i.begin())] == j;
        ASSERT_TRUE(found) << "pair (" << i << ", " << j << ") in reach but not active, step "
                           << step;
      }
  }
  EXPECT_GT(checked, 100000);
  EXPECT_GT(act.builds(), 50);  // rebuilt many times, by both terms
  EXPECT_GT(nl.builds(), 5);    // and the neighbour list through it
}

TEST(PairBatch, TwoThreadsGiveTheSameForcesAsOne) {
  // Above kMinParallel particles the loop splits the particles into one range per thread
  // (forces on partners outside a range held back and added by the range that owns them,
  // squeeze lists joined in range order): the same step as on one thread. Three threads: a
  // range whose outside partners lie in two other ranges.
  for (const std::string integrator : {"explicit", "implicit"}) {
    SCOPED_TRACE(integrator);
    auto sys = test::sheared_packing(1200, 0.56, 0.5, 0.5, 4, true, integrator);
    sys.scene.run(200);
    const bool split = integrator != "explicit";
    omp_set_num_threads(1);
    const Snapshot one = forces_of(sys.scene, *sys.pairs, *sys.pairs, true, split);
    const Snapshot generic = forces_of(sys.scene, *sys.pairs, *sys.pairs, false, split);
    expect_same(one, generic);
    for (const int threads : {2, 3}) {
      SCOPED_TRACE(threads);
      omp_set_num_threads(threads);
      const Snapshot many = forces_of(sys.scene, *sys.pairs, *sys.pairs, true, split);
      omp_set_num_threads(1);
      expect_same(many, one);
      if (split) {
        EXPECT_GT(many.squeeze.size(), 1000u);
      }
    }
  }
}

TEST(PairBatch, ThreadedVirialsRepeatBitForBit) {
  // The ranges' virials are summed in range order, not in the order the threads finish
  // (with three or more terms that order changes the rounding): repeated evaluations on
  // three threads agree to the last bit.
  auto sys = test::sheared_packing(1200, 0.56, 0.5, 0.5, 4, true, "explicit");
  sys.scene.run(100);
  omp_set_num_threads(3);
  const Snapshot first = forces_of(sys.scene, *sys.pairs, *sys.pairs, true);
  for (int k = 0; k < 8; ++k) {
    const Snapshot again = forces_of(sys.scene, *sys.pairs, *sys.pairs, true);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        ASSERT_EQ(again.wc(a, b), first.wc(a, b)) << k;
        ASSERT_EQ(again.wl(a, b), first.wl(a, b)) << k;
      }
    ASSERT_EQ(again.f, first.f) << k;
  }
  omp_set_num_threads(1);
  EXPECT_NE(first.wc(0, 1), 0.0);
}
