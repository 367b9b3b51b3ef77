#include "core/block_average.hpp"

#include <cmath>

#include "core/error.hpp"

namespace densus::analysis {

BlockingAccumulator::BlockingAccumulator(std::size_t m) : m_(m) {
  if (m == 0) throw InputError("BlockingAccumulator needs at least one quantity");
}

void BlockingAccumulator::push(const double* x) { push_level(0, x); }

void BlockingAccumulator::push_level(std::size_t k, const double* x) {
  if (levels_.size() <= k) {
    Level l;
    l.sum.assign(m_, 0.0);
    l.cross.assign(m_ * m_, 0.0);
    l.pending.assign(m_, 0.0);
    levels_.push_back(std::move(l));
  }
  Level& l = levels_[k];
  ++l.n;
  for (std::size_t i = 0; i < m_; ++i) {
    l.sum[i] += x[i];
    for (std::size_t j = 0; j < m_; ++j) l.cross[i * m_ + j] += x[i] * x[j];
  }
  if (!l.has_pending) {
    l.pending.assign(x, x + m_);
    l.has_pending = true;
    return;
  }
  std::vector<double> avg(m_);
  for (std::size_t i = 0; i < m_; ++i) avg[i] = 0.5 * (l.pending[i] + x[i]);
  l.has_pending = false;
  push_level(k + 1, avg.data());
}

double BlockingAccumulator::mean(std::size_t i) const {
  if (count() == 0) throw InputError("BlockingAccumulator: mean requested before any sample");
  return levels_[0].sum.at(i) / static_cast<double>(levels_[0].n);
}

std::vector<double> BlockingAccumulator::means() const {
  std::vector<double> out(m_);
  for (std::size_t i = 0; i < m_; ++i) out[i] = mean(i);
  return out;
}

std::vector<double> BlockingAccumulator::level_errors(const std::vector<double>& g) const {
  if (g.size() != m_) throw InputError("BlockingAccumulator: gradient of wrong length");
  std::vector<double> out;
  for (const Level& l : levels_) {
    if (l.n < 2) break;
    const double n = static_cast<double>(l.n);
    double var = 0;  // g^T C g with C the (biased) covariance of the block means
    for (std::size_t i = 0; i < m_; ++i) {
      if (g[i] == 0) continue;
      for (std::size_t j = 0; j < m_; ++j) {
        if (g[j] == 0) continue;
        const double c = l.cross[i * m_ + j] / n - (l.sum[i] / n) * (l.sum[j] / n);
        var += g[i] * g[j] * c;
      }
    }
    out.push_back(std::sqrt(std::max(var, 0.0) / (n - 1)));
  }
  return out;
}

BlockError BlockingAccumulator::error(const std::vector<double>& g) const {
  const auto e = level_errors(g);
  BlockError r;
  if (e.empty()) return r;  // one sample: no error estimate (0)
  // Use levels with at least 8 blocks; the plateau is the first level whose error agrees with
  // the next one within the next one's uncertainty. Without a plateau, the largest error among
  // the usable levels is reported (conservative) and plateau = false.
  std::size_t usable = 0;
  while (usable < e.size() && levels_[usable].n >= 8) ++usable;
  if (usable == 0) usable = 1;
  auto uncertainty = [&](std::size_t k) {
    return e[k] / std::sqrt(2.0 * (static_cast<double>(levels_[k].n) - 1));
  };
  for (std::size_t k = 0; k + 1 < usable; ++k) {
    if (e[k] == 0 || std::abs(e[k + 1] - e[k]) <= uncertainty(k + 1)) {
      // plateau reached: take the larger of the two neighbouring levels
      const std::size_t kk = e[k + 1] > e[k] ? k + 1 : k;
      r.error = e[kk];
      r.error_error = uncertainty(kk);
      r.level = static_cast<int>(kk);
      r.plateau = true;
      return r;
    }
  }
  std::size_t kmax = 0;
  for (std::size_t k = 0; k < usable; ++k)
    if (e[k] > e[kmax]) kmax = k;
  r.error = e[kmax];
  r.error_error = uncertainty(kmax);
  r.level = static_cast<int>(kmax);
  r.plateau = usable == 1 && e.size() == 1;
  return r;
}

BlockError BlockingAccumulator::error(std::size_t i) const {
  std::vector<double> g(m_, 0.0);
  g.at(i) = 1.0;
  return error(g);
}

}  // namespace densus::analysis
