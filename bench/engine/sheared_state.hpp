// The benchmarks' sheared state (bench/README.md), shared by bench_engine and
// count_instructions: bidisperse spheres (a = 1, 1.4) at phi = 0.55 in simple shear at
// gammadot = 0.01, lubrication squeeze only (log_term = false), Hookean contact mu_p = 0.2,
// Stokes drag. Prepared once per N (packing + a short warm-up so that contacts exist).
#pragma once

#include <memory>

#include "core/scene.hpp"
#include "forces/pair_forces.hpp"
#include "integrate/lubrication_splitting.hpp"
#include "setup/packing.hpp"

namespace densus::bench {

constexpr double kRate = 0.01;
constexpr double kPhi = 0.55;  // default volume fraction (time to solution is quoted at 0.56)

struct Prepared {
  std::unique_ptr<Scene> scene;
  std::shared_ptr<PairForces> pairs;
  double contact_number = 0;
};

// The random packing at phi (default 0.55), seed 1, in a cubic box (the state's first stage).
Packing make_packing(Index n, double phi = kPhi);

// Packing, then shear at a faster rate (contacts form), then at kRate; cached per (N, phi).
const Prepared& prepared(Index n, double phi = kPhi);

// A fresh scene in the prepared state (particles, box, contact history), own engines.
// implicit: the squeeze integrated by LubricationSplitting (Scheme::Implicit) at its own
// automatic step (contact-limited, 4.89e-3) instead of explicitly at 2e-4.
struct Copy {
  std::unique_ptr<Scene> scene;
  std::shared_ptr<PairForces> pairs;
  std::shared_ptr<LubricationSplitting> splitting;
};
Copy copy_of(const Prepared& pr, bool implicit = false);

}  // namespace densus::bench
