#include "core/particles.hpp"

#include <algorithm>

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
  wall.push_back(0);
  id.push_back(size() - 1);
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
  wall.reserve(un);
  id.reserve(un);
  stress_contact.reserve(un);
  stress_lubrication.reserve(un);
}

namespace {
// Copied back rather than swapped: the arrays keep their buffers, so numpy views taken from
// Python before a sort stay valid (and see the new order).
template <class T>
void gather(std::vector<T>& v, const std::vector<Index>& order, std::vector<T>& scratch) {
  scratch.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = v[static_cast<std::size_t>(order[k])];
  std::copy(scratch.begin(), scratch.end(), v.begin());
}
}  // namespace

void Particles::permute(const std::vector<Index>& order) {
  const auto n = static_cast<std::size_t>(size());
  if (order.size() != n)
    throw InputError("particle order has " + std::to_string(order.size()) +
                     " entries, the scene has " + std::to_string(n) + " particles");
  std::vector<char> seen(n, 0);
  for (const Index k : order) {
    if (k < 0 || static_cast<std::size_t>(k) >= n || seen[static_cast<std::size_t>(k)])
      throw InputError("particle order is not a permutation of 0.." + std::to_string(n - 1));
    seen[static_cast<std::size_t>(k)] = 1;
  }
  std::vector<Vec3> s3;
  for (auto* vec : {&x, &v, &w, &f, &t}) gather(*vec, order, s3);
  std::vector<Vec3i> si;
  gather(image, order, si);
  std::vector<double> sd;
  for (auto* vec : {&radius, &mass, &inertia, &inv_mass, &inv_inertia}) gather(*vec, order, sd);
  std::vector<int> ss;
  gather(species, order, ss);
  std::vector<std::int32_t> sb;
  gather(body, order, sb);
  gather(wall, order, sb);
  std::vector<Mat3> sm;
  gather(stress_contact, order, sm);
  gather(stress_lubrication, order, sm);
  std::vector<Index> sx;
  gather(id, order, sx);
}

void Particles::make_wall(Index i, int wall_id, const Vec3& velocity) {
  if (i < 0 || i >= size())
    throw InputError("wall particle index " + std::to_string(i) + " is out of range 0.." +
                     std::to_string(size() - 1));
  require(wall_id == 1 || wall_id == 2, "wall id", wall_id, "1 (bottom) or 2 (top)");
  if (body[i] >= 0)
    throw InputError("particle " + std::to_string(id[i]) +
                     " is a member of a rigid body and cannot be a wall particle");
  for (int d = 0; d < 3; ++d) require_finite("wall velocity", velocity[d]);
  require(velocity.y() == 0, "wall velocity u_y", velocity.y(),
          "0 (walls slide in their own plane, x and z)");
  if (wall[i] == 0) ++wall_count_;
  wall[i] = wall_id;
  v[i] = velocity;
  w[i].setZero();
  // Infinite mass and inertia: no force or torque changes the prescribed motion, and the
  // squeeze solve (backward Euler over the pair) sees the exact limit of a heavy partner.
  inv_mass[i] = 0;
  inv_inertia[i] = 0;
}

bool Particles::in_id_order() const {
  for (std::size_t k = 0; k < id.size(); ++k)
    if (id[k] != static_cast<Index>(k)) return false;
  return true;
}

std::vector<Index> Particles::index_of_id() const {
  std::vector<Index> where(id.size());
  for (std::size_t k = 0; k < id.size(); ++k)
    where[static_cast<std::size_t>(id[k])] = static_cast<Index>(k);
  return where;
}

}  // namespace densus
