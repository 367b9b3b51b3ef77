// Orthorhombic periodic box [0, Lx) x [0, Ly) x [0, Lz) with optional Lees-Edwards sliding
// images in y (simple shear in the x-y plane, gradient along y).
//
// Convention (SPEC §2): separations are r_ij = r_j - r_i. The periodic image of the box that
// lies above it (y + Ly) is displaced by +offset in x and moves with +le_velocity in x,
// where le_velocity = gammadot * Ly. Positions are stored wrapped; crossing the y boundary
// shifts x by the offset and the x velocity by le_velocity, so velocities stay lab-frame.
#pragma once

#include <cmath>

#include "core/errors.hpp"
#include "core/types.hpp"

namespace densus {

class Box {
 public:
  Box() = default;
  Box(double lx, double ly, double lz) : L_(lx, ly, lz) {
    require_positive("box Lx", lx);
    require_positive("box Ly", ly);
    require_positive("box Lz", lz);
  }

  const Vec3& edges() const { return L_; }
  double volume() const { return L_.prod(); }
  // Changes Ly only (Scene::set_box_height moves the particles with it): pressure control.
  void set_height(double ly) {
    require_positive("box Ly", ly);
    L_.y() = ly;
  }

  // Lees-Edwards state. The offset is kept in [0, Lx); unwrapped_offset() keeps growing and
  // is what the neighbour list compares to decide on a rebuild.
  double le_offset() const { return offset_; }
  double le_velocity() const { return le_velocity_; }
  double unwrapped_offset() const { return unwrapped_offset_; }
  void set_le_velocity(double v) { le_velocity_ = v; }
  void set_le_offset(double unwrapped) {
    unwrapped_offset_ = unwrapped;
    offset_ = unwrapped - L_.x() * std::floor(unwrapped / L_.x());
  }
  void advance(double dt) { set_le_offset(unwrapped_offset_ + le_velocity_ * dt); }

  // Minimum image of d = r_j - r_i in place; returns the number of y periods subtracted
  // (the image of j used lies ky boxes below), which the caller needs for the velocity.
  int minimum_image(Vec3& d) const {
    const int ky = static_cast<int>(std::nearbyint(d.y() / L_.y()));
    d.y() -= ky * L_.y();
    d.x() -= ky * offset_;
    d.x() -= L_.x() * std::nearbyint(d.x() / L_.x());
    d.z() -= L_.z() * std::nearbyint(d.z() / L_.z());
    return ky;
  }
  // Velocity of j's image relative to i: subtract ky * le_velocity in x.
  void image_velocity(Vec3& dv, int ky) const { dv.x() -= ky * le_velocity_; }

  // Wraps r into the box, updating the image counter and the lab-frame velocity.
  void wrap(Vec3& r, Vec3& v, Vec3i& image) const {
    if (r.y() >= L_.y() || r.y() < 0) {
      const int ky = static_cast<int>(std::floor(r.y() / L_.y()));
      r.y() -= ky * L_.y();
      r.x() -= ky * offset_;
      v.x() -= ky * le_velocity_;
      image.y() += ky;
    }
    for (int d : {0, 2}) {
      if (r[d] >= L_[d] || r[d] < 0) {
        const int k = static_cast<int>(std::floor(r[d] / L_[d]));
        r[d] -= k * L_[d];
        image[d] += k;
      }
    }
    // Rounding can leave r exactly at L; fold it back.
    for (int d = 0; d < 3; ++d)
      if (r[d] >= L_[d]) r[d] = 0.0;
  }

 private:
  Vec3 L_{1, 1, 1};
  double offset_ = 0, unwrapped_offset_ = 0, le_velocity_ = 0;
};

}  // namespace densus
