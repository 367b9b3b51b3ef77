#include "predict/calibration_parameters.hpp"

#include <algorithm>

#include "laws/f1b_invertibility.hpp"
#include "predict/closure_calibration.hpp"

namespace densus::analysis::calibration {

namespace {

bool is_log_amplitude(const std::string& law, std::size_t index) {
  return ((law == "F1b" || law == "F3") && index < 2) || (law == "F1a_IH" && index == 0) ||
         (law == "F2" && index == 0);
}

double floor_of(const std::string& law, std::size_t index) {
  // prior widths never below these: amplitudes are logarithms (0.1: 10 %), slopes and exponents
  // dimensionless, jamming points in phi
  if ((law == "F1b" || law == "F3" || law == "F1a_IH") && index == 2) return 0.005;
  if (law == "F2" && index > 0) return kSlopePriorFloor;
  if (law == "F1a_IH" && index == 1) return 0.05;
  return 0.1;
}

// Parameter i of law l (laws[k]) with its bound and its prior from the collapse fit.
Param param_of(const LawFit& l, std::size_t k, std::size_t i, const RelationsUsed& use,
               const IhEdges& edges) {
  Param p{k, i};
  p.jam = l.name != "F2" && i == 2;
  if (l.name == "F2" && i > 0 && use.f1b && std::isfinite(use.slope_min)) {
    const double e = i < l.error.size() ? l.error[i] : std::nan("");
    const double sd = std::max(std::isfinite(e) ? e : 0.0, floor_of(l.name, i));
    // bounded only where the data allow it (within kMaxSlopeShift prior widths); beyond,
    // the data say this closure is not invertible: left free, and predict says so
    if (l.value[i] > use.slope_min - kMaxSlopeShift * sd && l.value[i] < use.slope_min + sd) {
      p.slope_bound = true;
      p.edge = use.slope_min;
    }
  }
  if (!p.slope_bound) p.edge = l.name == "F1a_IH" ? edges.below : edges.all;
  p.prior = l.value[i];
  const double e = i < l.error.size() ? l.error[i] : std::nan("");
  p.prior_sd = std::max(std::isfinite(e) ? e : 0.0, floor_of(l.name, i));
  // an amplitude the collapse leaves free (ln D0 +- 4e4 with ln D0 + ln D1 fixed, when
  // D1 (phi_J - phi)^2 << 1 on the data) is held within a factor e^3 of its collapse value:
  // the closure cannot tell it either, and an unbounded direction made the covariance
  // draws of the bands meaningless
  if (is_log_amplitude(l.name, i)) p.prior_sd = std::min(p.prior_sd, kMaxLogPriorWidth);
  // phi_J^IH of F1b or F3 that the collapse cannot place (above close packing, or with an
  // error larger than its distance from the densest point) carries no information; the
  // closure then reaches J -> 0 only through Theta_s -> 0, below every measured Theta_s.
  // The densest IH bins, at the stagnation planes where J -> 0, bound it from
  // below, and the paper finds it near random close packing: the prior is put just above
  // them, edge + kJamAboveEdge +- kJamAboveEdge
  // An error of 0 on a fitted (not user-fixed) jamming point is no constraint either: the
  // collapse fit ran it onto the densest point (F3 then is flat up to it); taken at face
  // value it ended the closure's phi range on the densest bin, where the stagnation bins of
  // the denser held-out runs need a larger phi
  const bool known = std::isfinite(e) && (e > 0 || jamming_point_fixed(l));
  if (p.jam && l.name != "F1a_IH" &&
      (l.value[i] > kPhiCloseMax || !(known && e < l.value[i] - p.edge))) {
    p.prior = p.edge + kJamAboveEdge;
    p.prior_sd = kJamAboveEdge;
    p.moved = true;
  }
  return p;
}

}  // namespace

IhEdges ih_edges(const std::vector<Point>& pts, double phi_JH) {
  IhEdges d;
  for (const auto& p : pts) {
    if (p.homogeneous || !(p.J > 0 && p.mu > 0 && p.theta > 0)) continue;
    d.ih.push_back(&p);
    d.all = std::max(d.all, p.phi);
    d.min = std::min(d.min, p.phi);
    if (!std::isfinite(phi_JH) || p.phi < phi_JH) d.below = std::max(d.below, p.phi);
  }
  return d;
}

RelationsUsed relations_used(const std::vector<LawFit>& laws, System system, ClosureMode mode,
                             double phi_JH) {
  bool has_f1a = false;
  for (const auto& l : laws) has_f1a = has_f1a || l.name == "F1a_IH";
  const bool auto_f1b = system == System::rods || !has_f1a || !std::isfinite(phi_JH);
  RelationsUsed u;
  u.f1a = mode == ClosureMode::f1a || (mode == ClosureMode::automatic && !auto_f1b);
  u.f1b = mode != ClosureMode::f1a;
  u.slope_min = u.f1b ? f1b_closure_slope_min(laws) : std::nan("");
  return u;
}

std::vector<Param> calibrated_params(const std::vector<LawFit>& laws, const RelationsUsed& use,
                                     const IhEdges& edges) {
  std::vector<Param> par;
  for (std::size_t k = 0; k < laws.size(); ++k) {
    const auto& l = laws[k];
    const bool used = l.name == "F2" || l.name == "F3" || (l.name == "F1b" && use.f1b) ||
                      (l.name == "F1a_IH" && use.f1a);
    if (!used) continue;
    for (std::size_t i = 0; i < l.value.size(); ++i) {
      // F2: a slope the collapse tied to alpha_2 (too few points on its branch) stays tied
      if (l.name == "F2" && (i == 1 || i == 3) && l.value[i] == l.value[2]) continue;
      // a jamming point the user fixed (collapse or predict --phi-JIH) stays where it was put
      if (l.name != "F2" && i == 2 && jamming_point_fixed(l)) continue;
      par.push_back(param_of(l, k, i, use, edges));
    }
  }
  return par;
}

JamOrder jam_order(const std::vector<Param>& par, const std::vector<LawFit>& laws) {
  JamOrder o{par.size(), par.size()};
  for (std::size_t k = 0; k < par.size(); ++k)
    if (par[k].jam && laws[par[k].law].name == "F1b")
      o.f1b = k;
    else if (par[k].jam && laws[par[k].law].name == "F3")
      o.f3 = k;
  o.ordered = o.f1b < o.f3 && o.f3 < par.size();
  return o;
}

std::vector<double> start_of(const std::vector<Param>& par, const JamOrder& jo) {
  std::vector<double> start;
  for (const auto& p : par)
    start.push_back(p.jam || p.slope_bound
                        ? std::log(std::max(p.prior - p.edge, p.slope_bound ? 0.01 : 1e-3))
                        : p.prior);
  if (jo.ordered) start[jo.f3] = std::log(std::max(par[jo.f3].prior - par[jo.f1b].prior, 1e-3));
  return start;
}

}  // namespace densus::analysis::calibration
