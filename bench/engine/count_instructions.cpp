// Instruction counts of the shear step, for before/after comparisons of optimisations that
// wall time on a shared machine cannot resolve (bench/README.md). Run under callgrind with
// instrumentation off until the prepared state is ready:
//   valgrind --tool=callgrind --instr-atstart=no build/bench/engine/count_instructions
//       [N=1000] [implicit=1] [steps=200] [threads] [phi=0.55] [order=packed]
// order: packed (as the packing writes them, spatially sorted), scrambled (a random
// permutation: a scene built elsewhere, or a long run's diffusion and migration) or sorted
// (scrambled, then Scene::sort_particles, as the scene scripts do every 1000 steps).
//   callgrind_annotate callgrind.out.<pid>
// Natively it prints the wall and CPU time of the same steps. DENSUS_GENERIC_PAIR_LOOP=1 runs
// the generic pair loop instead of the vectorised explicit one. With DENSUS_BENCH_WAIT=FILE it
// writes FILE.ready once the state is prepared and waits for FILE to exist before timing, so
// that several sizes prepared in parallel can be timed one after another on an idle machine.
#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#else  // without valgrind's header (Debian package valgrind) only the wall time is printed
#define CALLGRIND_START_INSTRUMENTATION
#define CALLGRIND_STOP_INSTRUMENTATION
#endif

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>
#include <string>
#include <thread>

#include "sheared_state.hpp"

int main(int argc, char** argv) {
  using namespace densus;
  const Index n = argc > 1 ? std::atol(argv[1]) : 1000;
  const bool implicit = argc > 2 ? std::atoi(argv[2]) != 0 : true;
  const Index steps = argc > 3 ? std::atol(argv[3]) : 200;
  const int threads = argc > 4 ? std::atoi(argv[4]) : omp_get_max_threads();
  const double phi = argc > 5 ? std::atof(argv[5]) : bench::kPhi;
  const std::string order = argc > 6 ? argv[6] : "packed";
  if (n < 100 || steps < 1 || threads < 1 || !(phi >= 0.3 && phi <= 0.62) ||
      (order != "packed" && order != "scrambled" && order != "sorted")) {
    std::fprintf(stderr,
                 "usage: count_instructions [N >= 100] [implicit 0|1] [steps >= 1] "
                 "[threads >= 1] [phi in 0.3..0.62] [order packed|scrambled|sorted]\n");
    return 2;
  }
  // The state is prepared on one thread (cheap to run many preparations side by side), the
  // timed steps run on `threads`.
  omp_set_num_threads(1);
  bench::Copy c = bench::copy_of(bench::prepared(n, phi), implicit);
  if (order != "packed") {
    std::vector<Index> perm(static_cast<std::size_t>(n));
    std::iota(perm.begin(), perm.end(), 0);
    std::mt19937_64 rng(5);
    std::shuffle(perm.begin(), perm.end(), rng);
    c.scene->reorder(perm);  // contact history and impulses follow the particles
    if (order == "sorted") c.scene->sort_particles();
  }
  // DENSUS_GENERIC_PAIR_LOOP=1: the generic pair loop on every step (PairForces::set_fast_path),
  // for before/after comparisons of the vectorised explicit loop (forces/pair_batch.hpp).
  const bool generic = std::getenv("DENSUS_GENERIC_PAIR_LOOP") != nullptr;
  c.pairs->set_fast_path(!generic);
  c.scene->run(50);  // warm-start impulses and the squeeze pair list settle
  omp_set_num_threads(threads);
  c.scene->reset_timing();
  const auto builds0 = c.pairs->neighbours().builds();
  const auto active0 = c.pairs->batch().active().builds();
  if (const char* wait = std::getenv("DENSUS_BENCH_WAIT")) {
    std::ofstream(std::string(wait) + ".ready") << n << "\n";
    while (!std::filesystem::exists(wait))
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  CALLGRIND_START_INSTRUMENTATION;
  c.scene->run(steps);
  CALLGRIND_STOP_INSTRUMENTATION;
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double per = static_cast<double>(steps * n);
  // CPU time (all threads) next to wall time: on a shared machine the CPU time of a
  // one-thread run is the steadier number.
  std::printf(
      "N %ld phi %.3f implicit %d threads %d order %s steps %ld dt %.4g: %.3f us per particle-step "
      "wall, "
      "%.3f "
      "CPU; %.2f s per strain unit wall\n",
      static_cast<long>(n), phi, implicit ? 1 : 0, threads, order.c_str(), static_cast<long>(steps),
      c.scene->dt(), 1e6 * s / per, 1e6 * cpu / per,
      s / (static_cast<double>(steps) * c.scene->dt() * bench::kRate));
  std::printf("  pair loop %s\n", generic ? "generic (DENSUS_GENERIC_PAIR_LOOP)"
                                          : "vectorised where it applies (pair_batch)");
  std::printf(
      "  active-pair list: %.2f builds per 1000 steps, margin now %.3f, %.2f pairs per particle "
      "(neighbour list %.2f)\n",
      1000.0 * static_cast<double>(c.pairs->batch().active().builds() - active0) /
          static_cast<double>(steps),
      c.pairs->batch().active().margin(),
      static_cast<double>(c.pairs->batch().active().size()) / static_cast<double>(n),
      static_cast<double>(c.pairs->neighbours().pair_count()) / static_cast<double>(n));
  std::printf("  neighbour-list builds per 1000 steps %.2f\n",
              1000.0 * static_cast<double>(c.pairs->neighbours().builds() - builds0) /
                  static_cast<double>(steps));
  if (c.splitting) std::printf("  Gauss-Seidel passes per step %.3f\n", c.splitting->mean_sweeps());
  const auto& sec = c.scene->engine_seconds();
  for (std::size_t k = 0; k < sec.size(); ++k)
    std::printf("  %-22s %.3f us per particle-step\n", c.scene->engines()[k]->name().c_str(),
                1e6 * sec[k] / static_cast<double>(steps * n));
  return 0;
}
