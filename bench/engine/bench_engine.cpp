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

#include "setup/packing.hpp"
#include "sheared_state.hpp"

namespace {

using namespace densus;
using namespace densus::bench;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Full step: PairForces + StokesDrag [+ LubricationSplitting] + VelocityVerlet. One
// iteration = one step; range(2) = 1 selects the implicit squeeze (its larger dt).
void BM_Step(benchmark::State& state) {
  const Index n = state.range(0);
  omp_set_num_threads(static_cast<int>(state.range(1)));
  const Prepared& pr = prepared(n);
  const bool implicit = state.range(2) != 0;
  Copy c = copy_of(pr, implicit);
  // The implicit state is warmed for a few steps at its own dt (list of squeeze pairs,
  // warm-start impulses) before timing.
  if (implicit) c.scene->run(50);
  const std::int64_t builds0 = c.pairs->neighbours().builds();
  c.scene->reset_timing();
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
  state.counters["dt"] = c.scene->dt();
  // Wall time per unit strain, the user's measure (time to solution).
  state.counters["s_per_strain"] = elapsed / (steps * c.scene->dt() * kRate);
  if (implicit) state.counters["sweeps_per_step"] = c.splitting->mean_sweeps();
  // Where the step's time goes, us per particle-step per engine (PairForces includes the
  // neighbour list rebuilds).
  const auto& sec = c.scene->engine_seconds();
  for (std::size_t k = 0; k < sec.size(); ++k)
    state.counters["us_" + c.scene->engines()[k]->name()] =
        1e6 * sec[k] / (steps * static_cast<double>(n));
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
  for (int n : {1000, 4000, 16000, 64000})
    for (int t : {1, 2}) b->Args({n, t});
  b->UseRealTime()->Unit(benchmark::kMillisecond);
}

void step_sizes(benchmark::internal::Benchmark* b) {
  b->ArgNames({"N", "threads", "implicit"});
  for (int n : {1000, 4000, 16000, 64000})
    for (int t : {1, 2})
      for (int imp : {0, 1}) b->Args({n, t, imp});
  b->UseRealTime()->Unit(benchmark::kMillisecond);
}

}  // namespace

// Iteration counts fixed so a full run stays in minutes on a small machine; override with
// --benchmark_min_time for more repetitions.
BENCHMARK(BM_Step)->Apply(step_sizes)->MinTime(2.0);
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
