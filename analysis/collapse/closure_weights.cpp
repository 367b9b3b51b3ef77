#include "collapse/closure_weights.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <tuple>

namespace densus::analysis {

namespace {
// the constrained pair is put this far inside the condition, so that the refitted laws (whose
// slopes are F2's, unchanged) meet it despite rounding
constexpr double kInside = 1e-3;
constexpr std::size_t kGrid = 200;  // s values scanned before the golden-section refinement

const LawFit* find(const std::vector<LawFit>& laws, const std::string& name) {
  for (const auto& l : laws)
    if (l.name == name) return &l;
  return nullptr;
}

const OptimumResult* find(const std::vector<OptimumResult>& o, const std::string& name) {
  for (const auto& x : o)
    if (x.relation == name) return &x;
  return nullptr;
}
}  // namespace

namespace {

// The search for the pair (r, s) nearest the free optima that keeps the F1b closure
// invertible. For given s the condition is linear in r on each branch (slope_min times s r):
//   r c_k >= d,  c_k = s (A_k - kInside) - q (1 - e/M),  d = p (s - 1 + e/M),
// with r q < p; so r lies in an interval, and the S of F3 is taken at the point of that
// interval nearest its free optimum (S rises away from its minimum over the scanned ranges)
struct WeightSearch {
  const std::vector<Point>& pts;
  const Relation& r3;
  const Relation& rb;
  const OptimumResult& o3;
  const OptimumResult& ob;
  ClosureWeights w0;
  std::vector<double> A;  // F2's slopes as the condition reaches them (f2_slope_reach)

  bool r_for(double s, double* r) const {
    const double M = kMaxJammingExponent;
    double lo = std::max(r3.lo, 0.0), hi = std::min(r3.hi, w0.p / w0.q);
    const double d = w0.p * (s - 1 + w0.e / M);
    for (const double a : A) {
      const double c = s * (a - kInside) - w0.q * (1 - w0.e / M);
      if (c > 0)
        lo = std::max(lo, d / c);
      else if (c < 0)
        hi = std::min(hi, d / c);
      else if (d > 0)
        return false;
    }
    // open at r = 0 and r q = p: the closure has no jamming exponent there
    lo = std::max(lo, 1e-6);
    hi = std::min(hi, w0.p / w0.q * (1 - 1e-6));
    if (lo > hi) return false;
    *r = std::clamp(w0.r, lo, hi);
    return true;
  }

  double S_of(const Relation& rel, double w) const { return quality_hh(rel.transform(pts, w)); }

  // the increase of S (F1b and F3 together) over the free optima at s; infinite: no r
  double cost(double s, double* r) const {
    const double inf = std::numeric_limits<double>::infinity();
    if (!r_for(s, r)) return inf;
    const double c = S_of(rb, s) - ob.S_min + S_of(r3, *r) - o3.S_min;
    return std::isfinite(c) ? c : inf;
  }
};

struct WeightPair {
  double cost = std::numeric_limits<double>::infinity(), s = 0, r = 0;
  std::size_t k = 0;  // grid index
};

// The best of kGrid + 1 values of s in [s_lo, s_hi] (s and r of the free optimum when none).
WeightPair grid_search(const WeightSearch& ws, double s_lo, double s_hi) {
  WeightPair best;
  best.s = ws.w0.s;
  best.r = ws.w0.r;
  for (std::size_t k = 0; k <= kGrid; ++k) {
    const double s = s_lo + (s_hi - s_lo) * static_cast<double>(k) / kGrid;
    double r = 0;
    const double c = ws.cost(s, &r);
    if (c < best.cost) best = {c, s, r, k};
  }
  return best;
}

// Golden section between the grid neighbours of the best grid point.
void golden_section(const WeightSearch& ws, double s_lo, double s_hi, WeightPair& best) {
  const double h = (s_hi - s_lo) / kGrid;
  double a = std::max(s_lo, s_lo + h * (static_cast<double>(best.k) - 1)),
         b = std::min(s_hi, s_lo + h * (static_cast<double>(best.k) + 1));
  const double g = (std::sqrt(5.0) - 1) / 2;
  for (int it = 0; it < 30; ++it) {
    const double x1 = b - g * (b - a), x2 = a + g * (b - a);
    double r1 = 0, r2 = 0;
    const double c1 = ws.cost(x1, &r1), c2 = ws.cost(x2, &r2);
    for (const auto& [c, x, r] : {std::tuple{c1, x1, r1}, std::tuple{c2, x2, r2}})
      if (c < best.cost) {
        best.cost = c;
        best.s = x;
        best.r = r;
      }
    if (c1 < c2)
      b = x2;
    else
      a = x1;
  }
}

// The constrained pair into out, with its S, margins and note.
void record_constrained(const WeightSearch& ws, const WeightPair& best, ConstrainedWeights& out) {
  const auto& w0 = ws.w0;
  out.constrained.r = best.r;
  out.constrained.s = best.s;
  out.S_F3 = ws.S_of(ws.r3, best.r);
  out.S_F1b = ws.S_of(ws.rb, best.s);
  out.outside_S1 =
      best.r < ws.o3.lo_S1 || best.r > ws.o3.hi_S1 || best.s < ws.ob.lo_S1 || best.s > ws.ob.hi_S1;
  const double smin = f1b_slope_min(out.constrained);
  out.margin.clear();
  for (const double x : ws.A) out.margin.push_back(x - smin);
  char buf[300];
  std::snprintf(
      buf, sizeof buf,
      "the free optimum (r = %.4f, s = %.4f) folds the F1b closure; constrained: "
      "r = %.4f (S = %.2fx S_min), s = %.4f (S = %.2fx S_min), total S increase %.3g%s",
      w0.r, w0.s, best.r, out.S_F3 / ws.o3.S_min, best.s, out.S_F1b / ws.ob.S_min, best.cost,
      out.outside_S1 ? " (outside the S+1 interval: the data prefer a folding closure)" : "");
  out.note = buf;
}

}  // namespace

ConstrainedWeights constrain_closure_weights(const std::vector<Relation>& rels,
                                             const std::vector<Point>& pts,
                                             const std::vector<OptimumResult>& optima,
                                             const std::vector<LawFit>& laws_free) {
  ConstrainedWeights out;
  const auto* f2 = find(laws_free, "F2");
  const auto *o3 = find(optima, "F3"), *ob = find(optima, "F1b");
  const Relation *r3 = nullptr, *rb = nullptr;
  for (const auto& r : rels) {
    if (r.name == "F3") r3 = &r;
    if (r.name == "F1b") rb = &r;
  }
  if (!f2 || !o3 || !ob || !r3 || !rb || !find(laws_free, "F1b") || !find(laws_free, "F3"))
    return out;
  out.checked = true;
  out.free = out.constrained = closure_weights_of(laws_free);
  out.S_F3_min = out.S_F3 = o3->S_min;
  out.S_F1b_min = out.S_F1b = ob->S_min;
  out.margin_free = out.margin = f1b_invertibility_margins(laws_free);
  bool ok = !out.margin.empty();
  for (const double m : out.margin) ok = ok && m >= 0;
  if (ok) return out;

  const WeightSearch ws{pts, *r3, *rb, *o3, *ob, out.free, f2_slope_reach(*f2)};
  const double s_lo = std::max(rb->lo, 1e-3), s_hi = rb->hi;
  WeightPair best = grid_search(ws, s_lo, s_hi);
  out.moved = true;
  if (!std::isfinite(best.cost)) {
    out.feasible = false;
    out.note =
        "no weights r (F3) and s (F1b) in the search ranges keep the F1b closure invertible "
        "with F2's slopes at p = " +
        std::to_string(ws.w0.p) + ": predict --weights optimum uses the free optimum";
    return out;
  }
  golden_section(ws, s_lo, s_hi, best);
  record_constrained(ws, best, out);
  return out;
}

}  // namespace densus::analysis
