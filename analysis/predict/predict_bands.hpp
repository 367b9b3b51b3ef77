// Uncertainty of a prediction and checks that it respects the data behind it.
//
// Bands: the collapse's master curves are refitted on bootstrap replicas of its state points
// (points resampled within each data set, weights and exponents kept as they were; with
// `calibrate`, each replica's closure is calibrated on its own points as the central one), each
// replica's closure is solved for the same imposed flow (started from the central solution),
// and the 16th/84th percentiles per bin (and of P) give a 68 % band. Replicas whose fit or
// solve fails are counted, not hidden.
//
// Physicality: J, mu, Theta_s of a prediction must stay within the ranges the relations were
// fitted on, up to a factor kRangeSlack (J and mu only above: both vanish at the stagnation
// planes, Theta_s both ways), phi below every jamming point the closure uses, and P within
// kPressureFactor of the measured P when one is given.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "laws/master_curves.hpp"
#include "laws/points.hpp"
#include "predict/closure_calibration.hpp"
#include "predict/predict.hpp"

namespace densus::analysis {

inline constexpr double kRangeSlack = 3.0;
inline constexpr double kPressureFactor = 3.0;

struct DataRange {
  double J_lo = 0, J_hi = 0, mu_lo = 0, mu_hi = 0, theta_lo = 0, theta_hi = 0;
  double phi_lo = 0, phi_hi = 0;
};
DataRange data_range(const std::vector<Point>& pts);

// One line per way the prediction violates the data (empty: physical). measured_P <= 0 or NaN:
// no pressure check.
std::vector<std::string> physical_violations(const PredictResult& r, const DataRange& d,
                                             double phi_jam, double measured_P);

// The weights and exponents a set of master curves was fitted with.
CollapseSpec spec_of_laws(const std::vector<LawFit>& laws, System system);

// The closure's scatter about the IH points it was built from, in ln J, ln mu, ln Theta_s (index
// 0, 1, 2): `between` is the RMS over runs (data sets) of each run's mean residual, `within` the
// RMS of the residuals about their run's mean. Most of it can be between runs (J at given phi
// differs from run to run), so a new run lies off the master curves by a run-wide factor and its
// bins scatter about that: bands carry both.
struct ClosureScatter {
  double between[3] = {0, 0, 0}, within[3] = {0, 0, 0};
  std::size_t n_sets = 0, n_points = 0;
};
ClosureScatter closure_scatter(const Closure& cl, const std::vector<Point>& pts);

struct PredictBands {
  std::size_t n_requested = 0, n_ok = 0;
  std::vector<double> phi_lo, phi_hi, J_lo, J_hi, mu_lo, mu_hi, theta_lo, theta_hi;
  double P_lo = 0, P_hi = 0;
  // walls only (empty, NaN without): the particle velocity and the wall stresses
  std::vector<double> u_lo, u_hi;
  double tau_bottom_lo = std::nan(""), tau_bottom_hi = std::nan("");
  double tau_top_lo = std::nan(""), tau_top_hi = std::nan("");
  std::string note;  // why replicas failed, if any did
  std::string method = "bootstrap replicas of the relations";
  bool with_scatter = false;  // the closure's scatter included (prediction_bands_cov)
  ClosureScatter scatter;
};

// `central`: the prediction with the collapse's own master curves (its phi start the replicas).
PredictBands prediction_bands(const std::vector<Point>& pts, const std::vector<LawFit>& laws,
                              System system, ClosureMode mode, double phi_JH, double blend_width,
                              const PredictInput& in, const PredictResult& central,
                              std::size_t n_replicas, bool calibrate = false, unsigned seed = 4242);

// Bands from the calibrated closure's parameter covariance: n_draws parameter sets drawn from
// N(q, cov) of the calibration, each closure solved from the central solution. With `scatter`
// each draw also shifts the closure by run-wide factors exp(N(0, between^2)) in J, mu, Theta_s
// (a new run off the master curves, propagated through the balance to phi and P), and the
// per-bin band is widened by the within-run scatter in quadrature (phi by within_J/|dlnJ/dphi|
// at the bin's phi): a band for measured bins, not only for the master curves. The draws stay
// near the central closure, so they solve where bootstrap refits (each with its own quirks)
// may not, and the band is not biased
// towards the replicas that happen to solve. Assumes independent IH bins (bins of one run are
// correlated: the band is a lower bound on the uncertainty from the relations).
PredictBands prediction_bands_cov(const CalibrationResult& cal, const std::vector<Point>& pts,
                                  System system, ClosureMode mode, double phi_JH,
                                  double blend_width, const PredictInput& in,
                                  const PredictResult& central, std::size_t n_draws,
                                  unsigned seed = 4242, const ClosureScatter* scatter = nullptr);

}  // namespace densus::analysis
