// The pair-law registry (forces/pair_law.hpp, pair_loop.hpp, pair_law_engine.hpp): a law
// defined here, in the test, is applied by the generic pair loop through one registration
// line, without any edit of the loop; and the built-in laws through the same mechanism give
// PairForces' forces bit for bit.
#include <gtest/gtest.h>

#include <random>

#include "forces/pair_law_engine.hpp"
#include "helpers.hpp"

using namespace densus;

namespace {

// Soft harmonic repulsion: f_i = -k (reach a' - h) n for h < reach a' (a' = min radius), i.e.
// the pair is pushed apart by a spring that is at rest at the gap reach a'. Central, no
// velocity, no history, counted in the contact stress but not as a contact.
struct SoftRepulsion {
  double k = 50.0;
  double range = 0.2;  // units of a'

  static constexpr PairRange kRange = PairRange::gap;
  static constexpr StressPart kStress = StressPart::contact;
  static constexpr bool kHistory = false;
  static constexpr bool kContact = false;
  double reach() const { return range; }
  bool needs_velocity() const { return false; }
  bool torques() const { return false; }
  DENSUS_PAIR_KERNEL bool force(const PairGeometry& g, const PairSite&, PairForce& out) const {
    out.f_i -= k * (range * g.a_min - g.h) * g.n;
    return true;
  }
};
static_assert(PairLaw<SoftRepulsion>);

// The registrations: the test's law alone, with the built-in contact, with both built-in laws.
using SoftPairs = PairLawEngine<SoftRepulsion>;
using SoftContactPairs = PairLawEngine<HookeanContactLaw, SoftRepulsion>;
using AllPairs = PairLawEngine<LubricationLaw, HookeanContactLaw, SoftRepulsion>;
using BuiltinPairs = PairLawEngine<LubricationLaw, HookeanContactLaw>;

// The formula by brute force over all pairs (minimum image): forces and the virial
// W = sum r_ij (x) F_ij (F_ij the force on j).
struct Reference {
  std::vector<Vec3> f;
  Mat3 virial = Mat3::Zero();
};
Reference brute_force(const Scene& s, const SoftRepulsion& law) {
  const auto& p = s.particles;
  Reference ref;
  ref.f.assign(static_cast<std::size_t>(p.size()), Vec3::Zero());
  for (Index i = 0; i < p.size(); ++i)
    for (Index j = i + 1; j < p.size(); ++j) {
      Vec3 d = p.x[j] - p.x[i];
      s.box.minimum_image(d);
      const double r = d.norm(), a_min = std::min(p.radius[i], p.radius[j]);
      const double h = r - p.radius[i] - p.radius[j];
      if (h >= law.range * a_min) continue;
      const Vec3 fj = law.k * (law.range * a_min - h) * d / r;
      ref.f[static_cast<std::size_t>(i)] -= fj;
      ref.f[static_cast<std::size_t>(j)] += fj;
      ref.virial += d * fj.transpose();
    }
  return ref;
}

// A random bidisperse cluster in a periodic box, most pairs near or within the soft range.
Scene random_cluster(std::uint64_t seed, Index n = 60) {
  Scene s = test::still_scene(12);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 12.0), v(-0.3, 0.3);
  while (s.particles.size() < n) {
    const Vec3 x(u(rng), u(rng), u(rng));
    const double a = s.particles.size() % 2 ? 1.4 : 1.0;
    bool ok = true;  // no deep overlaps (the contact kernel would be far outside its regime)
    for (Index j = 0; j < s.particles.size(); ++j) {
      Vec3 d = s.particles.x[j] - x;
      s.box.minimum_image(d);
      if (d.norm() < 0.98 * (a + s.particles.radius[j])) ok = false;
    }
    if (!ok) continue;
    const Index k = s.particles.add(x, a, 1.0);
    s.particles.v[k] = Vec3(v(rng), v(rng), v(rng));
    s.particles.w[k] = Vec3(v(rng), v(rng), v(rng));
  }
  s.set_dt(1e-4);
  return s;
}

}  // namespace

TEST(PairLaws, RegisteredLawMatchesItsFormulaForTwoSpheres) {
  const SoftRepulsion law{50.0, 0.2};
  for (double h : {-0.01, 0.05, 0.15, 0.25}) {  // the last beyond the reach 0.2 a' = 0.2
    Scene s = test::still_scene(20);
    s.particles.add(Vec3(10, 10, 10), 1.0, 1.0);
    s.particles.add(Vec3(10, 10 + 2.4 + h, 10), 1.4, 1.0);  // n = +y
    s.forces = {std::make_shared<SoftPairs>(law), std::make_shared<test::StressRequest>()};
    s.set_dt(1e-4);
    s.run(1);
    const double fj = h < 0.2 ? 50.0 * (0.2 - h) : 0.0;  // on j, along +y
    EXPECT_NEAR(s.particles.f[0].y(), -fj, 1e-12) << "h " << h;
    EXPECT_NEAR(s.particles.f[1].y(), fj, 1e-12) << "h " << h;
    EXPECT_EQ(s.particles.f[0].x(), 0.0);
    EXPECT_EQ(s.particles.t[0].norm() + s.particles.t[1].norm(), 0.0);
    // W = r_ij (x) F_ij, in the contact part (the law's stress part), not a contact.
    const double r = 2.4 + h;
    EXPECT_NEAR(s.sums.virial_contact(1, 1), r * fj, 1e-12) << "h " << h;
    EXPECT_NEAR(s.sums.virial_contact.norm(), r * fj, 1e-12);
    EXPECT_EQ(s.sums.virial_lubrication.norm(), 0.0);
    EXPECT_EQ(s.sums.contacts, 0);
    // The per-particle stresses split -W equally.
    EXPECT_NEAR(s.particles.stress_contact[0](1, 1), -0.5 * r * fj, 1e-12);
    EXPECT_NEAR(s.particles.stress_contact[1](1, 1), -0.5 * r * fj, 1e-12);
  }
}

TEST(PairLaws, RegisteredLawObeysNewtonsThirdLawAndItsVirialOnARandomCluster) {
  const SoftRepulsion law{50.0, 0.2};
  for (std::uint64_t seed : {1, 2, 3}) {
    Scene s = random_cluster(seed);
    auto engine = std::make_shared<SoftPairs>(law);
    s.forces = {engine};
    s.run(1);
    const Reference ref = brute_force(s, law);
    Vec3 total = Vec3::Zero();
    double scale = 0;
    for (Index i = 0; i < s.particles.size(); ++i) {
      total += s.particles.f[i];
      scale = std::max(scale, s.particles.f[i].norm());
      EXPECT_NEAR((s.particles.f[i] - ref.f[static_cast<std::size_t>(i)]).norm(), 0, 1e-12)
          << "seed " << seed << " particle " << i;
    }
    ASSERT_GT(scale, 1.0) << "the cluster has pairs within the reach";
    EXPECT_LT(total.norm(), 1e-12 * scale) << "seed " << seed;
    EXPECT_NEAR((s.sums.virial_contact - ref.virial).norm(), 0, 1e-11 * ref.virial.norm());
    EXPECT_GT(engine->neighbours().pair_count(), 0u);
  }
}

// With a built-in law: the contact keeps its history and its count, the soft law adds to the
// same (contact) stress part.
TEST(PairLaws, RegisteredLawAddsToTheBuiltInContact) {
  const SoftRepulsion law{50.0, 0.2};
  ContactParams con;
  con.mu_p = 0.3;
  Scene s = random_cluster(4);
  Scene c = s;  // contact alone (PairForces)
  s.forces = {std::make_shared<SoftContactPairs>(HookeanContactLaw{con}, law)};
  c.forces = {std::make_shared<PairForces>(std::nullopt, con)};
  for (int step = 0; step < 3; ++step) {  // springs load over steps (no integrator)
    s.run(1);
    c.run(1);
  }
  const Reference ref = brute_force(s, law);
  for (Index i = 0; i < s.particles.size(); ++i) {
    EXPECT_NEAR((s.particles.f[i] - c.particles.f[i] - ref.f[static_cast<std::size_t>(i)]).norm(),
                0, 1e-10);
    EXPECT_NEAR((s.particles.t[i] - c.particles.t[i]).norm(), 0, 1e-12);
  }
  EXPECT_GT(c.sums.contacts, 0);
  EXPECT_EQ(s.sums.contacts, c.sums.contacts);
  EXPECT_NEAR((s.sums.virial_contact - c.sums.virial_contact - ref.virial).norm(), 0, 1e-9);
}

// The built-in laws through PairLawEngine are PairForces bit for bit; with the soft law added
// (a second gap law, shorter or longer than the lubrication: each tests its own range) the
// difference is the soft law's formula.
TEST(PairLaws, BuiltInLawsThroughTheRegistryAreBitIdenticalToPairForces) {
  auto sys = test::sheared_packing(300, 0.56, 0.2, 0.3, 5, /*log_term=*/true);
  sys.scene.run(400);  // contacts and springs
  LubricationParams lub;
  lub.log_term = true;
  ContactParams con;
  con.mu_p = 0.2;
  auto one_step = [&](std::shared_ptr<Engine> e) {
    Scene s = sys.scene;
    s.forces = {e, std::make_shared<test::StressRequest>()};
    s.run(1);
    return s;
  };
  // The contact history of the sheared run, copied into each engine's list.
  auto with_history = [&](NeighbourList& list, const Scene& s) {
    list.build(s.particles, s.box);
    const NeighbourList& from = sys.pairs->neighbours();
    for (Index i = 0; i < s.particles.size(); ++i)
      for (auto k = from.offsets()[i]; k < from.offsets()[i + 1]; ++k)
        if (from.pair_state()[k].squaredNorm() > 0)
          list.set_pair_state(i, from.partners()[k], from.pair_state()[k]);
  };
  auto pf = std::make_shared<PairForces>(lub, con);
  with_history(pf->neighbours(), sys.scene);
  const Scene a = one_step(pf);
  auto builtin = std::make_shared<BuiltinPairs>(LubricationLaw{lub}, HookeanContactLaw{con});
  with_history(builtin->neighbours(), sys.scene);
  const Scene b = one_step(builtin);
  ASSERT_GT(a.sums.contacts, 10);
  for (Index i = 0; i < a.particles.size(); ++i) {
    ASSERT_EQ(a.particles.f[i], b.particles.f[i]) << i;
    ASSERT_EQ(a.particles.t[i], b.particles.t[i]) << i;
    ASSERT_EQ(a.particles.stress_lubrication[i], b.particles.stress_lubrication[i]) << i;
  }
  EXPECT_EQ(a.sums.virial_contact, b.sums.virial_contact);
  EXPECT_EQ(a.sums.virial_lubrication, b.sums.virial_lubrication);
  EXPECT_EQ(a.sums.contacts, b.sums.contacts);

  for (double range : {0.2, 0.8}) {
    const SoftRepulsion law{5.0, range};
    auto all = std::make_shared<AllPairs>(LubricationLaw{lub}, HookeanContactLaw{con}, law);
    with_history(all->neighbours(), sys.scene);
    const Scene c = one_step(all);
    Scene before = sys.scene;  // the state the step's forces were computed on
    const Reference ref = brute_force(before, law);
    double scale = 0;
    for (Index i = 0; i < a.particles.size(); ++i) {
      const Vec3 soft = c.particles.f[i] - a.particles.f[i];
      scale = std::max(scale, ref.f[static_cast<std::size_t>(i)].norm());
      EXPECT_NEAR((soft - ref.f[static_cast<std::size_t>(i)]).norm(), 0,
                  1e-9 * (1 + a.particles.f[i].norm()))
          << "range " << range << " particle " << i;
      EXPECT_NEAR((c.particles.t[i] - a.particles.t[i]).norm(), 0,
                  1e-9 * (1 + a.particles.t[i].norm()));
    }
    ASSERT_GT(scale, 0.1) << "range " << range;
    EXPECT_NEAR((c.sums.virial_lubrication - a.sums.virial_lubrication).norm(), 0,
                1e-9 * a.sums.virial_lubrication.norm());
    EXPECT_EQ(c.sums.contacts, a.sums.contacts);
  }
}

TEST(PairLaws, DisengagedLawIsNotApplied) {
  Scene s = random_cluster(5);
  Scene c = s;
  s.forces = {std::make_shared<SoftContactPairs>(std::nullopt, SoftRepulsion{})};
  c.forces = {std::make_shared<SoftPairs>(SoftRepulsion{})};
  s.run(1);
  c.run(1);
  for (Index i = 0; i < s.particles.size(); ++i) EXPECT_EQ(s.particles.f[i], c.particles.f[i]);
  EXPECT_EQ(s.sums.contacts, 0);
}

TEST(PairLaws, SplitSqueezeNeedsPairForces) {
  LubricationLaw lub{LubricationParams{}, /*split=*/true};
  EXPECT_THROW((void)std::make_shared<BuiltinPairs>(lub, std::nullopt), InputError);
}

// The registered law runs in the fused, vectorised loop (forces/pair_batch_loop.hpp) with no
// edit of it: its force() in each lane, beside the built-in laws' lane kernels. Fast path on
// and off give the same forces, torques, virials, contact count and springs, step after step,
// and the fused loop did compute those steps (its active list was built).
TEST(PairLaws, RegisteredLawRunsInTheFusedLoop) {
  auto sys = test::sheared_packing(300, 0.56, 0.2, 0.3, 5, /*log_term=*/true);
  sys.scene.run(200);  // contacts and springs
  LubricationParams lub;
  lub.log_term = true;
  ContactParams con;
  con.mu_p = 0.2;
  for (double range : {0.2, 0.8}) {  // shorter and longer than the lubrication
    const SoftRepulsion law{5.0, range};
    auto fast = std::make_shared<AllPairs>(LubricationLaw{lub}, HookeanContactLaw{con}, law);
    auto generic = std::make_shared<AllPairs>(LubricationLaw{lub}, HookeanContactLaw{con}, law);
    generic->set_fast_path(false);
    Scene a = sys.scene, b = sys.scene;
    a.forces = {fast};
    b.forces = {generic};
    for (int step = 0; step < 5; ++step) {  // springs load over steps (no integrator)
      a.run(1);
      b.run(1);
      double scale = 0, tscale = 0;
      for (Index i = 0; i < a.particles.size(); ++i) {
        scale = std::max(scale, b.particles.f[i].norm());
        tscale = std::max(tscale, b.particles.t[i].norm());
      }
      for (Index i = 0; i < a.particles.size(); ++i) {
        EXPECT_LE((a.particles.f[i] - b.particles.f[i]).norm(), 1e-11 * scale)
            << "range " << range << " step " << step << " particle " << i;
        EXPECT_LE((a.particles.t[i] - b.particles.t[i]).norm(), 1e-11 * tscale)
            << "range " << range << " step " << step << " particle " << i;
      }
      EXPECT_EQ(a.sums.contacts, b.sums.contacts);
      EXPECT_LE((a.sums.virial_contact - b.sums.virial_contact).norm(),
                1e-11 * b.sums.virial_contact.norm());
      EXPECT_LE((a.sums.virial_lubrication - b.sums.virial_lubrication).norm(),
                1e-11 * b.sums.virial_lubrication.norm());
    }
    EXPECT_GT(a.sums.contacts, 10);
    EXPECT_GT(fast->batch().active().builds(), 0);
    EXPECT_EQ(generic->batch().active().builds(), 0);
    // and the soft law's share is its formula
    Scene c = sys.scene;
    auto builtin = std::make_shared<BuiltinPairs>(LubricationLaw{lub}, HookeanContactLaw{con});
    c.forces = {builtin};
    Scene d = sys.scene;
    d.forces = {std::make_shared<AllPairs>(LubricationLaw{lub}, HookeanContactLaw{con}, law)};
    c.run(1);
    d.run(1);
    const Reference ref = brute_force(sys.scene, law);
    for (Index i = 0; i < c.particles.size(); ++i)
      EXPECT_NEAR((d.particles.f[i] - c.particles.f[i] - ref.f[static_cast<std::size_t>(i)]).norm(),
                  0, 1e-9 * (1 + c.particles.f[i].norm()))
          << "range " << range << " particle " << i;
  }
}

// Alone (a scalar lane only, no built-in lane kernel), fused and generic agree too.
TEST(PairLaws, RegisteredLawAloneInTheFusedLoop) {
  for (std::uint64_t seed : {1, 2}) {
    Scene a = random_cluster(seed), b = a;
    auto fast = std::make_shared<SoftPairs>(SoftRepulsion{});
    auto generic = std::make_shared<SoftPairs>(SoftRepulsion{});
    generic->set_fast_path(false);
    a.forces = {fast};
    b.forces = {generic};
    a.run(1);
    b.run(1);
    for (Index i = 0; i < a.particles.size(); ++i)
      EXPECT_NEAR((a.particles.f[i] - b.particles.f[i]).norm(), 0, 1e-12) << i;
    EXPECT_NEAR((a.sums.virial_contact - b.sums.virial_contact).norm(), 0,
                1e-12 * b.sums.virial_contact.norm());
    EXPECT_GT(fast->batch().active().builds(), 0);
  }
}

// The registered engine's list, with its springs, is the scene's per-pair state, as PairForces'.
TEST(PairLaws, RegisteredEngineKeepsItsListInTheScene) {
  Scene s = random_cluster(1);
  ContactParams con;
  con.mu_p = 0.5;
  auto e = std::make_shared<SoftContactPairs>(HookeanContactLaw{con}, SoftRepulsion{});
  s.forces = {e};
  s.run(3);
  EXPECT_EQ(&e->neighbours(), &s.pair_state().list());
  EXPECT_TRUE(s.pair_state().claimed());
  EXPECT_GT(s.pair_state().list().pair_count(), 0u);
  const Scene copy = s;  // a copy has its own
  EXPECT_NE(&copy.pair_state().list(), &s.pair_state().list());
  EXPECT_EQ(copy.pair_state().list().pair_count(), s.pair_state().list().pair_count());
}

// A law added to the scenes' list of laws (PairForces is PairLawEngine<LubricationLaw,
// HookeanContactLaw>) runs the scenes' whole path: the split squeeze solved by the integrator's
// LubricationSplitting, the fused loop. At zero stiffness it leaves the built-in run as it is.
TEST(PairLaws, LawAddedToTheScenesListRunsWithTheSplitSqueeze) {
  auto sys = test::sheared_packing(300, 0.56, 0.2, 0.3, 5, /*log_term=*/false, "implicit");
  sys.scene.run(100);
  const LubricationParams lub = *sys.pairs->lubrication();
  const ContactParams con = *sys.pairs->contact();
  auto run_with = [&](auto engine) {
    Scene s = sys.scene;
    auto split = std::make_shared<LubricationSplitting>(engine);
    s.forces = {engine, std::make_shared<StokesDrag>()};
    test::integrate(s, split);
    s.run(20);
    return std::make_pair(std::move(s), split);
  };
  const auto [a, split_a] = run_with(std::make_shared<PairForces>(lub, con));
  auto all = std::make_shared<AllPairs>(LubricationLaw{lub}, HookeanContactLaw{con},
                                        SoftRepulsion{0.0, 0.2});
  const auto [b, split_b] = run_with(all);
  EXPECT_TRUE(all->squeeze_split());
  EXPECT_GT(all->batch().active().builds(), 0);  // the fused loop ran
  ASSERT_GT(split_b->impulses().size(), 100u);
  ASSERT_EQ(split_a->impulses().size(), split_b->impulses().size());
  for (Index i = 0; i < a.particles.size(); ++i)
    ASSERT_NEAR((a.particles.x[i] - b.particles.x[i]).norm(), 0, 1e-9) << i;
  EXPECT_NEAR((a.sums.virial_lubrication - b.sums.virial_lubrication).norm(), 0,
              1e-6 * a.sums.virial_lubrication.norm());
  EXPECT_EQ(a.sums.contacts, b.sums.contacts);
}
