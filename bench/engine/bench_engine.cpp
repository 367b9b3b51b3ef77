// Microbenchmarks of one shear step and its parts (bench/README.md).
//
// System: bidisperse spheres (a = 1, 1.4) at phi = 0.55 in simple shear at gammadot = 0.01,
// lubrication squeeze only (log_term = false), Hookean contact mu_p = 0.2, Stokes drag,
// velocity Verlet at the automatic time step (2e-4). The sheared state is prepared once per N
// (packing + a short warm-up so that contacts exist); only steps are timed.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <memory>

#include "core/scene.hpp"
#include "forces/drag_engine.hpp"
#include "forces/pair_forces.hpp"
#include "integrate/velocity_verlet.hpp"
#include "setup/packing.hpp"

namespace {

using namespace densus;

constexpr double kPhi = 0.55;
constexpr double kRate = 0.01;
constexpr double kMuP = 0.2;
constexpr std::uint64_t kSeed = 1;
// Warm-up: a faster shear (30x: strain 0.18, contact number ~1.4 at N = 1000) then relaxation at
// the benchmark rate.
constexpr double kWarmRate = 0.3;
constexpr Index kWarmSteps = 3000;
constexpr Index kRelaxSteps = 300;

PackingParams packing_params() {
  PackingParams p;
  p.phi = kPhi;
  p.seed = kSeed;
  return p;
}

Packing make_packing(Index n) {
  const PackingParams p = packing_params();
  return random_packing(box_for_particles(n, p, Vec3(1, 1, 1)), n, p);
}

struct Prepared {
  std::unique_ptr<Scene> scene;
  std::shared_ptr<PairForces> pairs;
  double contact_number = 0;
};

std::unique_ptr<Scene> shear_scene(const Box& box, double rate) {
  return std::make_unique<Scene>(box, std::make_shared<SimpleShear>(rate, box.edges().y()));
}

void set_engines(Scene& s, std::shared_ptr<PairForces> pairs) {
  s.engines = {pairs, std::make_shared<StokesDrag>(), std::make_shared<VelocityVerlet>()};
}

std::shared_ptr<PairForces> make_pairs() {
  LubricationParams lub;
  lub.log_term = false;
  ContactParams con;
  con.mu_p = kMuP;
  return std::make_shared<PairForces>(lub, con);
}

// Packing, then shear at kWarmRate (contacts form), then at kRate (the benchmark's state).
const Prepared& prepared(Index n) {
  static std::map<Index, Prepared> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  const Packing pack = make_packing(n);
  const double ly = pack.box.edges().y();
  auto warm = shear_scene(pack.box, kWarmRate);
  for (std::size_t i = 0; i < pack.x.size(); ++i)
    warm->particles.add(pack.x[i], pack.radius[i], 1.0, pack.species[i]);
  for (Index i = 0; i < n; ++i) {
    warm->particles.v[i].x() = kWarmRate * (pack.x[i].y() - 0.5 * ly);
    warm->particles.w[i].z() = -0.5 * kWarmRate;
  }
  set_engines(*warm, make_pairs());
  warm->choose_time_step();
  warm->run(kWarmSteps);

  Prepared out;
  out.scene = shear_scene(warm->box, kRate);
  out.scene->box.set_le_offset(warm->box.unwrapped_offset());
  out.scene->particles = warm->particles;
  const double scale = kRate / kWarmRate;  // same flow pattern, slower
  for (Index i = 0; i < n; ++i) {
    out.scene->particles.v[i] *= scale;
    out.scene->particles.w[i] *= scale;
  }
  out.pairs = make_pairs();
  set_engines(*out.scene, out.pairs);
  out.scene->choose_time_step();
  out.scene->run(kRelaxSteps);
  out.contact_number = out.scene->observables().contact_number;
  return cache.emplace(n, std::move(out)).first->second;
}

// A fresh scene in the prepared state (particles, box, contact history), own engines.
struct Copy {
  std::unique_ptr<Scene> scene;
  std::shared_ptr<PairForces> pairs;
};

Copy copy_of(const Prepared& pr) {
  Copy c;
  c.scene = shear_scene(pr.scene->box, kRate);
  c.scene->box = pr.scene->box;
  c.scene->particles = pr.scene->particles;
  c.pairs = std::make_shared<PairForces>(*pr.pairs);
  set_engines(*c.scene, c.pairs);
  c.scene->set_dt(pr.scene->dt());
  return c;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Full step: PairForces + StokesDrag + VelocityVerlet. One iteration = one step.
void BM_Step(benchmark::State& state) {
  const Index n = state.range(0);
  omp_set_num_threads(static_cast<int>(state.range(1)));
  const Prepared& pr = prepared(n);
  Copy c = copy_of(pr);
  const std::int64_t builds0 = c.pairs->neighbours().builds();
  double elapsed = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    c.scene->run(1);
    elapsed += seconds_since(t0);
  }
  const auto steps = static_cast<double>(state.iterations());
  state.counters["us_per_particle_step"] = 1e6 * elapsed / (steps * static_cast<double>(n));
  state.counters["rebuilds_per_1000_steps"] =
      1000.0 * static_cast<double>(c.pairs->neighbours().builds() - builds0) / steps;
  state.counters["contact_number"] = c.scene->observables().contact_number;
  state.counters["pairs_listed_per_particle"] =
      static_cast<double>(c.pairs->neighbours().pair_count()) / static_cast<double>(n);
}

// Neighbour list build alone (cell binning + Verlet list + carrying the contact history).
void BM_NeighbourBuild(benchmark::State& state) {
  const Index n = state.range(0);
  omp_set_num_threads(static_cast<int>(state.range(1)));
  const Prepared& pr = prepared(n);
  NeighbourList list = pr.pairs->neighbours();
  double elapsed = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    list.build(pr.scene->particles, pr.scene->box);
    elapsed += seconds_since(t0);
  }
  state.counters["us_per_particle"] =
      1e6 * elapsed / (static_cast<double>(state.iterations()) * static_cast<double>(n));
}

// Pair loop alone (lubrication + contact, current list, no rebuild), forces zeroed first.
void BM_PairLoop(benchmark::State& state) {
  const Index n = state.range(0);
  omp_set_num_threads(static_cast<int>(state.range(1)));
  const Prepared& pr = prepared(n);
  Copy c = copy_of(pr);
  Particles& p = c.scene->particles;
  c.pairs->update_neighbours(*c.scene);
  double elapsed = 0;
  for (auto _ : state) {
    std::fill(p.f.begin(), p.f.end(), Vec3::Zero());
    std::fill(p.t.begin(), p.t.end(), Vec3::Zero());
    c.scene->sums.clear();
    const auto t0 = std::chrono::steady_clock::now();
    c.pairs->apply(*c.scene);
    elapsed += seconds_since(t0);
    benchmark::DoNotOptimize(p.f.data());
  }
  state.counters["us_per_particle"] =
      1e6 * elapsed / (static_cast<double>(state.iterations()) * static_cast<double>(n));
}

// Random packing (staged growth + FIRE) at phi = 0.55.
void BM_Packing(benchmark::State& state) {
  const Index n = state.range(0);
  omp_set_num_threads(static_cast<int>(state.range(1)));
  double elapsed = 0;
  int iterations = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const Packing pack = make_packing(n);
    elapsed += seconds_since(t0);
    iterations = pack.iterations;
    benchmark::DoNotOptimize(pack.x.data());
  }
  state.counters["us_per_particle"] =
      1e6 * elapsed / (static_cast<double>(state.iterations()) * static_cast<double>(n));
  state.counters["fire_iterations"] = iterations;
}

void sizes(benchmark::internal::Benchmark* b) {
  b->ArgNames({"N", "threads"});
  for (int n : {1000, 4000, 16000})
    for (int t : {1, 2}) b->Args({n, t});
  b->UseRealTime()->Unit(benchmark::kMillisecond);
}

}  // namespace

// Iteration counts fixed so a full run stays in minutes on a small machine; override with
// --benchmark_min_time for more repetitions.
BENCHMARK(BM_Step)->Apply(sizes)->MinTime(2.0);
BENCHMARK(BM_NeighbourBuild)->Apply(sizes)->MinTime(0.5);
BENCHMARK(BM_PairLoop)->Apply(sizes)->MinTime(1.0);
BENCHMARK(BM_Packing)
    ->Args({1000, 1})
    ->Args({4000, 1})
    ->Args({16000, 1})
    ->ArgNames({"N", "threads"})
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
