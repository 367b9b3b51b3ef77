#include "collapse/optimiser.hpp"

#include <gsl/gsl_multimin.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "core/error.hpp"
#include "core/levmar.hpp"
#include "laws/resampling.hpp"

namespace densus::analysis {

namespace {
struct NmData {
  const Relation* rel;
  const std::vector<Point>* pts;
};
double nm_f(const gsl_vector* v, void* p) {
  const auto* d = static_cast<const NmData*>(p);
  const double w = gsl_vector_get(v, 0);
  if (w < d->rel->lo || w > d->rel->hi) return 1e30;
  const double q = quality_hh(d->rel->transform(*d->pts, w));
  return std::isfinite(q) ? q : 1e30;
}

// Minimises S over the weight: grid scan, then Nelder–Mead from the best grid point.
double minimise(const Relation& rel, const std::vector<Point>& pts, std::size_t ngrid,
                std::vector<double>* scan_w, std::vector<double>* scan_S, double* smin) {
  double best = std::numeric_limits<double>::infinity(), wbest = rel.paper_value;
  for (std::size_t k = 0; k <= ngrid; ++k) {
    const double w =
        rel.lo + (rel.hi - rel.lo) * static_cast<double>(k) / static_cast<double>(ngrid);
    const double S = quality_hh(rel.transform(pts, w));
    if (scan_w) {
      scan_w->push_back(w);
      scan_S->push_back(S);
    }
    if (S < best) {
      best = S;
      wbest = w;
    }
  }
  gsl_quiet();
  NmData data{&rel, &pts};
  gsl_multimin_function fn{nm_f, 1, &data};
  gsl_vector* x = gsl_vector_alloc(1);
  gsl_vector* step = gsl_vector_alloc(1);
  gsl_vector_set(x, 0, wbest);
  gsl_vector_set(step, 0, (rel.hi - rel.lo) / static_cast<double>(ngrid));
  gsl_multimin_fminimizer* s = gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, 1);
  gsl_multimin_fminimizer_set(s, &fn, x, step);
  for (int it = 0; it < 200; ++it) {
    if (gsl_multimin_fminimizer_iterate(s) != GSL_SUCCESS) break;
    if (gsl_multimin_test_size(gsl_multimin_fminimizer_size(s), 1e-5) == GSL_SUCCESS) break;
  }
  double w = gsl_vector_get(gsl_multimin_fminimizer_x(s), 0),
         S = gsl_multimin_fminimizer_minimum(s);
  if (S > best) {
    S = best;
    w = wbest;
  }
  gsl_multimin_fminimizer_free(s);
  gsl_vector_free(x);
  gsl_vector_free(step);
  if (smin) *smin = S;
  return w;
}
}  // namespace

OptimumResult optimise_relation(const Relation& rel, const std::vector<Point>& pts,
                                std::size_t n_boot, unsigned seed) {
  if (pts.size() < 4) throw InputError("collapse: need at least 4 state points");
  OptimumResult r;
  r.relation = rel.name;
  r.weight_name = rel.weight_name;
  r.paper_value = rel.paper_value;
  r.optimum = minimise(rel, pts, 100, &r.scan_w, &r.scan_S, &r.S_min);
  r.S_paper = quality_hh(rel.transform(pts, rel.paper_value), &r.n_used);
  quality_hh(rel.transform(pts, r.optimum), &r.n_used);
  // S_min + 1 interval, by bisection on each side within the search range
  auto S_at = [&](double w) { return quality_hh(rel.transform(pts, w)); };
  auto edge = [&](double outer) {
    double in = r.optimum, out = outer;
    if (S_at(out) <= r.S_min + 1) return out;  // interval reaches the end of the range
    for (int k = 0; k < 50; ++k) {
      const double mid = 0.5 * (in + out);
      (S_at(mid) <= r.S_min + 1 ? in : out) = mid;
    }
    return 0.5 * (in + out);
  };
  r.lo_S1 = edge(rel.lo);
  r.hi_S1 = edge(rel.hi);
  // Bootstrap. Resampling whole data sets is the honest replica when there are enough of
  // them (runs are the independent units); with fewer than kMinSetsForSetBootstrap a set
  // replica mostly repeats one set, so the state points are resampled within each set instead
  // (stratified: every replica keeps every set, hence every H/IH comparison the quality needs).
  std::vector<int> set_ids;
  for (const auto& p : pts)
    if (std::find(set_ids.begin(), set_ids.end(), p.set) == set_ids.end()) set_ids.push_back(p.set);
  if (n_boot == 0) {
    r.bootstrap_method = "none (--bootstrap 0)";
  } else if (pts.size() < 8) {
    r.bootstrap_method =
        "none: " + std::to_string(pts.size()) + " state points are too few to resample (need >= 8)";
  } else {
    std::mt19937 gen(seed);
    const bool by_set = set_ids.size() >= kMinSetsForSetBootstrap;
    r.bootstrap_method =
        by_set ? "data sets resampled (" + std::to_string(set_ids.size()) + " sets)"
               : "state points resampled within each of the " + std::to_string(set_ids.size()) +
                     " data sets (fewer than " + std::to_string(kMinSetsForSetBootstrap) +
                     " sets: too few to resample whole sets)";
    std::vector<double> opt;
    for (std::size_t b = 0; b < n_boot; ++b) {
      const auto sample =
          by_set ? resample_sets(pts, set_ids, gen) : resample_within_sets(pts, gen);
      opt.push_back(minimise(rel, sample, 40, nullptr, nullptr, nullptr));
    }
    const double m = std::accumulate(opt.begin(), opt.end(), 0.0) / static_cast<double>(opt.size());
    double v = 0;
    for (double o : opt) v += (o - m) * (o - m);
    r.bootstrap_sd = opt.size() > 1 ? std::sqrt(v / static_cast<double>(opt.size() - 1)) : 0.0;
    r.n_boot = n_boot;
  }
  return r;
}

}  // namespace densus::analysis
