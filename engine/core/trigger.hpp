// When an operation of the scene runs (HOOMD-blue's Trigger): a test of the step number, so
// that writers and monitors run on a schedule the scene keeps, and a schedule that depends on
// the step alone continues exactly in a run resumed from a checkpoint.
#pragma once

#include <algorithm>
#include <memory>
#include <vector>

#include "core/errors.hpp"
#include "core/types.hpp"

namespace densus {

class Trigger {
 public:
  virtual ~Trigger() = default;
  // Whether the operation runs at `step` (the step whose forces have just been computed).
  virtual bool operator()(Index step) const = 0;
};

// Every `period` steps, at the steps with step % period == phase (period 1: every step).
class PeriodicTrigger final : public Trigger {
 public:
  explicit PeriodicTrigger(Index period = 1, Index phase = 0) : period_(period), phase_(phase) {
    require(period >= 1, "trigger period", static_cast<double>(period), ">= 1 step");
    require(phase >= 0 && phase < period, "trigger phase", static_cast<double>(phase),
            "in [0, period)");
  }
  bool operator()(Index step) const override { return step % period_ == phase_; }
  Index period() const { return period_; }
  Index phase() const { return phase_; }

 private:
  Index period_, phase_;
};

// At one step only (HOOMD-blue's On): a run's last step, say.
class OnTrigger final : public Trigger {
 public:
  explicit OnTrigger(Index step) : step_(step) {}
  bool operator()(Index step) const override { return step == step_; }
  Index step() const { return step_; }

 private:
  Index step_;
};

// When any of its triggers fires (HOOMD-blue's Or).
class OrTrigger final : public Trigger {
 public:
  explicit OrTrigger(std::vector<std::shared_ptr<Trigger>> triggers)
      : triggers_(std::move(triggers)) {
    for (const auto& t : triggers_)
      if (!t) throw InputError("OrTrigger: a trigger must not be None");
  }
  bool operator()(Index step) const override {
    return std::any_of(triggers_.begin(), triggers_.end(),
                       [&](const auto& t) { return (*t)(step); });
  }
  const std::vector<std::shared_ptr<Trigger>>& triggers() const { return triggers_; }

 private:
  std::vector<std::shared_ptr<Trigger>> triggers_;
};

}  // namespace densus
