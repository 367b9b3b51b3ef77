// A LAMMPS run as a densus run: the dump (lammps_dump.hpp) plus the flow, which a dump does
// not record, converted into a run file of densus' layout (docs/FILE_FORMAT.md) that
// RunReader and compute_profiles() read unchanged. The conversion is the only place that
// knows LAMMPS' conventions (docs/ANALYSIS.md, "LAMMPS runs"):
//   - positions relative to the box's lower corner, wrapped into [0, L);
//   - u_x + velocity_shift: LAMMPS' fix deform / lubricate streams rate (y - ylo), densus
//     rate (y - Ly/2), so the default shift for simple shear is -rate Ly/2 (0 otherwise);
//   - stress: compute stress/atom is S_i (force x length, tension positive) already, six
//     symmetric components; the full tensor is filled symmetrically (densus stores r_y F_x in
//     [1][0], LAMMPS only r_x F_y);
//   - remove_stresslet: lubricate(/poly) with flagfld 1 puts the one-body stresslet
//     (20/3) pi eta a^3 E_xy into each atom's xy stress; densus (the paper) counts pair forces
//     only, so it can be taken out again.
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "profiles/profiles.hpp"
#include "profiles/run_reader.hpp"

namespace densus::analysis {

struct LammpsFlow {
  std::string flow;  // "simple_shear" or "sinusoidal"; empty: from the log, else refused
  double shear_rate = std::numeric_limits<double>::quiet_NaN();
  double kappa = std::numeric_limits<double>::quiet_NaN();
  double eta = std::numeric_limits<double>::quiet_NaN();   // default 1 (SPEC units)
  double mu_p = std::numeric_limits<double>::quiet_NaN();  // bookkeeping only
  double dt = std::numeric_limits<double>::quiet_NaN();    // time = step dt without ITEM: TIME
  double velocity_shift = std::numeric_limits<double>::quiet_NaN();  // NaN: the default above
  bool remove_stresslet = false;
  std::string stress_compute;  // compute ID of the stress columns; empty: the only one
};

// Fills what `flow` leaves unset from a LAMMPS log: `fix ... deform ... xy erate R` (flow
// simple_shear, shear rate R), the last `timestep`, and eta from `pair_style ... lubricate
// or lubricate/poly MU`. Lines still holding a ${variable} are skipped: LAMMPS echoes each
// command again with its variables substituted.
void read_lammps_log(const std::string& log, LammpsFlow& flow);

// Converts the dump into a densus run file `out`. Throws InputError naming the missing
// option (--lammps-flow, --shear-rate, --kappa, --lammps-dt) or the bad dump line.
// Returns notes for the profiles' bookkeeping.
std::vector<std::string> convert_lammps_dump(const std::string& dump, const LammpsFlow& flow,
                                             const std::string& out);

// A run to analyse: a densus run file as it is, or a LAMMPS dump (detected by content, or
// forced) converted into a temporary run file (kept when `keep_as` is given), removed again
// at the end.
class AnalysisRun {
 public:
  AnalysisRun(const std::string& path, bool force_lammps, const LammpsFlow& flow,
              const std::string& keep_as = "");
  ~AnalysisRun();
  AnalysisRun(const AnalysisRun&) = delete;
  AnalysisRun& operator=(const AnalysisRun&) = delete;
  const RunReader& reader() const { return *reader_; }
  bool from_lammps() const { return !converted_.empty(); }
  // Puts the original file name and the conversion's notes into the profiles' bookkeeping
  // (for a densus run file: a note when options for LAMMPS dumps were given).
  void annotate(ProfileRunInfo& info) const;

 private:
  std::string path_, converted_;
  bool temporary_ = false;
  std::vector<std::string> notes_;
  std::unique_ptr<RunReader> reader_;
};

}  // namespace densus::analysis
