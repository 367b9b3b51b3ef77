#include "predict/closure_options.hpp"

#include <algorithm>
#include <limits>

#include "core/error.hpp"
#include "core/text_io.hpp"
#include "profiles/profile_io.hpp"

namespace densus::analysis {

// --phi-JIH: F1b's and F3's phi_J^IH set to X and marked fixed (as collapse --phi-JIH does), so
// that the calibration keeps them there. IH bins at or above X cannot be reproduced (J > 0
// there, the closure's J vanishes at X): they are counted in the note.
std::size_t fix_jamming_point(std::vector<LawFit>& laws, double x, const std::vector<Point>& pts) {
  std::size_t above = 0;
  for (const auto& p : pts)
    if (!p.homogeneous && p.phi >= x) ++above;
  for (auto& l : laws)
    if (l.name == "F1b" || l.name == "F3") {
      l.value[2] = x;
      if (l.error.size() > 2) l.error[2] = 0;
      l.message += "; phi_J^IH fixed at " + format_number(x) + " (predict --phi-JIH; " +
                   std::to_string(above) + " IH points at or above it)";
    }
  return above;
}

std::string xi_fit_note(const XiFit& fit, std::size_t runs) {
  std::string per;
  for (double x : fit.per_run) per += (per.empty() ? "" : ", ") + format_number(x);
  return "fitted on " + std::to_string(runs) + " training runs, " + std::to_string(fit.bins) +
         " bins: xi = " + format_number(fit.xi) + " +- " + format_number(fit.error) + ", per run " +
         per + "; RMS ln(Theta_s/measured) on them " + format_number(fit.rms_local) + " local -> " +
         format_number(fit.rms) + " nonlocal";
}

// xi of the nonlocal Theta_s fitted on training profiles (inhomogeneous runs) with the
// prediction's closure, over 0 <= xi <= Ly/4 of the shortest run (a longer xi smooths
// Theta_s over the whole period: the local Theta_s no longer matters)
XiFit fit_xi(const Closure& cl, const std::vector<std::string>& files, bool overlap) {
  std::vector<XiRun> runs;
  double ly_min = std::numeric_limits<double>::infinity();
  for (const auto& f : files) {
    ProfileResult r;
    ProfileRunInfo info;
    read_profiles_h5(f, r, info);
    if (info.homogeneous)
      throw InputError("--xi-fit " + f + " is a homogeneous run; the fit needs inhomogeneous ones");
    runs.push_back(xi_training_run(cl, r, overlap));
    ly_min = std::min(ly_min, r.geometry.ly);
  }
  return fit_cooperativity_length(runs, ly_min / 4);
}

}  // namespace densus::analysis
