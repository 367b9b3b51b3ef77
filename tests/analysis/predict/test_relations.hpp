// Master curves of the spheres' form with magnitudes like the paper's (J ~ 1e-3 at phi =
// 0.58), shared by the predict tests. F2's slopes lie below q = 0.6 so that J -> 0 at jamming
// on every branch of the F1b closure (with the paper's alpha_1,2 > q only its lowest does).
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "laws/fit_laws.hpp"

namespace densus::analysis::test {

inline LawFit law(const std::string& name, std::vector<double> v, std::vector<std::string> fn,
                  std::vector<double> fixed) {
  LawFit l;
  l.name = name;
  l.value = std::move(v);
  l.error.assign(l.value.size(), 0.0);
  l.fixed_names = std::move(fn);
  l.fixed = std::move(fixed);
  return l;
}

inline std::vector<LawFit> relations_for_test() {
  return {law("F1a_IH", {std::log(0.05), 2.0, 0.645}, {}, {}),
          law("F1b", {std::log(0.5), std::log(100.0), 0.64}, {"e", "s"}, {2.0, 1.0}),
          law("F2", {-2.63, 0.55, 0.5, 0.45}, {"p", "q", "J_hi", "J_lo"}, {1.4, 0.6, 1e-2, 5e-4}),
          law("F3", {std::log(5.0), std::log(100.0), 0.64}, {"r", "k"}, {1.1, 3.0})};
}

}  // namespace densus::analysis::test
