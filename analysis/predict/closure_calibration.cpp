#include "predict/closure_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/levmar.hpp"
#include "core/text_io.hpp"
#include "predict/calibration_parameters.hpp"

namespace densus::analysis {

using namespace calibration;

namespace {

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
