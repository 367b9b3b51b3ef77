#include "forces/pair_forces.hpp"

namespace densus {

template class PairLawEngine<LubricationLaw, HookeanContactLaw>;

namespace {
std::optional<LubricationLaw> lubrication_of(std::optional<LubricationParams> p) {
  if (!p) return std::nullopt;
  p->validate();
  return LubricationLaw{*p};
}
std::optional<HookeanContactLaw> contact_of(std::optional<ContactParams> p) {
  if (!p) return std::nullopt;
  p->validate();
  return HookeanContactLaw{*p};
}
}  // namespace

PairForces::PairForces(std::optional<LubricationParams> lubrication,
                       std::optional<ContactParams> contact, double skin)
    : BuiltInPairLaws(lubrication_of(lubrication), contact_of(contact), skin),
      lub_(lubrication),
      contact_(contact) {}

}  // namespace densus
