// Small scene builders shared by the engine tests.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>

#include "core/scene.hpp"
#include "forces/drag_engine.hpp"
#include "forces/pair_forces.hpp"
#include "integrate/lubrication_splitting.hpp"
#include "integrate/split_integrator.hpp"
#include "integrate/velocity_verlet.hpp"
#include "setup/packing.hpp"

namespace densus::test {

// A file name in the temporary directory that no other test process uses (ctest -j and
// several checkouts testing at once on one machine).
inline std::string unique_temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_" + name))
      .string();
}

// Scene with a still fluid (simple shear at rate 0 would be degenerate for J; use a tiny
// sinusoid amplitude 0 instead: U = 0 everywhere, no Lees-Edwards).
inline Scene still_scene(double l = 20.0) {
  return Scene(Box(l, l, l), std::make_shared<Sinusoidal>(0.0, l));
}

// Asks the pair loop for per-particle stresses every step (as a writer would).
class StressRequest final : public Engine {
 public:
  std::string name() const override { return "StressRequest"; }
  void apply(Scene&) override {}
  bool wants_particle_stress(const Scene&) const override { return true; }
};

// Sets the scene's integrator: velocity Verlet (and the bodies' update), with the squeeze
// split off and solved by `squeeze` when given.
inline void integrate(Scene& s, std::shared_ptr<LubricationSplitting> squeeze = nullptr) {
  s.set_integrator(std::make_shared<SplitIntegrator>(std::move(squeeze)));
}

// An integrator that solves the split squeeze but moves nothing (tests of the solve alone).
class SqueezeOnly final : public Integrator {
 public:
  explicit SqueezeOnly(std::shared_ptr<LubricationSplitting> squeeze)
      : full_(squeeze), squeeze_(std::move(squeeze)) {}
  std::string name() const override { return "SqueezeOnly"; }
  std::vector<std::shared_ptr<Engine>> pre_observe_steps(const Scene&) const override {
    return {squeeze_};
  }
  std::vector<std::shared_ptr<Engine>> advance_steps(const Scene&) const override { return {}; }
  void attach(Scene& s) override { full_.attach(s); }

 private:
  SplitIntegrator full_;  // (what it asks of the pair engine)
  std::shared_ptr<LubricationSplitting> squeeze_;
};

inline void solve_squeeze_only(Scene& s, std::shared_ptr<LubricationSplitting> squeeze) {
  s.set_integrator(std::make_shared<SqueezeOnly>(std::move(squeeze)));
}

// Sheared bidisperse suspension from the engine's own packing.
struct ShearSystem {
  std::shared_ptr<PairForces> pairs;
  Scene scene;
};

// integrator: "explicit", or a LubricationSplitting scheme ("implicit", "shardlow").
inline ShearSystem sheared_packing(Index n, double phi, double mu_p, double rate,
                                   std::uint64_t seed, bool log_term = false,
                                   const std::string& integrator = "explicit") {
  PackingParams pp;
  pp.phi = phi;
  pp.seed = seed;
  const Box box = box_for_particles(n, pp, Vec3(1, 1, 1));
  const Packing pk = random_packing(box, n, pp);
  Scene s(pk.box, std::make_shared<SimpleShear>(rate, pk.box.edges().y()));
  for (std::size_t i = 0; i < pk.x.size(); ++i) {
    const Index k = s.particles.add(pk.x[i], pk.radius[i], 1.0, pk.species[i]);
    s.particles.v[k].x() = s.flow().ux(pk.x[i].y());
    s.particles.w[k].z() = -0.5 * rate;
  }
  LubricationParams lub;
  lub.log_term = log_term;
  ContactParams con;
  con.mu_p = mu_p;
  auto pairs = std::make_shared<PairForces>(lub, con, 0.3);
  s.forces = {pairs, std::make_shared<StokesDrag>()};
  integrate(s, integrator == "explicit"
                   ? nullptr
                   : std::make_shared<LubricationSplitting>(
                         pairs, LubricationSplitting::scheme_from_name(integrator)));
  s.choose_time_step();
  return {pairs, std::move(s)};
}

}  // namespace densus::test
