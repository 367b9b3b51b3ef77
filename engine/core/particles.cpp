#include "core/particles.hpp"

#include "core/errors.hpp"

namespace densus {

Index Particles::add(const Vec3& position, double a, double rho, int species_id) {
  require_positive("radius", a);
  require_positive("rho", rho);
  for (int d = 0; d < 3; ++d) require_finite("position", position[d]);
  const double m = rho * 4.0 / 3.0 * pi * a * a * a;
  const double moment = 0.4 * m * a * a;
  x.push_back(position);
  v.push_back(Vec3::Zero());
  w.push_back(Vec3::Zero());
  f.push_back(Vec3::Zero());
  t.push_back(Vec3::Zero());
  image.push_back(Vec3i::Zero());
  radius.push_back(a);
  mass.push_back(m);
  inertia.push_back(moment);
  inv_mass.push_back(1.0 / m);
  inv_inertia.push_back(1.0 / moment);
  species.push_back(species_id);
  body.push_back(-1);
  stress_contact.push_back(Mat3::Zero());
  stress_lubrication.push_back(Mat3::Zero());
  return size() - 1;
}

void Particles::reserve(Index n) {
  const auto un = static_cast<std::size_t>(n);
  for (auto* vec : {&x, &v, &w, &f, &t}) vec->reserve(un);
  image.reserve(un);
  for (auto* vec : {&radius, &mass, &inertia, &inv_mass, &inv_inertia}) vec->reserve(un);
  species.reserve(un);
  body.reserve(un);
  stress_contact.reserve(un);
  stress_lubrication.reserve(un);
}

}  // namespace densus
