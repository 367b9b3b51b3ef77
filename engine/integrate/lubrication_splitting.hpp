// Stable integration of the stiff squeeze lubrication (SPEC §4), so that the time step is set
// by the contacts and the drag alone.
//
// PairForces (in split mode) lists the lubricated pairs instead of applying their squeeze
// force. This sub-step of the integrator (SplitIntegrator, integrate/split_integrator.hpp),
// run after every force engine and before the particles are advanced, finds for
// each listed pair the impulse J_k along n_k that the squeeze transmits over the step, from
// the velocities that the other forces give at the end of the step:
//   v* = v(n-1/2) + dt F_other / m            (rigid bodies: V*, L* = L + dt T_other)
// and writes it back as the force J_k / dt on the pair, so the integrators (VelocityVerlet,
// RigidBodyIntegrator) apply it unchanged and the squeeze stress is -(1/V) sum d_k (x) F_k,
// the momentum actually transferred. Two schemes:
//
//  - Implicit (default): backward Euler for the squeeze, (M + dt R) v(n+1/2) = M v*, R the
//    sum of the pairs' zeta_k n_k n_k^T blocks, solved pair by pair by symmetric Gauss-Seidel
//    (forward then backward over the pairs; `sweeps` passes, alternating the direction):
//      J_k = zeta_k dt (vn_k^other + s_k) / (1 + zeta_k dt k_k),
//    vn_k^other the pair's normal relative velocity without its own impulse, k_k its inverse
//    effective mass along n_k, s_k the shift of SqueezePair. One pass is exact for an isolated
//    pair; in a network of plateau pairs the passes converge slowly, and an unconverged
//    solve is too soft a squeeze (measured: 2 passes from zero overestimate the contact number
//    by 30 % at dt 1.2e-3). So the passes start from the linear extrapolation of the last two
//    steps' impulses (warm start, kept per listed pair in the scene's per-pair state, and so in
//    checkpoints) and repeat until
//    the largest change of an impulse in a pass is below `tolerance` times the largest
//    impulse (or max_sweeps).
//    Backward Euler keeps the terminal velocity F/zeta of a pair pushed by a steady force
//    exact at any dt, which is what matters in the overdamped regime.
//  - Shardlow: pairwise exact splitting (Shardlow 2003, as LAMMPS' fix shardlow for DPD):
//    each pair's normal velocity relaxes as vn -> vn exp(-zeta_k k_k dt/2) in a forward
//    and then a backward sweep. Exact for the free decay, but the kick-then-relax order
//    lowers the terminal velocity of a pair under a steady force by
//    x e^-x / (1 - e^-x), x = zeta k dt (0.2 at h_c and dt 1.2e-3): a stiffer squeeze.
//
// Both conserve momentum pair by pair and never raise the kinetic energy of the relative
// normal motion, whatever zeta dt / m. The passes run on several threads, block by block
// (integrate/pair_blocks.hpp), with the same result on any number of threads.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/engine.hpp"
#include "core/types.hpp"
#include "forces/pair_forces.hpp"
#include "forces/squeeze_source.hpp"
#include "integrate/pair_blocks.hpp"

namespace densus {

class LubricationSplitting final : public Engine {
 public:
  enum class Scheme { Implicit, Shardlow };

  // Solves the squeeze term of `pairs` (in split mode once the integrator that holds this is
  // the scene's). Implicit scheme: Gauss-Seidel passes until max |dJ| <= tolerance max |J|
  // (at least 1, at most max_sweeps).
  explicit LubricationSplitting(std::shared_ptr<PairForces> pairs, Scheme scheme = Scheme::Implicit,
                                double tolerance = 1e-3, int max_sweeps = 100)
      : LubricationSplitting(pairs, pairs.get(), scheme, tolerance, max_sweeps) {}
  // The same for any pair engine with the lubrication among its laws (forces/pair_law_engine.hpp).
  template <PairLaw... L>
  explicit LubricationSplitting(std::shared_ptr<PairLawEngine<L...>> pairs,
                                Scheme scheme = Scheme::Implicit, double tolerance = 1e-3,
                                int max_sweeps = 100)
      : LubricationSplitting(pairs, pairs.get(), scheme, tolerance, max_sweeps) {}
  ~LubricationSplitting() override;
  std::string name() const override { return "LubricationSplitting"; }
  Stage stage() const override { return Stage::force_split; }
  void apply(Scene& scene) override;

  Scheme scheme() const { return scheme_; }
  double tolerance() const { return tolerance_; }
  int max_sweeps() const { return max_sweeps_; }
  int last_sweeps() const { return last_sweeps_; }  // passes of the last step
  double mean_sweeps() const {                      // passes per step so far
    return steps_ > 0 ? static_cast<double>(total_sweeps_) / static_cast<double>(steps_) : 0.0;
  }
  static std::string scheme_name(Scheme s);
  static Scheme scheme_from_name(const std::string& name);

  // The squeeze pairs of PairForces in the order of the passes (block by block:
  // integrate/pair_blocks.hpp) and their impulses J_k of the last step, in that order
  // (copies, for tests and diagnostics).
  std::vector<SqueezePair> ordered_pairs() const;
  std::vector<double> impulses() const;
  const PairBlocks& blocks() const { return blocks_; }
  // Implicit scheme: max_k |J_k - zeta_k dt (vn_k + s_k)| / max_k |J_k| after the last step,
  // vn_k from the final velocities (0 when the backward-Euler system is solved exactly).
  double residual(const Scene& scene) const;

 private:
  struct Mobility;
  LubricationSplitting(std::shared_ptr<Engine> engine, SqueezeSource* pairs, Scheme scheme,
                       double tolerance, int max_sweeps);
  void check_order(const Scene& scene);
  std::shared_ptr<Engine> engine_;  // the pair engine, one of the scene's forces
  SqueezeSource* pairs_;            // the same engine: its squeeze pairs
  LubricationParams lub_;
  Scheme scheme_;
  double tolerance_;
  int max_sweeps_;
  int last_sweeps_ = 0;
  std::int64_t total_sweeps_ = 0, steps_ = 0;
  bool checked_ = false;
  // What a pass reads and writes of pair k, in one cache line: the particles, the normal, the
  // shift of SqueezePair, the update coefficients (sweep() in the .cpp) and the impulse.
  struct SweepPair {
    std::int32_t i, j;
    double nx, ny, nz, shift;
    double cv, cj;
    double impulse;
  };
  static_assert(sizeof(SweepPair) == 64);
  std::vector<SweepPair> work_;  // in the order of the passes
  PairBlocks blocks_;
  std::unique_ptr<Mobility> mob_;
};

}  // namespace densus
