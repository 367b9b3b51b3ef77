// The parameters the closure calibration fits (closure_calibration.hpp): which they are, their
// bounds and their priors from the collapse fits, and where the fit starts.
#pragma once

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "laws/fit_laws.hpp"
#include "laws/master_curves.hpp"
#include "laws/points.hpp"
#include "predict/closure.hpp"

namespace densus::analysis::calibration {

// One calibrated parameter: laws[law].value[index], optionally a jamming point mapped as
// phi_J = edge + exp(theta) so that it stays above the densest point its relation covers.
struct Param {
  std::size_t law = 0, index = 0;
  bool jam = false;
  double edge = 0;
  double prior = 0, prior_sd = 0;  // in the parameter's own units (phi for jamming points)
  bool moved = false;              // unconstrained jamming point: prior just above the data
  bool slope_bound = false;        // F2 slope kept above the F1b closure's bound (edge)
};

// The widest prior of a log amplitude (a factor e^3), and how far above the densest point an
// unconstrained jamming point's prior is put (and its width).
inline constexpr double kMaxLogPriorWidth = 3.0;
inline constexpr double kJamAboveEdge = 0.01;

// The IH points the closure is calibrated on (positive J, mu, Theta_s) and the edges of their
// phi: the densest of all, the densest below phi_J^H (F1a_IH's), the loosest.
struct IhEdges {
  std::vector<const Point*> ih;
  double all = 0, below = 0, min = 1;
};

IhEdges ih_edges(const std::vector<Point>& pts, double phi_JH);

// Which relations the closure uses (as Closure: rods and spheres without F1a_IH use F1b), and
// the F1b closure's lower bound on F2's slopes.
struct RelationsUsed {
  bool f1a = false, f1b = false;
  double slope_min = std::nan("");
};

RelationsUsed relations_used(const std::vector<LawFit>& laws, System system, ClosureMode mode,
                             double phi_JH);

// The parameters of the relations the closure uses, less those that stay where they are.
std::vector<Param> calibrated_params(const std::vector<LawFit>& laws, const RelationsUsed& use,
                                     const IhEdges& edges);

// F3's phi_J^IH is kept at or above F1b's. At F1b's jamming point J/Theta_s -> 0 and the flow
// stops; were F3 to vanish first, mu^r = F1b/F3 would diverge at finite J, before the flow
// stops, and the closure's phi range would end there (F3's jamming point is its upper
// end): mu rose near the end of the range, and the stagnation bins of the denser runs stopped
// there. With F3's above F1b's, mu -> 0 where J -> 0, as the shear
// stress does at a stagnation plane; the paper has one phi_J^IH for both (the limit).
// The jamming points of F1b and F3 among the parameters (par.size(): absent).
struct JamOrder {
  std::size_t f1b = 0, f3 = 0;
  bool ordered = false;
};

JamOrder jam_order(const std::vector<Param>& par, const std::vector<LawFit>& laws);

// The start of the fit: the priors, in the fit's coordinates.
std::vector<double> start_of(const std::vector<Param>& par, const JamOrder& jo);

}  // namespace densus::analysis::calibration
