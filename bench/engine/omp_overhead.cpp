// What thread synchronisation costs on this machine: an empty OpenMP parallel region, a
// barrier inside one, and a parallel loop over 1000 doubles, on `threads` threads (default 2).
// The 2-thread step of the pair loop and the Gauss-Seidel passes pays these several times
// per step (bench/README.md, "Threads: the serial parts of the step removed").
//   build/bench/engine/omp_overhead [threads] [repetitions]
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::atoi(argv[1]) : 2;
  const int reps = argc > 2 ? std::atoi(argv[2]) : 20000;
  if (threads < 1 || reps < 1) {
    std::fprintf(stderr, "usage: omp_overhead [threads >= 1] [repetitions >= 1]\n");
    return 2;
  }
  std::vector<double> a(1000, 1.0);
  using clock = std::chrono::steady_clock;
  auto us_per = [reps](clock::time_point t0, clock::time_point t1) {
    return std::chrono::duration<double, std::micro>(t1 - t0).count() / reps;
  };
  for (int round = 0; round < 3; ++round) {
    const auto t0 = clock::now();
    for (int r = 0; r < reps; ++r) {
#pragma omp parallel num_threads(threads)
      a[static_cast<std::size_t>(omp_get_thread_num()) % a.size()] += 1;
    }
    const auto t1 = clock::now();
#pragma omp parallel num_threads(threads)
    for (int r = 0; r < reps; ++r) {
#pragma omp barrier
    }
    const auto t2 = clock::now();
    for (int r = 0; r < reps; ++r) {
#pragma omp parallel for num_threads(threads) schedule(static)
      for (std::size_t i = 0; i < a.size(); ++i) a[i] *= 1.0000001;
    }
    const auto t3 = clock::now();
    std::printf("%d threads: empty region %.2f us, barrier %.2f us, loop over 1000 %.2f us\n",
                threads, us_per(t0, t1), us_per(t1, t2), us_per(t2, t3));
  }
  return a[0] > 0 ? 0 : 1;
}
