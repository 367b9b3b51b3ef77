// Random overlap-free rod packings (setup/rod_packing.hpp): up to phi = 0.62 (union-volume
// fraction), every gap between spheres of different bodies >= inflate * a, reproducible by
// seed; mixed rod + sphere packings; scenes built from them.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <chrono>
#include <filesystem>

#include "bodies/rigid_body_integrator.hpp"
#include "helpers.hpp"
#include "io/checkpoint.hpp"
#include "setup/rod_packing.hpp"

using namespace densus;

namespace {
// Independent check of the claim on the scene built from the packing: brute force over all
// pairs of spheres of different bodies.
double brute_min_gap(const Scene& s) {
  const Particles& p = s.particles;
  double gap = 1e300;
  for (Index i = 0; i < p.size(); ++i)
    for (Index j = i + 1; j < p.size(); ++j) {
      if (p.body[i] >= 0 && p.body[i] == p.body[j]) continue;
      Vec3 d = p.x[j] - p.x[i];
      s.box.minimum_image(d);
      gap = std::min(gap, d.norm() - p.radius[i] - p.radius[j]);
    }
  return gap;
}
}  // namespace

TEST(RodPacking, DenseOverlapFreeAndReproducible) {
  for (const double ar : {1.5, 3.0}) {
    RodPackingParams pp;
    pp.phi = 0.62;
    pp.shape = RodShape::preset(ar);
    pp.seed = 7;
    const Index n = ar < 2 ? 200 : 100;
    const Box box = box_for_rods(n, pp, Vec3(1, 1, 1));
    const auto t0 = std::chrono::steady_clock::now();
    const RodPacking a = rod_packing(box, n, pp);
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_NEAR(a.phi, 0.62, 1e-12);
    EXPECT_GE(a.min_gap, 0.999 * pp.inflate) << "AR " << ar;
    Scene s(a.box, std::make_shared<Sinusoidal>(0.0, a.box.edges().y()));
    add_to_scene(a, s);
    ASSERT_EQ(s.bodies.size(), n);
    ASSERT_EQ(s.particles.size(), n * pp.shape.n_s);
    double solid = 0;
    for (Index b = 0; b < n; ++b) solid += s.bodies.volume[b];
    EXPECT_NEAR(solid / s.box.volume(), 0.62, 1e-12);
    EXPECT_GE(brute_min_gap(s), 0.999 * pp.inflate);
    // Isotropic: the nematic order parameter of the axes is small.
    Eigen::Matrix3d Qn = Eigen::Matrix3d::Zero();
    for (const Quat& q : a.orientation) {
      const Vec3 p = q * Vec3::UnitX();
      Qn += (1.5 * p * p.transpose() - 0.5 * Eigen::Matrix3d::Identity()) / static_cast<double>(n);
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(Qn);
    EXPECT_LT(es.eigenvalues().maxCoeff(), 0.25) << "AR " << ar;
    const RodPacking b = rod_packing(box, n, pp);
    for (Index k = 0; k < n; ++k) {
      EXPECT_EQ(a.centre[k], b.centre[k]);
      EXPECT_EQ(a.orientation[k].coeffs(), b.orientation[k].coeffs());
    }
    pp.seed = 8;
    const RodPacking c = rod_packing(box, n, pp);
    EXPECT_GT((a.centre[0] - c.centre[0]).norm(), 1e-3);
    std::printf(
        "AR %.1f: %lld rods, phi %.3f, min gap %.2e, %d FIRE iterations, %.2f s, "
        "nematic S %.3f\n",
        ar, static_cast<long long>(n), a.phi, a.min_gap, a.iterations, secs,
        es.eigenvalues().maxCoeff());
  }
}

TEST(RodPacking, MixedRodsAndSpheres) {
  RodPackingParams pp;
  pp.phi = 0.55;
  pp.shape = RodShape::preset(2.0);
  pp.n_spheres = 60;
  pp.sphere_radius = 1.4;
  const Index n = 60;
  const Box box = box_for_rods(n, pp, Vec3(1, 2, 1));
  const RodPacking a = rod_packing(box, n, pp);
  EXPECT_NEAR(a.phi, 0.55, 1e-12);
  EXPECT_GE(a.min_gap, 0.999 * pp.inflate);
  Scene s(a.box, std::make_shared<SimpleShear>(0.01, a.box.edges().y()));
  add_to_scene(a, s);
  EXPECT_EQ(s.particles.size(), 60 * 3 + 60);
  EXPECT_GE(brute_min_gap(s), 0.999 * pp.inflate);
  // Runs, mixed, with friction: spheres by VelocityVerlet, rods by the rigid-body integrator.
  auto pairs =
      std::make_shared<PairForces>(LubricationParams{}, ContactParams{7000, 7000, 0.3}, 0.3);
  s.forces = {pairs, std::make_shared<StokesDrag>()};
  test::integrate(s);
  s.choose_time_step();
  s.run(2000);
  for (Index i = 0; i < s.particles.size(); ++i) ASSERT_TRUE(s.particles.x[i].allFinite());
  EXPECT_GT(s.observables().shear_stress, 0);
}

TEST(RodPacking, RejectsBadInput) {
  RodPackingParams pp;
  pp.phi = 0.7;
  EXPECT_THROW(pp.validate(), InputError);
  pp.phi = 0.5;
  pp.shape.spacing = 3;
  EXPECT_THROW(pp.validate(), InputError);
}

namespace {
struct RodShear {
  std::shared_ptr<PairForces> pairs;
  Scene scene;
};
RodShear rod_shear(std::uint64_t seed) {
  RodPackingParams pp;
  pp.phi = 0.5;
  pp.shape = RodShape::preset(2.0);
  pp.n_spheres = 20;
  pp.seed = seed;
  const RodPacking pk = rod_packing(box_for_rods(40, pp, Vec3(1, 1, 1)), 40, pp);
  Scene s(pk.box, std::make_shared<SimpleShear>(0.05, pk.box.edges().y()));
  add_to_scene(pk, s);
  auto pairs =
      std::make_shared<PairForces>(LubricationParams{}, ContactParams{7000, 7000, 0.2}, 0.3);
  s.forces = {pairs, std::make_shared<StokesDrag>()};
  test::integrate(s);
  s.choose_time_step();
  return {pairs, std::move(s)};
}
}  // namespace

// --resume for rods: checkpoint + restore continues bit for bit (bodies included).
TEST(RodPacking, CheckpointRestoreContinuesExactlyWithRods) {
  auto ref = rod_shear(3);
  ref.scene.run(3000);
  auto first = rod_shear(3);
  first.scene.run(1500);
  const auto fn = test::unique_temp_path("densus_rod_ckpt_test.h5");
  save_checkpoint(capture_checkpoint(first.scene, first.pairs.get()), fn);
  auto second = rod_shear(3);
  restore_checkpoint(load_checkpoint(fn), second.scene, second.pairs.get());
  second.scene.run(1500);
  const RigidBodies& a = ref.scene.bodies;
  const RigidBodies& b = second.scene.bodies;
  for (Index k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a.x[k], b.x[k]);
    EXPECT_EQ(a.L[k], b.L[k]);
    EXPECT_EQ(a.q[k].coeffs(), b.q[k].coeffs());
  }
  for (Index i = 0; i < ref.scene.particles.size(); ++i)
    EXPECT_EQ(ref.scene.particles.x[i], second.scene.particles.x[i]);
  std::filesystem::remove(fn);
}
