#include "predict/closure_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/levmar.hpp"
#include "core/text_io.hpp"

namespace densus::analysis {

namespace {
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

constexpr double kFailResidual = 5.0;

// Writes fit coordinates q into L; tied F2 slopes (equal to alpha_2 in `tied`) follow alpha_2.
void set_coords(const std::vector<CalibrationResult::Coord>& coords, const double* q,
                const std::vector<LawFit>& tied, std::vector<LawFit>& L) {
  for (std::size_t k = 0; k < coords.size(); ++k) {
    const auto& c = coords[k];
    // a jamming point above another coordinate's (F3's above F1b's) moves with it
    const double edge = c.above < k ? L[coords[c.above].law].value[coords[c.above].index] : c.edge;
    L[c.law].value[c.index] = c.bounded ? edge + std::exp(q[k]) : q[k];
  }
  for (std::size_t k = 0; k < L.size(); ++k)
    if (L[k].name == "F2") {
      const auto& o = tied[k].value;
      if (o[1] == o[2]) L[k].value[1] = L[k].value[2];
      if (o[3] == o[2]) L[k].value[3] = L[k].value[2];
    }
}  // ln units: a point the closure cannot evaluate

constexpr double kMaxLogPriorWidth = 3.0;
// The calibrated closure's J(phi) must fall with phi from the loosest IH point to the end of its
// range: a rise there is a state the flow cannot pass (the stagnation bins need J below the
// minimum). Fitting ln J, ln mu, ln Theta_s of the IH points alone, the calibration did not see
// it: it could move F2's slopes so that, with F3's jamming point on F1b's, J rose by orders of
// magnitude towards the jamming point, where the densest IH bins have their smallest J. Each rise
// of ln J between neighbours of a grid of kMonotoneGrid steps is a residual, times kMonotoneWeight
// (a rise of 0.1 in ln J costs as much as a prior off by one width).
constexpr std::size_t kMonotoneGrid = 80;
constexpr double kMonotoneWeight = 10.0;
constexpr double kMaxRise = 5.0;  // a single step's penalty is capped (J -> infinity at phi_J)
// The grid ends this far above the densest IH point (or at the closure's range end): the rises
// that stop dense runs lie just around the end of the data; further out the closure is an
// extrapolation of jamming points the data do not place, and a penalty there costs the
// calibration its fit to the IH points.
constexpr double kRiseBeyondData = 0.03;
// A rise of ln J between grid neighbours above this calls for the penalised stage.
constexpr double kRiseToPenalise = 0.1;
constexpr double kJamAboveEdge = 0.01;

// The rises of ln J between neighbours of a grid from `lo` to the end of the closure's range
// (0 where it falls or has no answer), each capped at kMaxRise; only where the closure is F1b's
// alone: a rise across the auto blend (F1a's J below F1b's at the hand-over) is another matter,
// which `predict` meets by falling back to F1b alone (penalised here, the calibration gave up
// fitting the IH points to flatten it).
std::vector<double> lnJ_rises(const Closure& cl, double lo, double hi, bool ok = true) {
  std::vector<double> out;
  lo = std::max(lo, cl.f1b_alone_above());
  hi = std::min(hi, cl.phi_max());
  double prev = std::nan("");
  for (std::size_t k = 0; k <= kMonotoneGrid; ++k) {
    const double u =
        1e-4 + (1 - 2e-4) * static_cast<double>(k) / static_cast<double>(kMonotoneGrid);
    double J, mu, th;
    const double x = lo + (hi - lo) * u;
    const double lj =
        ok && lo < cl.phi_max() && cl.eval(x, J, mu, th) && J > 0 ? std::log(J) : std::nan("");
    if (k > 0)
      out.push_back(std::isfinite(lj) && std::isfinite(prev) ? std::clamp(lj - prev, 0.0, kMaxRise)
                                                             : 0.0);
    prev = lj;
  }
  return out;
}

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
}  // namespace

double f1b_closure_coefficient(const std::vector<LawFit>& laws) {
  return f1b_closure_slope_min(laws, std::numeric_limits<double>::infinity());
}

double f1b_closure_slope_min(const std::vector<LawFit>& laws, double max_exponent) {
  bool b = false, f2 = false, f3 = false;
  for (const auto& l : laws) {
    b = b || l.name == "F1b";
    f2 = f2 || l.name == "F2";
    f3 = f3 || l.name == "F3";
  }
  if (!b || !f2 || !f3) return std::nan("");
  return f1b_slope_min(closure_weights_of(laws), max_exponent);
}

namespace {

// The IH points the closure is calibrated on (positive J, mu, Theta_s) and the edges of their
// phi: the densest of all, the densest below phi_J^H (F1a_IH's), the loosest.
struct IhEdges {
  std::vector<const Point*> ih;
  double all = 0, below = 0, min = 1;
};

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

// Which relations the closure uses (as Closure: rods and spheres without F1a_IH use F1b), and
// the F1b closure's lower bound on F2's slopes.
struct RelationsUsed {
  bool f1a = false, f1b = false;
  double slope_min = std::nan("");
};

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

// The parameters of the relations the closure uses, less those that stay where they are.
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

// F3's phi_J^IH is kept at or above F1b's. At F1b's jamming point J/Theta_s -> 0 and the flow
// stops; were F3 to vanish first, mu^r = F1b/F3 would diverge at finite J, before the flow
// stops, and the closure's phi range would end there (F3's jamming point is its upper
// end): mu rose near the end of the range, and the stagnation bins of the denser runs stopped
// there. With F3's above F1b's, mu -> 0 where J -> 0, as the shear
// stress does at a stagnation plane; the paper has one phi_J^IH for both (the limit).
struct JamOrder {
  std::size_t f1b = 0, f3 = 0;
  bool ordered = false;
};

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

// What the fit's residuals need: the closure at the coordinates q, the points with their
// weights, the priors and (second stage) the rises of J.
struct CalibrationFit {
  const std::vector<LawFit>& laws;
  const std::vector<WeightedPoint>& fitted;
  const std::vector<Param>& par;
  const std::vector<CalibrationResult::Coord>& coords;
  System system;
  ClosureMode mode;
  double phi_JH, blend_width;
  bool largest_root;
  const IhEdges& edges;
  std::vector<LawFit> work;
  bool penalise = false;  // the second stage (see fit_in_two_stages)

  Closure closure_at(const double* q) {
    set_coords(coords, q, laws, work);
    Closure cl(work, system, mode, phi_JH, blend_width);
    cl.set_largest_root(largest_root);
    return cl;
  }

  void residuals(const double* q, double* r) {
    std::size_t m = 0;
    bool ok = true;
    const Closure cl = closure_at(q);
    for (const auto& w : fitted) {
      double J, mu, th;
      const Point* p = w.point;
      const bool e = ok && cl.eval(p->phi, J, mu, th);
      r[m++] = std::sqrt(w.wJ) * (e ? std::log(J / p->J) : kFailResidual);
      r[m++] = std::sqrt(w.wmu) * (e ? std::log(mu / p->mu) : kFailResidual);
      r[m++] = std::sqrt(w.wtheta) * (e ? std::log(th / p->theta) : kFailResidual);
    }
    for (std::size_t k = 0; k < par.size(); ++k) {
      const double v = work[par[k].law].value[par[k].index];
      r[m++] = (v - par[k].prior) / par[k].prior_sd;
    }
    // J(phi) must not rise with phi on the closure's range (see kMonotoneWeight)
    if (penalise)
      for (double rise : lnJ_rises(cl, edges.min, edges.all + kRiseBeyondData, ok))
        r[m++] = kMonotoneWeight * rise;
  }

  // the largest rise of the closure's J at the coordinates q
  double max_rise(const std::vector<double>& q) {
    const Closure cl = closure_at(q.data());
    double m = 0;
    for (double rise : lnJ_rises(cl, edges.min, edges.all + kRiseBeyondData)) m = std::max(m, rise);
    return m;
  }
};

// The start of the fit: the priors, in the fit's coordinates.
std::vector<double> start_of(const std::vector<Param>& par, const JamOrder& jo) {
  std::vector<double> start;
  for (const auto& p : par)
    start.push_back(p.jam || p.slope_bound
                        ? std::log(std::max(p.prior - p.edge, p.slope_bound ? 0.01 : 1e-3))
                        : p.prior);
  if (jo.ordered) start[jo.f3] = std::log(std::max(par[jo.f3].prior - par[jo.f1b].prior, 1e-3));
  return start;
}

// Two stages: the fit to the points alone, then, only where its J rises, the fit with the
// rises penalised, started from the first. Penalised from the start, the fit could end in a
// worse optimum where the first had no rise at all (a rise where there was none, and a fit
// to the points worse than the collapse fits)
// (not where an F2 slope lies below the closure's coefficient, det < 0: that rise is a fold's,
// which no smooth closure removes; flattening it costs the fit to the points, and `predict`
// names the fold)
LmResult fit_in_two_stages(CalibrationFit& fit, LmProblem& prob, bool& penalised) {
  LmResult res = levmar(prob, true);
  bool folded = false;
  set_coords(fit.coords, res.p.data(), fit.laws, fit.work);
  for (const auto& l : fit.work)
    if (l.name == "F2")
      for (std::size_t k = 1; k < l.value.size(); ++k)
        folded = folded || l.value[k] < f1b_closure_coefficient(fit.work);
  const double rise1 = fit.max_rise(res.p);
  if (rise1 > kRiseToPenalise && !folded) {
    fit.penalise = true;
    prob.start = res.p;
    prob.n_residuals += kMonotoneGrid;
    const auto res2 = levmar(prob, true);
    if (fit.max_rise(res2.p) < rise1) res = res2, penalised = true;
    fit.penalise = false;
  }
  return res;
}

// The fitted errors, mapped back to the parameters' units.
void record_errors(CalibrationResult& out, const std::vector<Param>& par, const LmResult& res) {
  for (std::size_t k = 0; k < par.size(); ++k) {
    const auto& p = par[k];
    auto& l = out.laws[p.law];
    const double sd = res.err.size() > k ? res.err[k] : std::nan("");
    if (l.error.size() > p.index)
      l.error[p.index] =
          p.jam || p.slope_bound ? std::exp(res.p[k]) * sd : sd;  // delta method for the map
    const auto a = out.coords[k].above;  // plus the error of the point it sits above
    if (a < k && l.error.size() > p.index) {
      const double ea = out.laws[par[a].law].error[par[a].index];
      l.error[p.index] = std::hypot(l.error[p.index], ea);
    }
  }
}

// Each calibrated law's message: on which points, with which weights.
void mark_calibrated(std::vector<LawFit>& laws, CalibrationWeighting weighting) {
  for (auto& l : laws)
    if (l.name == "F2" || l.name == "F3" || l.name == "F1b" || l.name == "F1a_IH")
      l.message +=
          "; calibrated with the closure on the " +
          std::string(weighting == CalibrationWeighting::with_homogeneous ? "H and IH points"
                                                                          : "IH points") +
          " (" + calibration_weighting_name(weighting) + " weights)";
}

// The calibration's message: which jamming points were ordered or moved.
void note_jamming_points(CalibrationResult& out, const std::vector<LawFit>& laws,
                         const std::vector<Param>& par, const JamOrder& jo) {
  if (jo.ordered)
    out.message += "; F3's phi_J^IH kept at or above F1b's (collapse: " +
                   format_number(laws[par[jo.f3].law].value[par[jo.f3].index]) + " and " +
                   format_number(laws[par[jo.f1b].law].value[par[jo.f1b].index]) + ")";
  for (const auto& p : par)
    if (p.moved)
      out.message += "; " + out.laws[p.law].name + " phi_J^IH, unconstrained in the collapse (" +
                     format_number(laws[p.law].value[p.index]) + "), started just above the data";
}

// The weighted sum of squares the fit minimised, on the points it fitted (with the rises of J
// where the penalised stage was taken).
double objective(const std::vector<WeightedPoint>& fitted, const Closure& c, bool penalised,
                 const IhEdges& edges) {
  double o = 0;
  for (const auto& w : fitted) {
    double J, mu, th;
    const Point* p = w.point;
    if (!c.eval(p->phi, J, mu, th)) continue;
    const double lj = std::log(J / p->J), lm = std::log(mu / p->mu), lt = std::log(th / p->theta);
    o += w.wJ * lj * lj + w.wmu * lm * lm + w.wtheta * lt * lt;
  }
  if (penalised)
    for (double rise : lnJ_rises(c, edges.min, edges.all + kRiseBeyondData))
      o += kMonotoneWeight * kMonotoneWeight * rise * rise;
  return o;
}

}  // namespace

CalibrationResult calibrate_closure(const std::vector<LawFit>& laws, const std::vector<Point>& pts,
                                    System system, ClosureMode mode, double phi_JH,
                                    double blend_width, CalibrationWeighting weighting) {
  CalibrationResult out;
  out.weighting = weighting;
  out.laws = laws;
  Closure c0(laws, system, mode, phi_JH, blend_width);
  choose_root_rule(c0, pts);
  out.largest_root = c0.largest_root();
  out.before = closure_fit(c0, pts);
  const IhEdges edges = ih_edges(pts, phi_JH);
  const std::vector<Param> par =
      calibrated_params(laws, relations_used(laws, system, mode, phi_JH), edges);
  const JamOrder jo = jam_order(par, laws);
  out.n_parameters = par.size();
  if (edges.ih.size() < 3 || par.empty()) {
    out.after = out.before;
    out.message = "not calibrated: " + std::to_string(edges.ih.size()) + " inhomogeneous points";
    return out;
  }
  for (const auto& p : par) out.coords.push_back({p.law, p.index, p.jam || p.slope_bound, p.edge});
  if (jo.ordered) out.coords[jo.f3].above = jo.f1b;
  const auto fitted = calibration_points(pts, weighting);
  CalibrationFit fit{laws,        fitted,           par,   out.coords, system, mode, phi_JH,
                     blend_width, out.largest_root, edges, laws,       false};
  LmProblem prob;
  prob.n_residuals = 3 * fitted.size() + par.size();  // + kMonotoneGrid in the second stage
  prob.max_iterations = 300;
  prob.start = start_of(par, jo);
  prob.residuals = [&fit](const double* q, double* r) { fit.residuals(q, r); };
  bool penalised = false;  // the second stage's result was taken
  LmResult res;
  try {
    res = fit_in_two_stages(fit, prob, penalised);
  } catch (const InputError& e) {
    out.after = out.before;
    out.coords.clear();
    out.message = std::string("not calibrated: ") + e.what();
    return out;
  }
  set_coords(out.coords, res.p.data(), laws, out.laws);
  record_errors(out, par, res);
  mark_calibrated(out.laws, weighting);
  Closure c1(out.laws, system, mode, phi_JH, blend_width);
  c1.set_largest_root(out.largest_root);
  out.after = closure_fit(c1, pts);
  out.iterations = res.iterations;
  out.q = res.p;
  out.cov = res.cov;
  out.converged = res.converged;
  out.message = res.message;
  note_jamming_points(out, laws, par, jo);

  // calibration must not make the closure worse than the collapse fits it started from: on the
  // points, and where the second stage was taken also in the rises of J it penalises (the
  // collapse fits may fit the points better with a J that rises)
  if (out.before.n == out.after.n &&
      !(objective(fitted, c1, penalised, edges) <= objective(fitted, c0, penalised, edges))) {
    out.laws = laws;
    out.after = out.before;
    out.coords.clear();
    out.q.clear();
    out.cov.clear();
    out.message = "kept the collapse fits (calibration did not improve the closure)";
  }
  return out;
}

std::vector<LawFit> laws_at(const CalibrationResult& cal, const std::vector<double>& q) {
  if (q.size() != cal.coords.size())
    throw InputError("laws_at: " + std::to_string(q.size()) + " coordinates for " +
                     std::to_string(cal.coords.size()) + " parameters");
  std::vector<LawFit> L = cal.laws;
  set_coords(cal.coords, q.data(), cal.laws, L);
  return L;
}

}  // namespace densus::analysis
