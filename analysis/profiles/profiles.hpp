// Coarse-grained y-profiles of a run (SPEC §6), freud style: construct a ProfileAccumulator,
// add() frames, then read result(). compute_profiles() drives it over a run file, streaming one
// snapshot at a time.
//
// Estimators (per bin b of width w = Ly/nbins, volume V_b = Lx w Lz; <.> = mean over frames):
//   n      = <number of centres in b>
//   phi    = <sum of particle volumes with centre in b> / V_b           (paper)
//   phi_ov = <sum of exact sphere/slab overlap volumes> / V_b          (better)
//   u_x    = <sum u_x,i> / <n>,  du = <sum du_i> / <n>                 (ratio estimators)
//   sigma  = <sum_{centre in b} S_i> / V_b  (paper)  or the line split (line_stress.hpp)
//   gammadot_b = (u_x,b+1 - u_x,b-1) / (2w)  (periodic)
//   P_local = -tr(sigma)/3; P = box average (uniform, the paper's) or P_local (--pressure local);
//   runs with walls: the uniform P is the mean stress of the gap's interior bins (wall_region 0)
//   mu = sigma_xy / P,  J = eta |gammadot| / P,  Theta_s = eta du / (a P)
// Standard errors: Flyvbjerg–Petersen blocking over frames with the delta method for ratios.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/block_average.hpp"
#include "profile/frame_sums.hpp"
#include "profiles/line_stress.hpp"
#include "profiles/run_reader.hpp"
#include "profiles/wall_record.hpp"

namespace densus::analysis {

enum class PressureMode { uniform, local };
enum class StressBinning { centre, line };
enum class ParticleMode { automatic, spheres, bodies, members };
// What the profiles are formed from: automatic takes the in-run sums
// (/observables/profile_sums) when they hold more samples than the snapshots and the box is
// fixed, else the snapshots; or either one.
enum class ProfileSource { automatic, snapshots, sums };

struct ProfileOptions {
  double bin_width = 1.0;         // requested; the actual width is Ly / round(Ly / bin_width)
  double delta = 0.1;             // du window half-width
  bool delta_given = true;        // false: in-run sums use the delta they were made with
  std::optional<double> t_start;  // default: MSER-5 on P and mu
  double t_end = std::numeric_limits<double>::infinity();
  std::size_t stride = 1;
  PressureMode pressure = PressureMode::uniform;
  StressBinning stress = StressBinning::centre;
  ParticleMode particles = ParticleMode::automatic;
  ProfileSource source = ProfileSource::automatic;
};

// The per-particle input of one frame (common/profile/frame_sums.hpp).
using profile::ParticleData;

struct Column {
  std::vector<double> value, error;
};

struct ProfileSummary {  // whole-box values (the homogeneous measurement)
  // phi_err: block-average error of phi, 0 when the volume is fixed (it changes under
  // pressure control)
  double phi = 0, phi_err = 0, P = 0, P_err = 0, mu = 0, mu_err = 0, du = 0, du_err = 0;
  double theta = 0, theta_err = 0, J = 0, J_err = 0, gammadot = 0;
  std::array<double, 9> sigma{}, sigma_err{};
};

struct ProfileResult {
  SlabGeometry geometry;
  double delta = 0.1, eta = 1, a = 1;
  std::size_t n_frames = 0;
  PressureMode pressure = PressureMode::uniform;
  std::vector<double> y;  // bin centres
  Column n, phi, phi_overlap, ux, gammadot, du, P_local, P, mu, J, theta;
  std::vector<double> sigma, sigma_err;  // [nbins][9]
  ProfileSummary box;
  bool plateau_all = true;  // every blocking estimate reached a plateau
  // momentum-balance length from the particles' radii and volumes (drag_length.hpp); NaN when
  // unknown (a profile file written before it was recorded)
  double drag_length = std::numeric_limits<double>::quiet_NaN();
  // Runs with walls (docs/walls.md), per bin: 2 = the bin reaches into a wall layer (outside
  // the gap), 1 = it lies within one large diameter of a wall plane (the layers the wall's
  // structure orders; their stress lacks the wall particles' share of the wall pairs),
  // 0 = the gap's interior. Empty without walls.
  std::vector<int> wall_region;
  // Runs with walls: the walls' geometry and flow, and their stresses over the window
  WallRecord walls;
  // Where the uniform P comes from: "box" (the whole box), or "gap interior" (runs with walls:
  // the mean stress of the bins with wall_region 0; the whole box holds the wall layers, whose
  // volume dilutes the suspension's stress).
  std::string pressure_region = "box";
};

class ProfileAccumulator {
 public:
  ProfileAccumulator(const SlabGeometry& g, double delta);
  // Adds one frame. With `pairs`, the bin stress is the line split of those pair forces
  // (the per-particle stresses are then used for the whole-box value only).
  void add(const ParticleData& p, const std::vector<PairForce>* pairs = nullptr);
  // Adds one frame's sums as profile::frame_sums() forms them (bins: [nbins][kBinColumns],
  // box: [kBoxColumns]); `alone` of `records` particles had no du neighbour.
  void add_sums(const double* bins, const double* box, std::size_t alone, std::size_t records);
  // Runs with walls, before the first frame: the uniform P becomes the mean stress of the bins
  // whose region is 0 (the gap's interior), block-averaged frame by frame like the box's.
  // No bin of region 0: the box's P is kept.
  void use_interior_pressure(const std::vector<int>& wall_region);
  std::size_t frames() const { return box_.count(); }
  // Fraction of particle records whose du window held no other particle (du = 0 there).
  double alone_fraction() const {
    return records_ ? static_cast<double>(alone_) / static_cast<double>(records_) : 0.0;
  }
  // eta, a: units; gammadot_imposed: used for the whole-box J (NaN: none, J from profile).
  ProfileResult result(double eta, double a, PressureMode mode, double gammadot_imposed) const;

 private:
  SlabGeometry g_;
  double delta_;
  std::vector<BlockingAccumulator> bins_;
  BlockingAccumulator box_;
  std::vector<std::size_t> interior_;   // bins of the uniform P with walls (empty: the box)
  BlockingAccumulator interior_sigma_;  // per frame: mean sigma of the interior bins [9]
  profile::FrameSums sums_;
  std::size_t alone_ = 0, records_ = 0;
};

struct ProfileRunInfo {  // bookkeeping written next to the profiles
  std::string source, flow, particles, stress_binning, t_start_method;
  std::string data = "snapshots";  // what was averaged: "snapshots" or "in-run sums"
  bool homogeneous = false, steady_state_reliable = true;
  double t_start = 0, t_end = 0, shear_rate = 0, kappa = 0, phi_bar = 0, mu_p = 0;
  std::size_t n_frames = 0, n_snapshots_in_file = 0;
  std::vector<std::string> notes;
  // a seed average (profile_average.hpp): the runs averaged and each one's window
  std::vector<std::string> averaged_from;
  std::vector<double> averaged_t_start, averaged_t_end;
  std::vector<std::int64_t> averaged_n_frames;
};

// Migration amplitude of every snapshot: the RMS over slabs of width ~4a (round(Ly/4), at
// least 2) of the solid volume by sphere centre, relative to its mean. It grows while shear-
// induced migration builds the phi profile, and settles later than box P and mu do.
std::vector<double> migration_amplitude(const RunReader& run, double ly);

// Reads `run`, finds the steady state, streams the chosen snapshots (or, by opt.source, the
// in-run sums of the chosen samples: profile_sums.hpp) through the accumulator. The start
// (unless given) is the latest of the MSER-5 starts of /observables/pressure,
// /observables/mu and, for inhomogeneous runs, the migration amplitude.
ProfileResult compute_profiles(const RunReader& run, const ProfileOptions& opt,
                               ProfileRunInfo& info);

// Number of bins for a requested width; throws InputError naming bin_width when it is not in
// (0, Ly].
std::size_t bins_for_width(double bin_width, double ly);

}  // namespace densus::analysis
