#include "laws/f1b_invertibility.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace densus::analysis {

namespace {
const LawFit* find(const std::vector<LawFit>& laws, const std::string& name) {
  for (const auto& l : laws)
    if (l.name == name) return &l;
  return nullptr;
}
}  // namespace

std::vector<double> f2_slope_reach(const LawFit& f2) {
  std::vector<double> a;
  for (std::size_t i = 1; i < f2.value.size(); ++i) {
    const double e = i < f2.error.size() ? f2.error[i] : std::nan("");
    a.push_back(f2.value[i] +
                kMaxSlopeShift * std::max(std::isfinite(e) ? e : 0.0, kSlopePriorFloor));
  }
  return a;
}

double f1b_slope_min(const ClosureWeights& w, double max_exponent) {
  if (!(w.r > 0 && w.s > 0 && w.p > w.r * w.q)) return std::nan("");
  // det = p (1 - s) - r q + s r alpha, so alpha = base + det / (s r)
  const double base = (w.p * (w.s - 1) + w.r * w.q) / (w.s * w.r);
  return base + (w.p - w.r * w.q) * w.e / (max_exponent * w.s * w.r);
}

double f1b_determinant(const ClosureWeights& w, double alpha) {
  return w.p * (1 - w.s) - w.r * w.q + w.s * w.r * alpha;
}

ClosureWeights closure_weights_of(const std::vector<LawFit>& laws) {
  ClosureWeights w;
  const auto *b = find(laws, "F1b"), *f2 = find(laws, "F2"), *f3 = find(laws, "F3");
  if (!b || !f2 || !f3) return w;
  w.p = f2->get("p");
  w.q = f2->get("q");
  w.r = f3->get("r");
  w.s = b->get("s");
  w.e = b->get("e");
  return w;
}

std::vector<double> f1b_invertibility_margins(const std::vector<LawFit>& laws) {
  const auto* f2 = find(laws, "F2");
  if (!f2 || !find(laws, "F1b") || !find(laws, "F3")) return {};
  const double smin = f1b_slope_min(closure_weights_of(laws));
  std::vector<double> m;
  for (const double a : f2_slope_reach(*f2)) m.push_back(a - smin);
  return m;
}

}  // namespace densus::analysis
