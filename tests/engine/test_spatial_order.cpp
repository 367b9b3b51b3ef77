// Sorting the particles in spatial order (Scene::sort_particles, sort_every) changes where
// they sit in memory and nothing else: the same run by particle id, contact history and
// warm-start impulses carried, rigid bodies kept whole, checkpoints continuing exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <numeric>
#include <random>

#include "bodies/rigid_body_integrator.hpp"
#include "core/spatial_order.hpp"
#include "helpers.hpp"
#include "io/checkpoint.hpp"
#include "setup/rod_packing.hpp"

using namespace densus;

namespace {

std::vector<Index> shuffled(Index n, std::uint64_t seed) {
  std::vector<Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(seed);
  std::shuffle(order.begin(), order.end(), rng);
  return order;
}

// Largest distance between the positions of equal ids in two scenes, and the largest
// velocity difference relative to the largest speed.
struct Difference {
  double x = 0, v = 0;
};
Difference by_id(const Scene& a, const Scene& b) {
  const auto wa = a.particles.index_of_id(), wb = b.particles.index_of_id();
  Difference d;
  double vmax = 0;
  for (std::size_t id = 0; id < wa.size(); ++id) {
    const auto i = static_cast<std::size_t>(wa[id]), j = static_cast<std::size_t>(wb[id]);
    Vec3 dx = a.particles.x[i] - b.particles.x[j];
    a.box.minimum_image(dx);
    d.x = std::max(d.x, dx.norm());
    d.v = std::max(d.v, (a.particles.v[i] - b.particles.v[j]).norm());
    vmax = std::max(vmax, a.particles.v[i].norm());
  }
  d.v /= vmax;
  return d;
}

// Pairs in contact with a stretched spring, for the checks that history is carried.
Index stretched_springs(const NeighbourList& nl) {
  Index k = 0;
  for (const Vec3& s : nl.pair_state()) k += s.squaredNorm() > 0 ? 1 : 0;
  return k;
}

// The sort key, written out again: (slab in y, slab in z, cell in x), of width the largest
// diameter.
std::array<long, 3> cell_key(const Scene& s, const Vec3& x) {
  const auto& r = s.particles.radius;
  const double cell = 2 * *std::max_element(r.begin(), r.end());
  const Vec3& L = s.box.edges();
  long c[3];
  for (int d = 0; d < 3; ++d) {
    const long n = std::max(1L, static_cast<long>(std::floor(L[d] / cell)));
    c[d] =
        std::clamp(static_cast<long>(std::floor(x[d] / L[d] * static_cast<double>(n))), 0L, n - 1);
  }
  return {c[1], c[2], c[0]};
}

}  // namespace

TEST(SpatialOrder, SortedRunIsTheSameRunByParticleId) {
  // Frictional (springs whose ends swap when relabelled) and implicit squeeze (warm-start
  // impulses per pair): a history that did not follow its pair would change the forces at
  // O(1), far above the rounding differences that a new summation order makes.
  for (const std::string integrator : {"explicit", "implicit"}) {
    SCOPED_TRACE(integrator);
    auto plain = test::sheared_packing(400, 0.56, 0.5, 0.05, 3, true, integrator);
    auto sorted = test::sheared_packing(400, 0.56, 0.5, 0.05, 3, true, integrator);
    const Index warm = integrator == "explicit" ? 2000 : 200;
    plain.scene.run(warm);
    sorted.scene.run(warm);
    ASSERT_GT(stretched_springs(sorted.pairs->neighbours()), 20);
    // Scramble, then sort every few steps on: each relabelling moves every pair's history.
    sorted.scene.reorder(shuffled(400, 11));
    sorted.scene.set_sort_every(7);
    EXPECT_FALSE(sorted.scene.particles.in_id_order());
    plain.scene.run(warm / 4);
    sorted.scene.run(warm / 4);
    const Difference d = by_id(plain.scene, sorted.scene);
    // Explicit: the same run to rounding (measured 9e-16, 1.2e-15). Implicit: the
    // Gauss-Seidel passes visit the pairs in an order that follows the indices and stop at a
    // tolerance (1e-3 of max |J|), so the runs differ at that level (measured 3.3e-6 and
    // 5.7e-5 after 50 steps). A spring not negated when its pair's ends swap gives 3.9e-4
    // and 2.5e-3 (explicit), 1.4e-3 and 1.4e-2 (implicit).
    const bool exact = integrator == "explicit";
    EXPECT_LT(d.x, exact ? 1e-12 : 3e-5);
    EXPECT_LT(d.v, exact ? 1e-10 : 5e-4);
    const Observables a = plain.scene.observables(), b = sorted.scene.observables();
    EXPECT_NEAR(b.pressure / a.pressure, 1, exact ? 1e-10 : 1e-3);
    EXPECT_NEAR(b.mu / a.mu, 1, exact ? 1e-10 : 1e-3);
    EXPECT_EQ(a.contact_number, b.contact_number);
  }
}

TEST(SpatialOrder, OrderFollowsCellsInYThenZThenX) {
  auto sys = test::sheared_packing(500, 0.55, 0.2, 0.05, 2);
  sys.scene.reorder(shuffled(500, 3));
  sys.scene.sort_particles();
  const Particles& p = sys.scene.particles;
  for (Index i = 1; i < p.size(); ++i)
    EXPECT_LE(cell_key(sys.scene, p.x[i - 1]), cell_key(sys.scene, p.x[i])) << i;
  // Neighbours close in memory: the mean index distance of listed pairs is a small fraction
  // of N (about N / (cells in y) for slabs; a random order gives N / 3).
  sys.scene.run(1);
  const auto& nl = sys.pairs->neighbours();
  double gap = 0;
  for (Index i = 0; i < p.size(); ++i)
    for (std::int64_t k = nl.offsets()[i]; k < nl.offsets()[i + 1]; ++k)
      gap += static_cast<double>(nl.partners()[k] - i);
  EXPECT_LT(gap / static_cast<double>(nl.pair_count()), 0.2 * static_cast<double>(p.size()));
}

TEST(SpatialOrder, CheckpointOfASortedRunContinuesExactly) {
  auto ref = test::sheared_packing(200, 0.58, 0.3, 0.05, 4, false, "implicit");
  ref.scene.set_sort_every(30);
  ref.scene.run(400);
  auto first = test::sheared_packing(200, 0.58, 0.3, 0.05, 4, false, "implicit");
  first.scene.set_sort_every(30);
  first.scene.run(200);
  ASSERT_FALSE(first.scene.particles.in_id_order());
  const auto fn = test::unique_temp_path("densus_sorted_ckpt_test.h5");
  save_checkpoint(capture_checkpoint(first.scene, first.pairs.get()), fn);
  // A fresh scene, in id order, takes the checkpoint's order and continues bit for bit.
  auto second = test::sheared_packing(200, 0.58, 0.3, 0.05, 4, false, "implicit");
  second.scene.set_sort_every(30);
  restore_checkpoint(load_checkpoint(fn), second.scene, second.pairs.get());
  std::filesystem::remove(fn);
  EXPECT_EQ(second.scene.particles.id, first.scene.particles.id);
  second.scene.run(200);
  EXPECT_EQ(second.scene.particles.id, ref.scene.particles.id);
  for (Index i = 0; i < ref.scene.particles.size(); ++i) {
    EXPECT_EQ(ref.scene.particles.x[i], second.scene.particles.x[i]) << i;
    EXPECT_EQ(ref.scene.particles.v[i], second.scene.particles.v[i]) << i;
  }
}

TEST(SpatialOrder, RigidBodiesMoveAsOneUnit) {
  Scene s(Box(24, 24, 24), std::make_shared<SimpleShear>(0.01, 24.0));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int ix = 0; ix < 4; ++ix)
    for (int iy = 0; iy < 4; ++iy)
      for (int iz = 0; iz < 4; ++iz) {
        const Vec3 r = 6.0 * Vec3(ix + 0.5, iy + 0.5, iz + 0.5);
        if ((ix + iy + iz) % 3 == 0) {
          s.particles.add(r, 1.0, 1.0);
        } else {
          const Quat q(Eigen::AngleAxisd(3 * u(rng), Vec3(u(rng), u(rng), 1).normalized()));
          s.bodies.add_rod(s.particles, s.box, RodShape::preset(2.0), r, q, 1.0);
        }
      }
  s.bodies.place_all_members(s.particles, s.box);
  // Bodies in reverse order of creation: a unit order that is not the spatial one.
  std::vector<Index> reverse;
  for (Index b = s.bodies.size() - 1; b >= 0; --b)
    for (Index k = 0; k < s.bodies.count[b]; ++k) reverse.push_back(s.bodies.first[b] + k);
  for (Index i = 0; i < s.particles.size(); ++i)
    if (s.particles.body[i] < 0) reverse.push_back(i);
  s.reorder(reverse);
  s.sort_particles();
  const Particles& p = s.particles;
  for (Index b = 0; b < s.bodies.size(); ++b)
    for (Index k = 0; k < s.bodies.count[b]; ++k) {
      EXPECT_EQ(p.body[s.bodies.first[b] + k], b);
      // Members keep their order: body-frame offsets stay attached to the right member.
      if (k > 0) {
        EXPECT_EQ(p.id[s.bodies.first[b] + k], p.id[s.bodies.first[b]] + k);
      }
    }
  // Units (spheres, bodies by their centres) in slab order.
  std::vector<std::array<long, 3>> keys;
  for (Index i = 0; i < p.size(); ++i)
    if (p.body[i] < 0)
      keys.push_back(cell_key(s, p.x[i]));
    else if (s.bodies.first[p.body[i]] == i)
      keys.push_back(cell_key(s, s.bodies.x[p.body[i]]));
  EXPECT_EQ(keys.size(), static_cast<std::size_t>(64));
  for (std::size_t k = 1; k < keys.size(); ++k) EXPECT_LE(keys[k - 1], keys[k]) << k;
  // The members' positions still follow from their bodies.
  Particles before = s.particles;
  s.bodies.place_all_members(s.particles, s.box);
  for (Index i = 0; i < p.size(); ++i) EXPECT_NEAR((p.x[i] - before.x[i]).norm(), 0, 1e-12);
}

TEST(SpatialOrder, BadOrdersAreRefusedAndLeaveTheSceneIntact) {
  Scene s(Box(20, 20, 20), std::make_shared<SimpleShear>(0.01, 20.0));
  s.bodies.add_rod(s.particles, s.box, RodShape::preset(2.0), Vec3(10, 10, 10), Quat::Identity(),
                   1.0);
  s.particles.add(Vec3(3, 3, 3), 1.0, 1.0);
  const Index n = s.particles.size();
  ASSERT_GE(n, 3);
  const Particles before = s.particles;
  auto expect_message = [&](const std::vector<Index>& order, const std::string& needle) {
    try {
      s.reorder(order);
      ADD_FAILURE() << "no error for " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
    EXPECT_EQ(s.particles.id, before.id);
    EXPECT_EQ(s.bodies.first[0], 0);
  };
  std::vector<Index> identity(static_cast<std::size_t>(n));
  std::iota(identity.begin(), identity.end(), 0);
  expect_message(std::vector<Index>(identity.begin(), identity.end() - 1), "particle order has");
  auto twice = identity;
  twice[1] = 0;
  expect_message(twice, "not a permutation");
  auto split = identity;  // the free sphere between two members of the rod
  std::swap(split[1], split[static_cast<std::size_t>(n - 1)]);
  expect_message(split, "splits the members of rigid body 0");
  try {
    s.set_sort_every(-1);
    ADD_FAILURE() << "no error for sort_every -1";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sort_every"), std::string::npos) << e.what();
  }
}

TEST(SpatialOrder, SortedRodsRunIsTheSameRunByParticleId) {
  // Rods and spheres in shear, frictional contacts with drag: sorted every 5 steps from a scrambled
  // body order, against the same scene never sorted.
  auto make = [] {
    RodPackingParams rp;
    rp.phi = 0.56;
    rp.n_spheres = 20;
    rp.seed = 5;
    const Box box = box_for_rods(60, rp, Vec3(1, 1, 1));
    const RodPacking pk = rod_packing(box, 60, rp);
    auto s =
        std::make_unique<Scene>(pk.box, std::make_shared<SimpleShear>(0.05, pk.box.edges().y()));
    add_to_scene(pk, *s);
    // Random velocities on top of the flow, so that contacts form within the few steps.
    std::mt19937_64 rng(9);
    std::normal_distribution<double> g(0, 0.3);
    for (Index b = 0; b < s->bodies.size(); ++b)
      s->bodies.set_velocity(b, Vec3(s->flow().ux(s->bodies.x[b].y()) + g(rng), g(rng), g(rng)),
                             Vec3(g(rng), g(rng), g(rng)));
    s->bodies.place_all_members(s->particles, s->box);
    ContactParams con;  // no lubrication, so that contacts form within the few steps
    con.mu_p = 0.5;
    s->forces = {std::make_shared<PairForces>(std::nullopt, con, 0.3),
                 std::make_shared<StokesDrag>()};
    test::integrate(*s);  // (with the bodies' update)
    s->choose_time_step();
    return s;
  };
  auto plain = make(), sorted = make();
  plain->run(300);
  sorted->run(300);
  ASSERT_GT(stretched_springs(dynamic_cast<PairForces&>(*sorted->forces[0]).neighbours()), 10);
  // Units in reverse order (every body's pairs relabelled), then sorted every 5 steps.
  std::vector<Index> reverse;
  const Particles& sp = sorted->particles;
  for (Index i = sp.size() - 1; i >= 0; --i) {
    const auto b = sp.body[i];
    if (b < 0) {
      reverse.push_back(i);
    } else if (sorted->bodies.first[b] + sorted->bodies.count[b] - 1 == i) {
      for (Index k = 0; k < sorted->bodies.count[b]; ++k)
        reverse.push_back(sorted->bodies.first[b] + k);
    }
  }
  sorted->reorder(reverse);
  sorted->set_sort_every(5);
  plain->run(300);
  sorted->run(300);
  EXPECT_FALSE(sorted->particles.in_id_order());
  const Difference d = by_id(*plain, *sorted);
  EXPECT_LT(d.x, 1e-12);
  EXPECT_LT(d.v, 1e-10);
  for (Index b = 0; b < plain->bodies.size(); ++b) {
    EXPECT_NEAR((plain->bodies.x[b] - sorted->bodies.x[b]).norm(), 0, 1e-12);
    EXPECT_NEAR((plain->bodies.L[b] - sorted->bodies.L[b]).norm(), 0, 1e-12);
  }
  EXPECT_GT(plain->observables().contact_number, 0.1);  // the rods do touch
  EXPECT_NEAR(sorted->observables().pressure / plain->observables().pressure, 1, 1e-10);
}
