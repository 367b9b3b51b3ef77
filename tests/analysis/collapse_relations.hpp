// The scaling relations a prediction test starts from, as `collapse` makes them from a committed
// point set (phi_J^H from the homogeneous points, then the master curves of `spec`), and the
// closure calibrated on them; shared by the prediction test files.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "collapse/optimiser.hpp"
#include "collapse/relations.hpp"
#include "core/error.hpp"
#include "laws/fit_laws.hpp"
#include "laws/master_curves.hpp"
#include "laws/points.hpp"
#include "predict/closure_calibration.hpp"
#include "predict/predict.hpp"
#include "predict/predict_bands.hpp"

namespace densus::analysis::test {

struct Relations {
  PointSet set;
  double phi_JH = std::nan("");
  std::vector<LawFit> laws;
  System sys = System::spheres;
};

inline Relations relations_from(const std::string& points_csv, System sys,
                                const CollapseSpec& spec) {
  Relations r;
  r.sys = sys;
  r.set = load_points({points_csv}, PhiEstimator::overlap);
  r.phi_JH = fit_homogeneous_laws(r.set.homogeneous(), true)[1].value[0];
  r.laws = fit_master_curves(r.set.points, spec, r.phi_JH);
  return r;
}

inline Closure calibrated(const Relations& rel, ClosureMode mode, double phi_bar,
                          CalibrationResult* out = nullptr) {
  const auto cal = calibrate_closure(rel.laws, rel.set.points, rel.sys, mode, rel.phi_JH, 0.005);
  if (out) *out = cal;
  Closure cl(cal.laws, rel.sys, mode, rel.phi_JH);
  cl.set_largest_root(cal.largest_root);
  cl.restrict_to_data(data_range(rel.set.points).phi_lo, phi_bar);
  return cl;
}

inline const LawFit& law(const std::vector<LawFit>& laws, const std::string& name) {
  for (const auto& l : laws)
    if (l.name == name) return l;
  throw InputError("no law " + name);
}

}  // namespace densus::analysis::test
