// The generic pair loop (forces/pair_loop.hpp) on several threads: each thread owns a range of
// particles and holds back its forces, torques and per-particle stresses on partners in other
// ranges (forces/range_split.hpp). The steps it computes (per-particle stress requested,
// ambient-strain lubrication, split squeeze) are the same step as on one thread, with sums in
// a fixed order.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>

#include "helpers.hpp"

using namespace densus;

namespace {

struct Step {
  std::vector<Vec3> f, t, springs;
  std::vector<Mat3> sc, sl;
  Mat3 wc, wl;
  Index contacts;
  std::size_t squeeze;
  double volume;
};

enum class Form { plain, ambient_strain, split_squeeze };

// One step of the built-in laws of `sys` on a copy of its state, on `threads` threads, through
// the generic loop (per-particle stress requested), starting from the running springs.
Step step_of(const test::ShearSystem& sys, Form form, int threads) {
  Scene c = sys.scene;
  auto lub = sys.pairs->lubrication();
  lub->ambient_strain = form == Form::ambient_strain;
  auto p = std::make_shared<PairForces>(lub, sys.pairs->contact(), 0.3);
  p->update_neighbours(c);
  // As a splitting integrator asks (none is set: nothing takes the squeeze pairs).
  c.pair_state().set_squeeze_split({form == Form::split_squeeze, 1.0});
  const auto& from = sys.pairs->neighbours();
  for (Index i = 0; i < c.particles.size(); ++i)
    for (std::int64_t k = from.offsets()[i]; k < from.offsets()[i + 1]; ++k)
      if (from.pair_state()[k].squaredNorm() > 0)
        p->neighbours().set_pair_state(i, from.partners()[k], from.pair_state()[k]);
  c.forces = {p, std::make_shared<test::StressRequest>()};
  c.set_integrator(nullptr);
  omp_set_num_threads(threads);
  c.run(1);  // the forces of the step stay in the particles: nothing integrates them
  omp_set_num_threads(1);
  Step out{c.particles.f,
           c.particles.t,
           {},
           c.particles.stress_contact,
           c.particles.stress_lubrication,
           c.sums.virial_contact,
           c.sums.virial_lubrication,
           c.sums.contacts,
           p->squeeze_pairs().size(),
           c.box.volume()};
  const auto& nl = p->neighbours();
  for (std::size_t k = 0; k < nl.pair_count(); ++k) out.springs.push_back(nl.pair_state()[k]);
  return out;
}

template <class T>
double max_abs(const std::vector<T>& a) {
  double m = 0;
  for (const T& v : a) m = std::max(m, v.cwiseAbs().maxCoeff());
  return m;
}

template <class T>
double max_diff(const std::vector<T>& a, const std::vector<T>& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, (a[i] - b[i]).cwiseAbs().maxCoeff());
  return m;
}

void expect_same(const Step& many, const Step& one) {
  // Rounding only: a force on a partner in another range is added after the range's own.
  const double tol = 1e-12;
  ASSERT_EQ(many.f.size(), one.f.size());
  EXPECT_LE(max_diff(many.f, one.f), tol * max_abs(one.f));
  EXPECT_LE(max_diff(many.t, one.t), tol * max_abs(one.t));
  EXPECT_LE(max_diff(many.sc, one.sc), tol * max_abs(one.sc));
  EXPECT_LE(max_diff(many.sl, one.sl), tol * max_abs(one.sl));
  EXPECT_LE((many.wc - one.wc).cwiseAbs().maxCoeff(), tol * one.wc.cwiseAbs().maxCoeff());
  EXPECT_LE((many.wl - one.wl).cwiseAbs().maxCoeff(), tol * one.wl.cwiseAbs().maxCoeff());
  EXPECT_EQ(many.contacts, one.contacts);
  EXPECT_EQ(many.squeeze, one.squeeze);
  EXPECT_EQ(many.springs, one.springs);  // each spring is computed by one thread alone
}

Mat3 sum_of(const std::vector<Mat3>& s) {
  Mat3 total = Mat3::Zero();
  for (const Mat3& m : s) total += m;
  return total;
}

}  // namespace

TEST(PairLoop, ThreadsGiveTheSameStepAsOneThread) {
  // N 1200 > kMinParallel: one range per thread. Three threads: a range whose outside
  // partners lie in two other ranges.
  auto sys = test::sheared_packing(1200, 0.56, 0.5, 0.5, 4, true);
  sys.scene.run(200);
  for (const Form form : {Form::plain, Form::ambient_strain, Form::split_squeeze}) {
    SCOPED_TRACE(static_cast<int>(form));
    const Step one = step_of(sys, form, 1);
    EXPECT_GT(one.contacts, 300);
    EXPECT_GT(max_abs(one.sl), 0.0);
    if (form == Form::split_squeeze) {
      EXPECT_GT(one.squeeze, 1000u);
    }
    for (const int threads : {2, 3}) {
      SCOPED_TRACE(threads);
      expect_same(step_of(sys, form, threads), one);
    }
  }
}

TEST(PairLoop, PerParticleStressesSumToTheVirialOnThreads) {
  // Half of each pair's d (x) f goes to each particle, so the particles' stresses sum to the
  // virial; the halves on partners in other ranges reach them only through the ranges' slots.
  auto sys = test::sheared_packing(1200, 0.56, 0.5, 0.5, 4, true);
  sys.scene.run(100);
  for (const int threads : {1, 3}) {
    SCOPED_TRACE(threads);
    const Step s = step_of(sys, Form::plain, threads);
    EXPECT_LE((sum_of(s.sc) + s.wc).cwiseAbs().maxCoeff(), 1e-10 * s.wc.cwiseAbs().maxCoeff());
    EXPECT_LE((sum_of(s.sl) + s.wl).cwiseAbs().maxCoeff(), 1e-10 * s.wl.cwiseAbs().maxCoeff());
  }
}

TEST(PairLoop, ThreadedSumsRepeatBitForBit) {
  // The ranges' virials and contact counts are summed in range order, not in the order the
  // threads finish (with three or more terms that order changes the rounding).
  auto sys = test::sheared_packing(1200, 0.56, 0.5, 0.5, 4, true);
  sys.scene.run(100);
  const Step first = step_of(sys, Form::ambient_strain, 3);
  for (int k = 0; k < 8; ++k) {
    const Step again = step_of(sys, Form::ambient_strain, 3);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        ASSERT_EQ(again.wc(a, b), first.wc(a, b)) << k;
        ASSERT_EQ(again.wl(a, b), first.wl(a, b)) << k;
      }
    ASSERT_EQ(again.f, first.f) << k;
    ASSERT_EQ(again.sc, first.sc) << k;
  }
  EXPECT_NE(first.wc(0, 1), 0.0);
}
