// Lubrication kernel against SPEC §3.2 and the pair loop's Newton's third law.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "forces/lubrication.hpp"
#include "helpers.hpp"

using namespace densus;

namespace {
// Two spheres on the x axis, j approaching i at speed `approach` (v_n = -approach).
PairGeometry approach_pair(double ai, double aj, double h, double approach) {
  const double r = ai + aj + h;
  return make_pair_geometry(Vec3(r, 0, 0), r, Vec3(-approach, 0, 0), ai, aj, Vec3::Zero(),
                            Vec3::Zero());
}
double squeeze_formula(double ai, double aj, double h_eff, double vn) {
  const double ared = ai * aj / (ai + aj);
  return 6 * pi * ared * ared / h_eff * vn;  // eta = 1
}
}  // namespace

class Squeeze : public ::testing::TestWithParam<std::pair<double, double>> {};

TEST_P(Squeeze, MatchesFormulaPlateauAndCutoff) {
  const auto [ai, aj] = GetParam();
  const double a_min = std::min(ai, aj);
  LubricationParams p;
  p.log_term = false;
  for (double h_rel : {0.4, 0.1, 0.01, 0.002}) {
    PairForce out;
    const double h = h_rel * a_min;
    ASSERT_TRUE(lubrication_force(p, approach_pair(ai, aj, h, 0.3), out));
    // Force on i along x: j approaches (v_n = -0.3), i is pushed away, towards -x.
    EXPECT_NEAR(out.f_i.x(), squeeze_formula(ai, aj, h, -0.3), 1e-12 * std::abs(out.f_i.x()));
    EXPECT_LT(out.f_i.x(), 0);
    EXPECT_NEAR(out.f_i.y(), 0, 1e-15);
  }
  // Plateau: below h_c a' (and in overlap) the force is frozen at its h_c value.
  const double plateau = squeeze_formula(ai, aj, 1e-3 * a_min, -0.3);
  for (double h_rel : {1e-3, 5e-4, 1e-5, -0.01}) {
    PairForce out;
    lubrication_force(p, approach_pair(ai, aj, h_rel * a_min, 0.3), out);
    EXPECT_NEAR(out.f_i.x(), plateau, 1e-12 * std::abs(plateau)) << "h/a' = " << h_rel;
  }
  // Cut-off: nothing beyond h_out a' = 0.5 a'.
  PairForce in, beyond;
  EXPECT_TRUE(lubrication_force(p, approach_pair(ai, aj, 0.499 * a_min, 0.3), in));
  EXPECT_FALSE(lubrication_force(p, approach_pair(ai, aj, 0.501 * a_min, 0.3), beyond));
  EXPECT_EQ(beyond.f_i.norm(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(EqualAndUnequal, Squeeze,
                         ::testing::Values(std::pair{1.0, 1.0}, std::pair{1.0, 1.4},
                                           std::pair{1.4, 1.0}, std::pair{1.4, 1.4}));

TEST(LubricationLog, ShearTermFormulaAndTorques) {
  LubricationParams p;  // log term on
  const double ai = 1.0, aj = 1.4, h = 0.02;
  const double r = ai + aj + h;
  // j slides past i along +y with speed 0.1, no rotation: v_t = 0.1 y^, v_n = 0.
  const PairGeometry g =
      make_pair_geometry(Vec3(r, 0, 0), r, Vec3(0, 0.1, 0), ai, aj, Vec3::Zero(), Vec3::Zero());
  PairForce out;
  lubrication_force(p, g, out);
  const double b = aj / ai;
  const double spec = 6 * pi * ai * 4 * b * (2 + b + 2 * b * b) / (15 * std::pow(1 + b, 3)) *
                      std::log(ai / h) * 0.1;
  EXPECT_NEAR(out.f_i.y(), spec, 1e-12 * spec);
  EXPECT_NEAR(out.f_i.x(), 0, 1e-14);
  // Torques a_i n x F and a_j n x F: n = x^, F along y^ -> both along +z.
  EXPECT_NEAR(out.torque_i.z(), ai * spec, 1e-12 * spec);
  EXPECT_NEAR(out.torque_j.z(), aj * spec, 1e-12 * spec);
  // Swapping the roles of i and j gives exactly the opposite force (Newton's third law for
  // unequal radii, which LAMMPS lubricate/poly misses).
  const PairGeometry g2 =
      make_pair_geometry(Vec3(-r, 0, 0), r, Vec3(0, -0.1, 0), aj, ai, Vec3::Zero(), Vec3::Zero());
  PairForce out2;
  lubrication_force(p, g2, out2);
  EXPECT_NEAR(out2.f_i.y(), -out.f_i.y(), 1e-14 * spec);
  // Rotation of i that cancels the surface motion gives no tangential force: v_t includes
  // -(a_i w_i + a_j w_j) x n.
  const Vec3 w(0, 0, 0.1 / (ai + aj));
  const PairGeometry g3 = make_pair_geometry(Vec3(r, 0, 0), r, Vec3(0, 0.1, 0), ai, aj, w, w);
  PairForce out3;
  lubrication_force(p, g3, out3);
  EXPECT_NEAR(out3.f_i.norm(), 0, 1e-14);
}

TEST(LubricationLog, SwitchOff) {
  LubricationParams p;
  p.log_term = false;
  const PairGeometry g =
      make_pair_geometry(Vec3(2.05, 0, 0), 2.05, Vec3(0, 0.1, 0), 1, 1, Vec3::Zero(), Vec3::Zero());
  PairForce out;
  lubrication_force(p, g, out);
  EXPECT_EQ(out.f_i.norm(), 0.0);
  EXPECT_EQ(out.torque_i.norm(), 0.0);
}

// Every pair law in the loop: forces on a random cluster of unequal spheres sum to zero.
TEST(PairLoop, NewtonThirdLawAllLawsUnequalRadii) {
  for (bool log_term : {false, true}) {
    auto sys = test::sheared_packing(60, 0.5, 0.3, 0.05, 7, log_term);
    Scene& s = sys.scene;
    s.forces = {sys.pairs};  // pair forces only: no drag, no motion
    // Random velocities and spins so every term is exercised.
    std::mt19937 rng(3);
    std::normal_distribution<double> nd(0, 0.1);
    for (Index i = 0; i < s.particles.size(); ++i) {
      s.particles.x[i] *= 0.98;  // squeeze the packing: many overlaps, so contacts act too
      s.particles.v[i] = Vec3(nd(rng), nd(rng), nd(rng));
      s.particles.w[i] = Vec3(nd(rng), nd(rng), nd(rng));
    }
    s.run(1);
    ASSERT_GT(s.sums.contacts, 10);
    Vec3 total = Vec3::Zero();
    double scale = 0;
    for (Index i = 0; i < s.particles.size(); ++i) {
      total += s.particles.f[i];
      scale += s.particles.f[i].norm();
    }
    ASSERT_GT(scale, 0);
    EXPECT_LT(total.norm(), 1e-12 * scale) << "log_term " << log_term;
  }
}
