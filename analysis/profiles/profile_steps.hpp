// The steps compute_profiles() takes whatever it averages (snapshots or in-run sums): what
// the run is, the start of its steady state, the window of frames, and the result.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "profiles/profiles.hpp"
#include "profiles/run_reader.hpp"

namespace densus::analysis::profile_steps {

// A number as %g prints it (std::to_string gives 30 digits for 1e30 and 0.000000 for 1e-7).
std::string fmt_g(double v);

// What the run's parameters say about it, and its reader's warnings.
void describe_run(const RunReader& run, ProfileRunInfo& info);

// The particle set binned (automatic: bodies when the file has rods); throws for bodies or
// members without rods.
ParticleMode particle_mode(const RunReader& run, const ProfileOptions& opt, ProfileRunInfo& info);

// What the start needs beyond /observables, from the frames averaged: the migration amplitude
// of every frame (inhomogeneous runs), and the box P and mu of every frame (runs without
// observables), with the name of where they come from.
struct StartInputs {
  std::function<Series()> migration;
  std::function<void(std::vector<double>& time, std::vector<double>& P, std::vector<double>& mu)>
      box_pressure_mu;
  std::string frames = "the snapshots";
};

// The start of the steady state: the user's, else MSER-5's on the observables (and the
// migration amplitude for inhomogeneous runs).
void steady_start(const RunReader& run, const ProfileOptions& opt, const StartInputs& in,
                  ProfileRunInfo& info);

// The frames averaged: those with times in [t_start, t_end], every stride-th. `noun` names a
// frame in the error for an empty window ("snapshot", "sample").
std::vector<std::size_t> window_frames(const std::vector<double>& times, const ProfileOptions& opt,
                                       const std::string& noun, ProfileRunInfo& info);

// Before the first frame: a run with walls and the uniform P takes the P of the gap's interior
// bins (wall_region 0) instead of the whole box's.
void prepare(ProfileAccumulator& acc, const RunReader& run, const SlabGeometry& g,
             const ProfileOptions& opt);

// The result of the accumulated frames, with the notes on lone du windows.
ProfileResult finish(const ProfileAccumulator& acc, const RunReader& run, ProfileRunInfo& info,
                     const ProfileOptions& opt);

// The momentum-balance length of the run's particles (drag_length.hpp): every sphere's radius,
// the free spheres' volumes and the rods' union volumes `body_volume`.
double drag_length_of(const RunReader& run, const std::vector<double>& body_volume, double a);

}  // namespace densus::analysis::profile_steps

namespace densus::analysis {

// The profiles from the run's in-run sums (profile_sums.cpp).
ProfileResult profiles_from_sums(const RunReader& run, const ProfileOptions& opt, ParticleMode mode,
                                 ProfileRunInfo& info);

}  // namespace densus::analysis
