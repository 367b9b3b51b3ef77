// Master curves of SPEC §7 (paper Eqs. 9–20) with given weights, fitted in log space by
// Levenberg–Marquardt on mixed homogeneous and inhomogeneous data:
//   F1a  mu/J = eta_0 (phi_J - phi)^-nu            (spheres; H and IH data separately,
//                                                    IH restricted to phi < phi_J^H)
//   F1b  J/Theta_s = A0 - A0/(1 + A1 (phi_J^IH - phi)^e)          (e = 2 spheres, 2.4 rods)
//   F2   mu^p Theta_s^q = F2(J), continuous piecewise power law with breaks J_hi, J_lo:
//        ln F2 = c1 + alpha_k (ln J - ln J_hi) above/between, joined continuously at J_lo
//   F3   J/(mu^r Theta_s) = D0 phi^k - D0 phi^k/(1 + D1 (phi_J^IH - phi)^2)
// `collapse` fits them (and optimises their weights); `predict` builds its closure from them.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "laws/fit_laws.hpp"
#include "laws/points.hpp"

namespace densus::analysis {

enum class System { spheres, rods };

struct CollapseSpec {
  System system = System::spheres;
  double f1b_exponent = 2.0;
  double f2_p = 1.4, f2_q = 0.6;
  double f3_r = 1.1, f3_phi_power = 3.0;
  double f1b_s = 1.0;
  double break_hi = 1e-2, break_lo = 5e-4;
  // phi_J^IH of F1b and F3 fixed at this value (NaN: fitted). The paper finds it close to
  // random close packing; with data that stop well below it the fit cannot place it.
  double phi_JIH = std::nan("");
};
CollapseSpec paper_spec(System s);

// Master-curve fits for the given weights; phi_JH from the homogeneous law (NaN: F1a on IH
// data uses all points). Each LawFit's `fixed` holds the weights used.
std::vector<LawFit> fit_master_curves(const std::vector<Point>& pts, const CollapseSpec& spec,
                                      double phi_JH);

// Parameters of a master curve that its data do not constrain, one line each (empty: all
// constrained): a parameter with relative error above 1 (for amplitudes fitted as ln X, an
// error of ln X above 1: X uncertain by more than a factor e), a jamming point with an error
// larger than its distance from the densest data point (the data cannot tell it from the
// edge of the data), or one above close packing.
// `pts`: the points the collapse used; F1a_IH counts only IH points below phi_JH.
std::vector<std::string> unconstrained_parameters(const LawFit& law, const std::vector<Point>& pts,
                                                  double phi_JH);
// True when the law's jamming point was fixed by the user (collapse --phi-JIH, error 0) rather
// than fitted; a fitted one with error 0 or NaN ran onto the densest point (not determined).
bool jamming_point_fixed(const LawFit& law);
// F2: a branch of the piecewise power law needs this many points to get a slope of its own.
inline constexpr std::size_t kMinBranchPoints = 3;
inline constexpr double kPhiCloseMax = 0.74;  // above any packing of spheres or rods

// Master-curve evaluation (law names F1a_H, F1a_IH, F1b, F2, F3): the right-hand side.
double eval_master(const LawFit& law, double x);

}  // namespace densus::analysis
