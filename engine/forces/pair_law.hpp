// The interface of a pair law: what the generic pair loop (forces/pair_loop.hpp) needs to
// know of a law to apply it, all of it known at compile time but the law's parameters.
//
// A pair law is a small value type (its parameters as members) with
//   static constexpr PairRange kRange;    // touching: acts on overlapping pairs (h < 0) only;
//                                         // gap: on pairs with h < reach() a', a' = min radius
//   double reach() const;                 // gap laws: the reach in units of a' (> 0); it sets
//                                         // the neighbour list's range (max over the laws)
//   static constexpr StressPart kStress;  // which virial / per-particle stress it adds to
//   static constexpr bool kHistory;       // keeps the list's per-pair Vec3 (at most one law)
//   static constexpr bool kContact;       // a pair it acts on counts as a contact (Z)
//   bool needs_velocity() const;          // reads g.vn / g.vt (else they are left unset)
//   bool torques() const;                 // may add torques (else torque_i/j are not read)
//   bool force(const PairGeometry& g, const PairSite& s, PairForce& out) const;
//   bool force(const PairGeometry& g, const PairSite& s, Vec3& history, PairForce& out) const;
//                                         // (the second form for kHistory laws): the kernel,
//                                         // called for the pairs within the law's range; adds
//                                         // to out and returns whether it did (false: the
//                                         // pair's force is not summed). Mark it
//                                         // DENSUS_PAIR_KERNEL: GCC does not inline a kernel
//                                         // of the lubrication's size by itself, and the call
//                                         // costs ~8 % of the explicit step.
// and optionally
//   void forget(std::int64_t slot, const PairStep& step) const;
//                                         // the pair (list slot) is beyond the law's range
//                                         // (the loop zeroes a kHistory law's history)
//   bool lists_squeeze_pairs() const;     // the lubrication law's integrator coupling: when
//   SqueezePair squeeze_pair(g, s) const; // true (split mode) the loop lists squeeze_pair()
//                                         // of each pair in range for LubricationSplitting
//   bool applies_force() const;           // false: the kernel is not called (default true;
//                                         // the split squeeze without the log term)
//   void add_time_step_limits(const std::vector<double>& radii, double rho,
//                             TimeStepLimits& lim) const;  // radii: the distinct radii present
// and, for the fused, vectorised loop (forces/pair_batch.hpp), optionally
//   template <class F> bool with_lane(F&& f) const;
//                                         // calls f(lane) with the law's branch-free kernel
//                                         // for its parameters (a value type, see PairLane
//                                         // below) and returns true, or returns false when
//                                         // the fused loop must not apply the law as it is
//                                         // set (PairForces then takes the generic loop).
//                                         // Without it the fused loop calls force() above in
//                                         // each lane (ScalarLane, forces/pair_batch_loop.hpp),
//                                         // unless the law has an integrator coupling
//                                         // (lists_squeeze_pairs, applies_force false below):
//                                         // that takes the generic loop.
// The PairLaw concept below checks the required part.
#pragma once

#include <concepts>
#include <cstdint>
#include <vector>

#include "core/types.hpp"
#include "forces/pair_geometry.hpp"
#include "forces/squeeze_pair.hpp"

// Forces the kernel into the loop (see force above).
#if defined(__GNUC__)
#define DENSUS_PAIR_KERNEL [[gnu::always_inline]] inline
#else
#define DENSUS_PAIR_KERNEL inline
#endif

namespace densus {

class Flow;

enum class PairRange { touching, gap };
enum class StressPart { contact, lubrication };

// What is the same for all pairs of one application of the loop.
struct PairStep {
  double dt = 0;  // time step
  const Flow* flow = nullptr;
  double le_velocity = 0;            // Lees-Edwards velocity of the image above the box
  double* impulse = nullptr;         // the list's per-pair squeeze impulses (this step's and
  double* impulse_before = nullptr;  // the one before): LubricationSplitting's warm start
};

// One pair in range as the loop sees it, besides its geometry.
struct PairSite {
  std::int32_t i, j;  // particles, i < j
  std::int64_t slot;  // the pair's index in the neighbour list
  const Vec3& d;      // r_j - r_i (minimum image)
  double ky;          // Lees-Edwards y periods subtracted from d
  const Vec3& xi;     // position of i
  const PairStep& step;
};

template <class L>
concept PairLaw = requires(const L& law) {
  { L::kRange } -> std::convertible_to<PairRange>;
  { L::kStress } -> std::convertible_to<StressPart>;
  { L::kHistory } -> std::convertible_to<bool>;
  { L::kContact } -> std::convertible_to<bool>;
  { law.needs_velocity() } -> std::convertible_to<bool>;
  { law.torques() } -> std::convertible_to<bool>;
}
&& (L::kRange == PairRange::touching || requires(const L& law) {
  { law.reach() } -> std::convertible_to<double>;
}) && (L::kHistory ? requires(const L& law, const PairGeometry& g, const PairSite& s, Vec3& h,
                               PairForce& out) {
  { law.force(g, s, h, out) } -> std::convertible_to<bool>;
} : requires(const L& law, const PairGeometry& g, const PairSite& s, PairForce& out) {
  { law.force(g, s, out) } -> std::convertible_to<bool>;
});

// One pair in one lane of the fused loop (forces/pair_batch_loop.hpp): its geometry as plain
// doubles, computed once for all laws.
struct PairLane {
  double nx, ny, nz;         // unit vector from i to j
  double r, h;               // centre distance, surface gap
  double ai, aj, a_min;      // radii, a' = min(a_i, a_j)
  double sum, prod;          // a_i + a_j, a_i a_j
  double vn, vtx, vty, vtz;  // relative surface velocity (PairGeometry::vn, vt)
  double ky;                 // Lees-Edwards y periods subtracted from r_j - r_i
};

// What is the same for all pairs of one application of the fused loop.
struct LaneStep {
  double dt, le_velocity;
};

// What a lane kernel gives for one pair: the force on i (j gets minus it); its part that acts
// at the contact point, g (torques a_i n x g on i and a_j n x g on j: the loop sums g over the
// laws and takes one cross product); for a law that lists squeeze pairs, the SqueezePair's
// resistance and shift.
struct LaneForce {
  double fx, fy, fz;
  double gx, gy, gz;
  double zeta, shift;
};

// A lane kernel: a small value type (the law's parameters as doubles) with
//   static constexpr bool kForce;    // gives a force (else only the squeeze coupling)
//   static constexpr bool kSqueeze;  // lists the pairs in range as SqueezePairs
//   double operator()(const PairLane& g, const LaneStep& st, bool in, LaneForce& out) const;
//   double operator()(const PairLane&, const LaneStep&, bool in, double& sx, double& sy,
//                     double& sz, LaneForce& out) const;  // kHistory laws: the history in
//                                                          // and out (zeroed when !in)
// called for every pair of a chunk (in: the pair is within the law's range) with no branch:
// what is out of range must come out as zero by selects. Returns 1 where the law acted on the
// pair (counted as a contact for kContact laws), else 0.

// Mass of a sphere of radius a and density rho (the time-step limits of the laws).
inline double sphere_mass(double rho, double a) { return rho * 4.0 / 3.0 * pi * a * a * a; }

// The reach of a law in units of a' (0 for touching laws).
template <PairLaw L>
double law_reach(const L& law) {
  if constexpr (L::kRange == PairRange::gap)
    return law.reach();
  else
    return 0.0;
}

}  // namespace densus
