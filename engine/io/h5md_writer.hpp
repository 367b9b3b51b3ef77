// Writes a run as H5MD (layout: docs/FILE_FORMAT.md). An operation of the scene
// (Scene::add_operation, with trigger()), so that a snapshot holds positions, forces, stresses
// and the full-step velocities of one and the same step. The file is flushed after every write, so
// an interrupted run keeps every completed sample; it is written in SWMR mode (HDF5 1.10),
// so h5py (swmr=True) and densus-analyze can read it while the run goes on.
#pragma once

#include <memory>
#include <string>

#include "core/engine.hpp"
#include "core/trigger.hpp"
#include "core/types.hpp"
#include "io/profile_sums_layout.hpp"
#include "io/run_parameters.hpp"

namespace densus {

struct H5MDWriterOptions {
  bool compress = false;  // lossless shuffle + deflate on the per-particle series
  // HDF5 1.10 format in SWMR mode: readable while running, but a writer that is never closed
  // (killed, or a host that exits without destructors) leaves the file marked open until
  // --resume or `h5clear -s`; false: earliest format, flushed, as before.
  bool live = true;
  // A run's last step, sampled (observables and snapshot) even when it is not a multiple of
  // the intervals, so that the file ends with the final state whatever intervals were chosen
  // and the run length never depends on them; -1: none.
  Index last_step = -1;
  // float32 per-particle series (positions, velocities, stresses: half the bytes; about 7
  // significant digits); the box, the time series of /observables and the in-run sums stay
  // float64.
  bool single_precision = false;
  // In-run sums of the profiles (io/profile_sampler.hpp): the writer lays out
  // /observables/profile_sums when every > 0; a ProfileSampler fills it.
  ProfileSumsOptions profile;
  // Walls that are bodies of a host code (YADE's Box, Wall, Facet), not particles: the file
  // gets a run with walls' wall observables and /particles/all/wall (every particle 0,
  // suspension), and the host appends the walls' samples (append_host_walls), since only it
  // knows the forces on its bodies. Refused for a scene with wall particles.
  bool host_walls = false;
};

class H5MDWriter final : public Engine {
 public:
  // mode create: new file (replaces an old one). mode resume: reopen an existing file and drop
  // every sample at or after the scene's current step (they were written after the checkpoint
  // the scene was restored from).
  enum class Mode { create, resume };
  using Options = H5MDWriterOptions;
  H5MDWriter(const Scene& scene, const std::string& filename, Index snapshot_every,
             Index observable_every, const RunParameters& parameters, Mode mode = Mode::create,
             const Options& options = {});
  ~H5MDWriter() override;
  std::string name() const override { return "H5MDWriter"; }
  Stage stage() const override { return Stage::observe; }
  void apply(Scene& scene) override;
  bool wants_particle_stress(const Scene& scene) const override;
  // The steps it writes at: multiples of either interval, and the last step.
  std::shared_ptr<Trigger> trigger() const;
  const std::string& filename() const;
  void flush();
  // Closes the file (clearing its open-for-writing mark) and marks it complete; with
  // complete = false (after a failure) it never throws and leaves run_status "running".
  // apply() afterwards is an error.
  void close(bool complete = true);
  bool live_readable() const;  // SWMR writing (false for a file of the earliest format)
  const Options& options() const;
  // The in-run sums' number of slabs (fixed at the start); 0 without in-run sums.
  std::size_t profile_nbins() const;
  // Appends one sample to /observables/profile_sums and flushes (ProfileSampler::apply).
  void append_profile_sums(Index step, double time, const ProfileSample& sample);
  // Appends one sample of the host's walls (options.host_walls) and flushes: the stress on
  // each wall (force on it / wall area) and the total drag on the suspension, as the
  // observables of a run with wall particles.
  void append_host_walls(Index step, double time, const Vec3& stress_bottom, const Vec3& stress_top,
                         const Vec3& drag_force);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace densus
