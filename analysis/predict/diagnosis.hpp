// Why the momentum balance of predict_profiles has no solution, in words for the refusal:
// the closure's range of J, whether the local balance (no stress gradient) can hold mass
// conservation at either end of that range, where the continuation stopped, and whether the
// closure's J rises again above phi_bar.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "predict/balance_system.hpp"

namespace densus::analysis {

// What the solver reached when it gave up.
struct BalanceFailure {
  int status = 0;  // GSL status (GSL_CONTINUE: iteration limit)
  std::size_t iterations = 0, continuation_steps = 0;
  double max_residual = 0;
  double lambda_reached = -1;     // where the last continuation stopped (-1: none did)
  std::vector<double> x_reached;  // the solver's unknowns there
};

// The message of predict_profiles' refusal.
std::string not_converged_message(const BalanceSystem& sys, const BalanceFailure& f);

}  // namespace densus::analysis
