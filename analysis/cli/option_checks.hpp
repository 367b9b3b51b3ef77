// Range checks for the numeric options of densus-analyze, as CLI11 validators. They read the
// option's text before it is converted, so that NaN, infinities, out-of-range values and a
// negative number given to an unsigned option are refused by name in one line
// ("--stride: -1 is out of range; allowed: an integer in [1, 1000000]"), instead of being
// wrapped around, accepted silently or failing later in the pipeline.
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdlib>
#include <string>

namespace densus::cli {

// A finite number in the interval from lo to hi (closed ends unless lo_open / hi_open);
// `allowed` describes the range in the message.
inline CLI::Validator number_in(double lo, double hi, bool lo_open, bool hi_open,
                                const std::string& allowed) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        const bool parsed = !text.empty() && end && *end == '\0';
        const bool inside = parsed && std::isfinite(v) && (lo_open ? v > lo : v >= lo) &&
                            (hi_open ? v < hi : v <= hi);
        if (!parsed) return text + " is not a number; allowed: " + allowed;
        return inside ? std::string() : text + " is out of range; allowed: " + allowed;
      },
      allowed);
}

// An integer (no sign unless lo < 0, no fraction, no exponent) in [lo, hi].
inline CLI::Validator integer_in(long long lo, long long hi) {
  const std::string allowed =
      "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        char* end = nullptr;
        const long long v = std::strtoll(text.c_str(), &end, 10);
        const bool parsed = !text.empty() && end && *end == '\0';
        if (!parsed) return text + " is not an integer; allowed: " + allowed;
        return v >= lo && v <= hi ? std::string() : text + " is out of range; allowed: " + allowed;
      },
      allowed);
}

}  // namespace densus::cli
