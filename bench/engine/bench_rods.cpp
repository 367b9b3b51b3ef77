// Cost of rods against spheres: time per body-step and per member-step for rods of
// AR 1.5 and 3 and for bidisperse spheres, all at phi = 0.55 in simple shear (rate 0.01),
// frictionless, with lubrication (log term on), contact and drag; ~2000 spheres in each case.
// Run: OMP_NUM_THREADS=1 build/bench/engine/bench_rods
#include <benchmark/benchmark.h>

#include <memory>

#include "core/scene.hpp"
#include "forces/drag_engine.hpp"
#include "forces/pair_forces.hpp"
#include "integrate/split_integrator.hpp"
#include "setup/packing.hpp"
#include "setup/rod_packing.hpp"

using namespace densus;

namespace {

constexpr double kPhi = 0.55, kRate = 0.01;
constexpr int kSteps = 50;  // per benchmark iteration

void add_engines(Scene& s) {
  auto pairs =
      std::make_shared<PairForces>(LubricationParams{}, ContactParams{}, 0.3);
  s.forces = {pairs, std::make_shared<StokesDrag>()};
  s.set_integrator(std::make_shared<SplitIntegrator>());  // (with the bodies' update)
  s.choose_time_step();
}

std::unique_ptr<Scene> sphere_scene(Index n) {
  PackingParams pp;
  pp.phi = kPhi;
  const Packing pk = random_packing(box_for_particles(n, pp, Vec3(1, 1, 1)), n, pp);
  auto s =
      std::make_unique<Scene>(pk.box, std::make_shared<SimpleShear>(kRate, pk.box.edges().y()));
  for (std::size_t i = 0; i < pk.x.size(); ++i) {
    const Index k = s->particles.add(pk.x[i], pk.radius[i], 1.0, pk.species[i]);
    s->particles.v[k].x() = s->flow().ux(pk.x[i].y());
  }
  add_engines(*s);
  return s;
}

std::unique_ptr<Scene> rod_scene(double ar, Index n_rods) {
  RodPackingParams pp;
  pp.phi = kPhi;
  pp.shape = RodShape::preset(ar);
  const RodPacking pk = rod_packing(box_for_rods(n_rods, pp, Vec3(1, 1, 1)), n_rods, pp);
  auto s =
      std::make_unique<Scene>(pk.box, std::make_shared<SimpleShear>(kRate, pk.box.edges().y()));
  add_to_scene(pk, *s);
  for (Index b = 0; b < s->bodies.size(); ++b)
    s->bodies.set_velocity(b, Vec3(s->flow().ux(s->bodies.x[b].y()), 0, 0),
                           Vec3(0, 0, -0.5 * kRate));
  s->bodies.place_all_members(s->particles, s->box);
  add_engines(*s);
  return s;
}

void run(benchmark::State& state, Scene& s) {
  s.run(200);  // settle the neighbour list and the first contacts
  const auto members = static_cast<double>(s.particles.size());
  const auto bodies =
      static_cast<double>(s.bodies.size() > 0 ? s.bodies.size() : s.particles.size());
  for (auto _ : state) s.run(kSteps);
  using C = benchmark::Counter;
  state.counters["per_body_step"] = C(bodies * kSteps, C::kIsIterationInvariantRate | C::kInvert);
  state.counters["per_member_step"] =
      C(members * kSteps, C::kIsIterationInvariantRate | C::kInvert);
  state.counters["bodies"] = bodies;
  state.counters["members"] = members;
}

void BM_Spheres(benchmark::State& state) {
  auto s = sphere_scene(2000);
  run(state, *s);
}
void BM_RodsAR15(benchmark::State& state) {
  auto s = rod_scene(1.5, 1000);
  run(state, *s);
}
void BM_RodsAR3(benchmark::State& state) {
  auto s = rod_scene(3.0, 400);
  run(state, *s);
}

}  // namespace

BENCHMARK(BM_Spheres)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RodsAR15)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RodsAR3)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
