// Streaming Flyvbjerg–Petersen blocking (J. Chem. Phys. 91, 461 (1989)) for a vector of m
// correlated quantities. Each push() is one sample; level k holds means of 2^k consecutive
// samples with their first and second moments (including cross moments), so the memory is
// O(m^2 log T) however long the series, and the standard error of any smooth function of the
// means follows by the delta method with the covariance of each level.
#pragma once

#include <cstddef>
#include <vector>

namespace densus::analysis {

struct BlockError {
  double error = 0;        // standard error of the mean
  double error_error = 0;  // its own uncertainty, error / sqrt(2 (n_k - 1))
  int level = 0;           // blocking level used (block length 2^level samples)
  bool plateau = false;    // true when successive levels agree within their uncertainties
};

class BlockingAccumulator {
 public:
  explicit BlockingAccumulator(std::size_t m);
  void push(const double* x);
  std::size_t count() const { return levels_.empty() ? 0 : levels_[0].n; }
  std::size_t dim() const { return m_; }
  double mean(std::size_t i) const;
  std::vector<double> means() const;
  // Standard error of f(means) where `gradient` = df/dmean_i (delta method).
  BlockError error(const std::vector<double>& gradient) const;
  BlockError error(std::size_t i) const;  // of mean(i) itself
  // Per-level standard errors (for plots and tests), for the given gradient.
  std::vector<double> level_errors(const std::vector<double>& gradient) const;

 private:
  struct Level {
    std::size_t n = 0;
    std::vector<double> sum, cross;  // sum x_i, sum x_i x_j (m*m)
    std::vector<double> pending;
    bool has_pending = false;
  };
  void push_level(std::size_t k, const double* x);
  std::size_t m_;
  std::vector<Level> levels_;
};

}  // namespace densus::analysis
