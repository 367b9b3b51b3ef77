// Input validation: every bad parameter gets an error naming it and its allowed range.
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace densus {

class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Throws InputError("<name> = <value> is invalid: must be <range>") unless ok.
inline void require(bool ok, const std::string& name, double value, const std::string& range) {
  if (ok) return;
  std::ostringstream s;
  s << name << " = " << value << " is invalid: must be " << range;
  throw InputError(s.str());
}

inline void require_finite(const std::string& name, double value) {
  require(std::isfinite(value), name, value, "a finite number");
}

inline void require_positive(const std::string& name, double value) {
  require(std::isfinite(value) && value > 0, name, value, "finite and > 0");
}

inline void require_non_negative(const std::string& name, double value) {
  require(std::isfinite(value) && value >= 0, name, value, "finite and >= 0");
}

}  // namespace densus
