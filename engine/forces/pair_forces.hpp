// The pair-force engine of the Python scenes: the built-in laws registered in one line,
//   using BuiltInPairLaws = PairLawEngine<LubricationLaw, HookeanContactLaw>;
// (forces/pair_law_engine.hpp: both pair loops, the scene's per-pair state, the split squeeze
// asked for by the scene's integrator). PairForces adds only the laws' parameters, as the
// scenes and the bindings give them. The order of the list is the order in which the laws'
// forces are summed. A new law for the scenes is a kernel type (forces/pair_law.hpp) and one
// more entry in that list, fast path included; the fused loop for the list is instantiated in
// forces/pair_batch.cpp. Details: docs/pair_laws.md; an example: tests/engine/test_pair_laws.cpp.
#pragma once

#include <optional>

#include "forces/hookean_contact.hpp"
#include "forces/lubrication.hpp"
#include "forces/pair_law_engine.hpp"

namespace densus {

using BuiltInPairLaws = PairLawEngine<LubricationLaw, HookeanContactLaw>;
// Compiled once, in forces/pair_forces.cpp (with the generic loop's inlining options) and the
// fused loop in forces/pair_batch.cpp (with its vector logarithm).
extern template class PairLawEngine<LubricationLaw, HookeanContactLaw>;

class PairForces final : public BuiltInPairLaws {
 public:
  PairForces(std::optional<LubricationParams> lubrication, std::optional<ContactParams> contact,
             double skin = 0.3);
  std::string name() const override { return "PairForces"; }

  const std::optional<LubricationParams>& lubrication() const { return lub_; }
  const std::optional<ContactParams>& contact() const { return contact_; }
  // The built-in laws as the loops apply them (disengaged when their parameters are unset).
  const std::optional<LubricationLaw>& lubrication_law() const { return law<LubricationLaw>(); }
  const std::optional<HookeanContactLaw>& contact_law() const { return law<HookeanContactLaw>(); }

 private:
  std::optional<LubricationParams> lub_;
  std::optional<ContactParams> contact_;
};

}  // namespace densus
