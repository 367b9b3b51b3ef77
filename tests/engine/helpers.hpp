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
  s.engines = {pairs, std::make_shared<StokesDrag>()};
  if (integrator != "explicit")
    s.engines.push_back(std::make_shared<LubricationSplitting>(
        pairs, LubricationSplitting::scheme_from_name(integrator)));
  s.engines.push_back(std::make_shared<VelocityVerlet>());
  s.choose_time_step();
  return {pairs, std::move(s)};
}

}  // namespace densus::test
