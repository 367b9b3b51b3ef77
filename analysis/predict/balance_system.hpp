// The discretised momentum balance of predict.hpp and the pieces its solvers share: residuals,
// one Powell run, the exact local balance, the checks on the input. Internal to predict/.
#pragma once

#include <cstddef>
#include <vector>

#include "predict/closure.hpp"
#include "predict/predict.hpp"

namespace densus::analysis {

struct BalanceSystem {
  const PredictInput* in;
  const Closure* cl;
  std::vector<double> sign, U_face;
  std::size_t n;
  double lambda = 1;                // continuation factor on the stress-gradient term
  std::vector<double> kernel = {};  // nonlocal Theta_s (nonlocal.hpp); empty: the local closure
};

// All bins' states from x: the closure's at each bin's phi, made nonlocal where sys.kernel is
// set; false where the closure has no answer.
bool bin_states(const BalanceSystem& s, const double* x, std::vector<double>& phi,
                std::vector<double>& J, std::vector<double>& mu, std::vector<double>& th);

// A bin's state from its solver coordinate z: phi = phi_min + (phi_max - phi_min)/(1 + e^-z);
// false where the closure has no answer.
bool state_of(const BalanceSystem& s, double z, double& phi, double& J, double& mu, double& th);
// Face values of U (between bins l and l+1): given, or the mean of the neighbouring centres.
std::vector<double> faces_of(const PredictInput& in);
// sgn(gammadot_inf) per bin: given, or from centred differences of U.
std::vector<double> signs_of(const PredictInput& in);
// Evaluates the residuals for x = (z_0..z_{n-1}, ln P, c + 1); false if the closure fails.
bool residuals(const BalanceSystem& s, const double* x, double* R,
               std::vector<double>* phi_out = nullptr);
// The start of both solvers at uniform phi (closure J0 there): ln P and c + 1 matched to the
// amplitude umax of U against the uniform-phi velocity.
void uniform_start(const BalanceSystem& sys, double J0, double umax, double& lnP, double& c1);

// One run of Powell's hybrid method from x (updated in place), restarted where it stalls;
// returns the GSL status (GSL_CONTINUE: iteration limit).
int solve_stage(const BalanceSystem& sys, std::vector<double>& x, const PredictInput& in,
                std::size_t& it, std::size_t& restarts);
// phi at which the closure's J equals Jt, by `steps` bisections on [a, b] (J taken to fall
// with phi there).
double phi_of_J(const Closure& cl, double Jt, double a, double b, int steps = 80);
// The local balance (lambda = 0) solved exactly into x; false where no such state exists in
// the closure's range.
bool local_balance(const BalanceSystem& sys, const PredictInput& in, std::vector<double>& x);
// What both solvers need: enough bins and a mean phi inside the closure's range.
void require_solvable(const PredictInput& in, const Closure& cl);

}  // namespace densus::analysis
