#include "predict/diagnosis.hpp"

#include <gsl/gsl_errno.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/text_io.hpp"

namespace densus::analysis {

namespace {
// mean(phi) of the local balance at pressure P: each bin at the phi in [phi_min, b] where the
// closure's J is the one its velocity difference du needs, J = eta du / (P dy)
double local_mean_phi(const Closure& cl, const std::vector<double>& du, double P, double dy,
                      double eta, double b) {
  const std::size_t n = du.size();
  double mean = 0;
  for (std::size_t l = 0; l < n; ++l)
    mean += phi_of_J(cl, eta * du[l] / (P * dy), cl.phi_min(), b, 60) / static_cast<double>(n);
  return mean;
}
}  // namespace

namespace {

// The closure's range of J on a grid of phi, and the phi of its smallest J.
struct JRange {
  double lo = std::numeric_limits<double>::infinity(), hi = 0, phi_lo = 0;
};

JRange closure_J_range(const Closure& cl) {
  JRange r;
  r.phi_lo = cl.phi_max();
  for (int k = 0; k <= 200; ++k) {
    double J, mu, th;
    const double ph = cl.phi_min() + (cl.phi_max() - cl.phi_min()) * k / 200.0;
    if (cl.eval(ph, J, mu, th)) {
      if (J < r.lo) r.phi_lo = ph;
      r.lo = std::min(r.lo, J);
      r.hi = std::max(r.hi, J);
    }
  }
  return r;
}

// Whether the local balance can hold mass at all, from either end of the closure's J ("" when
// it can).
std::string local_balance_note(const BalanceSystem& sys, const JRange& jr) {
  const PredictInput& in = *sys.in;
  const Closure& cl = *sys.cl;
  const std::size_t n = sys.n;
  const double jlo = jr.lo, phi_jlo = jr.phi_lo;
  std::string why;
  double J0, mu0, th0;
  // Feasibility of the local balance (lambda = 0): a bin needs J_l = |dU_l| eta/(P dy), so
  // the smallest admissible P puts the fastest bin at the closure's largest J; every larger P
  // only raises phi. If even that P gives mean(phi) > phi_bar, mass conservation cannot hold.
  const double jmax = cl.eval(cl.phi_min(), J0, mu0, th0) ? J0 : std::nan("");
  if (std::isfinite(jmax)) {
    const double dyb = in.ly / static_cast<double>(n);
    double dumax = 0;
    std::vector<double> du(n);
    for (std::size_t l = 0; l < n; ++l) {
      du[l] = std::abs(sys.U_face[l] - sys.U_face[(l + n - 1) % n]);
      dumax = std::max(dumax, du[l]);
    }
    const double Pmin = in.eta * dumax / (dyb * jmax);
    // J falls with phi on [phi_min, phi_max]
    const double mean = local_mean_phi(cl, du, Pmin, dyb, in.eta, cl.phi_max());
    if (mean > in.phi_bar)
      why = "; the closure cannot carry the flow: its largest J is " + format_number(jmax) +
            " (at phi = " + format_number(cl.phi_min()) +
            "), and with the fastest bin there the local balance already needs mean(phi) = " +
            format_number(mean) + " > phi_bar = " + format_number(in.phi_bar) +
            " (the closure underestimates J at low phi: compare its J with the data, or use "
            "another --closure)";
    // the other end: the largest admissible P puts the slowest bin at the closure's smallest
    // J; if even that densest state has mean(phi) < phi_bar, the closure cannot give the small
    // J the slowest bins need (a closure whose J is nearly flat in phi)
    double dumin = std::numeric_limits<double>::infinity();
    for (double d : du)
      if (d > 1e-12 * dumax) dumin = std::min(dumin, d);
    if (why.empty() && std::isfinite(dumin) && jlo > 0 && std::isfinite(jlo)) {
      const double Pmax = in.eta * dumin / (dyb * jlo);
      // J taken to fall with phi on [phi_min, phi_jlo]
      const double dense = local_mean_phi(cl, du, Pmax, dyb, in.eta, phi_jlo);
      if (dense < in.phi_bar)
        why = "; the closure cannot give the small J of the slowest bins: its smallest J is " +
              format_number(jlo) + " (at phi = " + format_number(phi_jlo) +
              "), and with the slowest bin there the local balance reaches only mean(phi) = " +
              format_number(dense) + " < phi_bar = " + format_number(in.phi_bar) +
              " (its J does not fall far enough with phi: compare it with the data's at the "
              "densest points, calibrate it, or use another --closure)";
    }
  }
  return why;
}

// Where the continuation stopped with bins at the dense end of the closure's range, the
// balance needs a smaller J there than the closure gives: said, with the relation at fault.
std::string stalled_continuation_note(const BalanceSystem& sys, const BalanceFailure& f) {
  const PredictInput& in = *sys.in;
  const Closure& cl = *sys.cl;
  const std::size_t n = sys.n;
  if (!(f.lambda_reached >= 0 && f.x_reached.size() == n + 2)) return "";
  const double dyb = in.ly / static_cast<double>(n);
  std::string bins;
  double phi_edge = 0, J_edge = 0;
  std::size_t n_edge = 0;
  for (std::size_t l = 0; l < n; ++l) {
    const double ph =
        cl.phi_min() + (cl.phi_max() - cl.phi_min()) / (1 + std::exp(-f.x_reached[l]));
    if (ph < cl.phi_max() - 2e-3 * (cl.phi_max() - cl.phi_min())) continue;
    double Jl, ml, tl;
    cl.eval(ph, Jl, ml, tl);
    if (n_edge++ < 6)
      bins += std::string(bins.empty() ? "" : ", ") +
              format_number((static_cast<double>(l) + 0.5) * dyb);
    phi_edge = std::max(phi_edge, ph);
    J_edge = Jl;
  }
  if (n_edge == 0) return "";
  return "; the continuation in the stress-gradient term stopped at lambda = " +
         format_number(f.lambda_reached) + " with the bins at y = " + bins +
         (n_edge > 6 ? ", ..." : "") +
         " at the dense end of the closure's range (phi = " + format_number(phi_edge) +
         ", J = " + format_number(J_edge) + ")" +
         (J_edge < 1e-12
              ? std::string(": J and mu vanish there already, and the balance needs a "
                            "smaller stress jump across the stagnation planes than the "
                            "closure's mu beside them allows (the continuation cannot pass "
                            "it); allowed are a weaker stress gradient (a "
                            "smaller kappa or phi_bar) or coarser bins")
              : std::string(": the balance needs a smaller J there than the closure "
                            "gives; allowed are flows whose slowest bins need J above "
                            "that (a smaller phi_bar or a weaker stress gradient)"));
}

std::string rising_J_note(const PredictInput& in, const Closure& cl) {
  // A closure whose J has its smallest value below the jamming point and rises beyond it
  // cannot give the stagnation bins a smaller J (the smallest root of the F1b closure when
  // F2's slopes straddle its coefficient). With F3's jamming point at F1b's the rise comes
  // before a plunge at the very end: the peak, not the end of the range, is what the
  // stagnation bins cannot pass.
  // the largest rise J(phi_2)/J(phi_1), phi_bar <= phi_1 < phi_2 (running minimum)
  double run = std::numeric_limits<double>::infinity(), ph_run = in.phi_bar;
  double Jm = std::numeric_limits<double>::infinity(), phm = in.phi_bar;
  double Jpk = 0, phpk = in.phi_bar;
  for (int k = 0; k <= 400; ++k) {
    const double ph = in.phi_bar + (cl.phi_max() - in.phi_bar) * k / 400.0;
    double Jk, mk, tk;
    if (!cl.eval(ph, Jk, mk, tk)) continue;
    if (Jk < run) run = Jk, ph_run = ph;
    if (!(Jpk > 0) || Jk / run > Jpk / Jm) Jm = run, phm = ph_run, Jpk = Jk, phpk = ph;
  }
  if (!(std::isfinite(Jm) && phm < cl.phi_max() - 0.005 && Jpk > 2 * Jm)) return "";
  return "; above phi_bar the closure's J has a minimum, " + format_number(Jm) +
         ", at phi = " + format_number(phm) + " and rises beyond it to " + format_number(Jpk) +
         " at phi = " + format_number(phpk) + " (its range ends at " + format_number(cl.phi_max()) +
         "): no state it allows gives the bins next to the stagnation planes a smaller J, "
         "and this flow needs one (allowed: flows whose slowest bins need J above " +
         format_number(Jm) + ": a smaller phi_bar or kappa; or other --weights)" + cl.rise_note();
}

}  // namespace

std::string not_converged_message(const BalanceSystem& sys, const BalanceFailure& f) {
  const Closure& cl = *sys.cl;
  const JRange jr = closure_J_range(cl);
  const double jlo = jr.lo, jhi = jr.hi;
  std::string why = local_balance_note(sys, jr);
  why += stalled_continuation_note(sys, f);
  why += rising_J_note(*sys.in, cl);
  return "predict: the momentum balance did not converge (" +
         std::string(f.status == GSL_CONTINUE ? "iteration limit" : gsl_strerror(f.status)) +
         " after " + std::to_string(f.iterations) + " iterations and " +
         std::to_string(f.continuation_steps) +
         " continuation steps, max |residual| = " + format_number(f.max_residual) +
         "); the closure gives J in [" + format_number(jlo) + ", " + format_number(jhi) +
         "] for phi in [" + format_number(cl.phi_min()) + ", " + format_number(cl.phi_max()) +
         ") (the stagnation planes of U need J -> 0, so min J must be small); try "
         "another --closure, or check phi_bar and that U is periodic on the bins" +
         why + cl.fold_note();
}

}  // namespace densus::analysis
