// Errors raised by the analysis library for bad input (options, files, data). HDF5 problems
// surface as densus::h5::Error; both derive from std::runtime_error and carry a message that
// names the offending parameter or object.
#pragma once

#include <stdexcept>
#include <string>

namespace densus::analysis {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws InputError("<name> = <value> is out of range; allowed: <allowed>") unless ok.
void require(bool ok, const std::string& name, double value, const std::string& allowed);

}  // namespace densus::analysis
