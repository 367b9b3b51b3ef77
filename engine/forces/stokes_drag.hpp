// One-body Stokes drag and torque relative to the streaming flow (SPEC §3.1).
#pragma once

#include "core/types.hpp"

namespace densus {

struct DragForce {
  Vec3 f, t;
};

// F = 6 pi eta a (U - u), T = 8 pi eta a^3 (Omega - w).
inline DragForce stokes_drag(double eta, double a, const Vec3& U, const Vec3& Omega, const Vec3& u,
                             const Vec3& w) {
  return {6 * pi * eta * a * (U - u), 8 * pi * eta * a * a * a * (Omega - w)};
}

}  // namespace densus
