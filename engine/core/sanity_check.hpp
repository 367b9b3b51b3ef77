// Blow-up detection: an operation of the scene (Scene::add_operation) that stops the run, within
// the step it happens, when the state can no longer be trusted (SPEC §4: too large a time step
// makes the lubrication plateau or the contact springs unstable; the growth is geometric, so
// a run that is not stopped ends in NaN after a few hundred steps and writes garbage until
// then). It checks
//   - every position, velocity, angular velocity, force and torque is finite;
//   - with check_overlaps, no pair of the scene's neighbour list (Scene::pair_state) overlaps
//     by more than max_overlap a'
//     (a' = min(a_i, a_j), SPEC §2; stiff contacts keep overlaps near 1e-3 a');
//   - the particle Stokes number rho a_i |u_i - U(r_i)| / eta stays below stokes_factor times
//     the run's nominal St = rho gammadot a^2 / eta (slip speeds of order gammadot a), or
//     under an imposed stress P, rho gammadot J^(-1/2) a^2 / eta with J = eta gammadot / P
//     (velocity fluctuations grow so near jamming).
// A failure throws BlowUp naming the step, the particle or pair and the likely cause.
#pragma once

#include <stdexcept>
#include <string>

#include "core/engine.hpp"
#include "core/types.hpp"

namespace densus {

class BlowUp : public std::runtime_error {
 public:
  BlowUp(const std::string& what, Index step) : std::runtime_error(what), step_(step) {}
  Index step() const { return step_; }

 private:
  Index step_;
};

class SanityCheck final : public Engine {
 public:
  explicit SanityCheck(bool check_overlaps = false, double max_overlap = 0.1,
                       double stokes_factor = 100.0);
  std::string name() const override { return "SanityCheck"; }
  Stage stage() const override { return Stage::observe; }
  void apply(Scene& scene) override;
  // Full scans of the pair list so far (the rest were skipped by the displacement bound).
  long scans() const { return scans_; }

 private:
  [[noreturn]] void fail(const Scene& scene, const std::string& what,
                         const std::string& cause) const;
  void scan_overlaps(const Scene& scene, const std::string& dt_cause);
  bool check_overlaps_;
  double max_overlap_, stokes_factor_;
  double budget_ = 0;  // lower bound of the distance of every pair to the overlap limit
  long scans_ = 0;
};

}  // namespace densus
