// The closure of the prediction (SPEC §8): the master curves make J, mu, Theta_s functions of
// phi. In logarithms
// (j, m, t) = (ln J, ln mu, ln Theta_s) three of the relations are linear,
//   F1a: m - j = ln F1a(phi)      F1b: j - s t = ln F1b(phi)      F3: j - r m - t = ln F3(phi)
// and F2 is piecewise linear, p m + q t = ln F2(J). With F3 and one of F1a/F1b, m and t are
// linear in j and F2 leaves one piecewise-linear equation for j, solved exactly branch by
// branch. F2's kinks can give several roots: with the paper's exponents (alpha_3 < q <
// alpha_1,2) the F1b closure has two, and on fitted curves whose slopes straddle q (alpha_1 >
// q > alpha_2, as small data sets give) the smallest root can lie a decade or two below every
// data point. Which root is physical is therefore decided by the data: choose_root_rule() takes the
// smallest or the largest root, whichever reproduces the inhomogeneous points' J better.
// With no root, the J of closest approach (a kink of F2) is used. Modes: f1b (rods; spheres above
// phi_J^H), f1a, or auto = F1a below phi_J^H and F1b above (spheres), blended in log space by a
// C1 cubic over +-2 `blend_width` around min(phi_J^H, phi_J of F1a - 3 blend_width), so that
// F1a is never evaluated at its own jamming point.
#pragma once

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "laws/fit_laws.hpp"
#include "laws/master_curves.hpp"
#include "laws/points.hpp"

namespace densus::analysis {

enum class ClosureMode { automatic, f1a, f1b };

inline constexpr double kPhiBelowData = 0.03;

class Closure {
 public:
  Closure(const std::vector<LawFit>& laws, System system, ClosureMode mode, double phi_JH,
          double blend_width = 0.005);
  // J, mu, Theta_s at phi; false when the relations give no finite answer.
  bool eval(double phi, double& J, double& mu, double& theta) const;
  double phi_max() const { return phi_max_; }
  // Lower end of the phi the solver may use (default 0): see restrict_to_data.
  double phi_min() const { return phi_min_; }
  // Narrows [phi_min, phi_max] to the stretch around phi_bar where J(phi) falls strictly,
  // starting at most kPhiBelowData below the loosest data point; returns phi_min.
  double restrict_to_data(double phi_data_min, double phi_bar);
  // Non-empty when F2's slopes straddle the closure's coefficient at a break, so that J(phi)
  // folds there and cannot cross it (the reason a balance needing smaller J fails).
  std::string fold_note() const;
  // Non-empty when F3's jamming point lies at F1b's: why the F1b closure's J rises before it.
  std::string rise_note() const;
  // Where the closure is F1b's alone: above the auto blend (0 for f1b; infinity for f1a).
  double f1b_alone_above() const;
  // Solver coordinate: phi = phi_min + (phi_max - phi_min) / (1 + exp(-z)).
  double z_of(double phi) const;
  void set_largest_root(bool largest) { largest_root_ = largest; }
  // Multiplies J, mu, Theta_s by exp(dlnJ), exp(dlnmu), exp(dlntheta) at every phi: a run whose
  // state lies off the master curves by a run-wide factor (bands: the scatter between runs)
  void set_offsets(double dlnJ, double dlnmu, double dlntheta) {
    off_[0] = dlnJ, off_[1] = dlnmu, off_[2] = dlntheta;
  }
  bool largest_root() const { return largest_root_; }
  // The exponents of Theta_s in F1b (s) and of mu in F3 (r): how J and mu follow a Theta_s
  // other than the closure's at fixed phi (the nonlocal closure, nonlocal.hpp).
  double f1b_s() const { return f1b_.get("s"); }
  double f3_r() const { return f3_.get("r"); }

 private:
  bool solve(bool use_f1a, double phi, double& j, double& m, double& t) const;
  double f1a_weight(double phi) const;  // auto: weight of the F1a closure in the blend
  LawFit f1a_copy_, f1b_, f2_, f3_;
  bool has_f1a_ = false, largest_root_ = false;
  ClosureMode mode_;
  double phi_JH_, width_, phi_max_, phi_min_ = 0, blend_centre_ = 0;
  double off_[3] = {0, 0, 0};
};

// RMS of ln(J_closure(phi_i) / J_i) over the inhomogeneous points the closure covers (how well
// the closure reproduces the data it was built from); `used` receives their number.
double closure_lnJ_rms(const Closure& cl, const std::vector<Point>& pts,
                       std::size_t* used = nullptr);
// The same for J, mu and Theta_s together.
struct ClosureFit {
  double rms_lnJ = std::nan(""), rms_lnmu = std::nan(""), rms_lntheta = std::nan("");
  std::size_t n = 0;
};
ClosureFit closure_fit(const Closure& cl, const std::vector<Point>& pts);
// The floor under any closure: RMS of ln J, ln mu, ln Theta_s of the IH points about their means
// in phi bins of `width`. A closure makes them functions of phi alone, so it cannot miss the
// points by less (up to the bins' own spread): a closure near this floor misses the data
// because J at given phi differs between runs, not because of its form.
ClosureFit phi_function_floor(const std::vector<Point>& pts, double width = 0.01);
// Sets the root rule (smallest or largest J) that reproduces the points better; returns its RMS.
double choose_root_rule(Closure& cl, const std::vector<Point>& pts);

}  // namespace densus::analysis
