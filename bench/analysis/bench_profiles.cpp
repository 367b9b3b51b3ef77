// Coarse-graining throughput of `profiles` on a synthetic run of 10^4 particles, streaming
// snapshot by snapshot. Counters: particle-records/s (one record = one particle in one
// snapshot: position, velocity, stress) and peak resident memory (VmHWM), which must stay flat
// as the number of snapshots grows.
//
// The run file is written once to $TMPDIR (default /tmp) as densus_bench_<N>x<T>.h5.
// DENSUS_BENCH_SNAPSHOTS sets T (default 200; 1000 for the full-size case, ~1.2 GB).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>

#include "profiles/profiles.hpp"
#include "profiles/run_reader.hpp"
#include "synthetic_run.hpp"

using namespace densus::analysis;

namespace {
constexpr std::size_t kParticles = 10000;

std::size_t snapshots_in_file() {
  const char* e = std::getenv("DENSUS_BENCH_SNAPSHOTS");
  const long v = e ? std::atol(e) : 200;
  return static_cast<std::size_t>(v > 4 ? v : 200);
}

const std::string& bench_file() {
  static const std::string fn = [] {
    const std::size_t T = snapshots_in_file();
    const auto path =
        std::filesystem::temp_directory_path() /
        ("densus_bench_" + std::to_string(kParticles) + "x" + std::to_string(T) + ".h5");
    if (!std::filesystem::exists(path)) {
      densus::testing::SyntheticRun run;
      run.lx = 20;
      run.ly = 100;
      run.lz = 20;
      run.radius.assign(kParticles, 1.0);
      const auto tmp = path.string() + ".partial";
      {
        densus::testing::SyntheticWriter w(tmp, run);
        std::mt19937 gen(1);
        std::uniform_real_distribution<double> u(0, 1);
        std::normal_distribution<double> g(0, 1);
        densus::testing::SyntheticFrame f;
        f.position.resize(3 * kParticles);
        f.velocity.resize(3 * kParticles);
        f.stress.resize(9 * kParticles);
        for (std::size_t k = 0; k < T; ++k) {
          f.time = static_cast<double>(k);
          for (std::size_t i = 0; i < kParticles; ++i) {
            const double y = run.ly * u(gen);
            f.position[3 * i] = run.lx * u(gen);
            f.position[3 * i + 1] = y;
            f.position[3 * i + 2] = run.lz * u(gen);
            f.velocity[3 * i] = 0.1 * std::sin(2 * std::numbers::pi * y / run.ly) + 1e-3 * g(gen);
            f.velocity[3 * i + 1] = 1e-3 * g(gen);
            f.velocity[3 * i + 2] = 1e-3 * g(gen);
            for (std::size_t q = 0; q < 9; ++q)
              f.stress[9 * i + q] = (q % 4 == 0 ? -1.0 : 0.1) + 0.01 * g(gen);
          }
          w.append_frame(f);
        }
      }
      std::filesystem::rename(tmp, path);
    }
    return path.string();
  }();
  return fn;
}

double status_kib(const std::string& key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key + ":", 0) == 0) return std::atof(line.c_str() + key.size() + 1);
  return 0;
}

// Argument: number of snapshots coarse-grained (the first n of the file).
void BM_Profiles(benchmark::State& state) {
  const auto& fn = bench_file();
  RunReader run(fn);
  const auto n = static_cast<std::size_t>(state.range(0));
  if (n > run.n_snapshots()) {
    state.SkipWithError("file holds fewer snapshots; raise DENSUS_BENCH_SNAPSHOTS");
    return;
  }
  ProfileOptions opt;
  opt.t_start = 0.0;
  opt.t_end = run.snapshot_times()[n - 1];
  for (auto _ : state) {
    ProfileRunInfo info;
    auto r = compute_profiles(run, opt, info);
    benchmark::DoNotOptimize(r.J.value.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(n * kParticles));
  state.counters["records/s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * static_cast<double>(n * kParticles),
      benchmark::Counter::kIsRate);
  state.counters["snapshots"] = static_cast<double>(n);
  state.counters["VmHWM_MiB"] = status_kib("VmHWM") / 1024;
  state.counters["VmRSS_MiB"] = status_kib("VmRSS") / 1024;
}

void snapshot_args(benchmark::internal::Benchmark* b) {
  const auto T = static_cast<std::int64_t>(snapshots_in_file());
  for (std::int64_t n : {T / 8, T / 2, T}) b->Arg(std::max<std::int64_t>(n, 1));
}
}  // namespace

BENCHMARK(BM_Profiles)->Apply(snapshot_args)->Unit(benchmark::kMillisecond)->Iterations(1);

BENCHMARK_MAIN();
