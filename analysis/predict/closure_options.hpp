// The closure options of `predict` that act before the solve: a fixed phi_J^IH (--phi-JIH)
// and the cooperativity length of the nonlocal Theta_s fitted on training profiles (--xi-fit).
#pragma once

#include <string>
#include <vector>

#include "laws/fit_laws.hpp"
#include "laws/points.hpp"
#include "predict/closure.hpp"
#include "predict/nonlocal.hpp"

namespace densus::analysis {

// F1b's and F3's phi_J^IH set to x and marked fixed (as collapse --phi-JIH does), so that the
// calibration keeps them there. Returns the number of IH points at or above x.
std::size_t fix_jamming_point(std::vector<LawFit>& laws, double x, const std::vector<Point>& pts);

// xi fitted on the inhomogeneous profile files with the prediction's closure.
XiFit fit_xi(const Closure& cl, const std::vector<std::string>& files, bool overlap);

// One line: the fitted xi, its error, each run's own xi and the RMS ln(Theta_s/measured) on
// the training runs, local and nonlocal.
std::string xi_fit_note(const XiFit& fit, std::size_t runs);

}  // namespace densus::analysis
