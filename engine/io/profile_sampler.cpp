#include "io/profile_sampler.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "core/scene.hpp"
#include "io/full_step_state.hpp"

namespace densus {

std::size_t profile_bins(double bin_width, double ly) {
  require(std::isfinite(bin_width) && bin_width > 0 && bin_width <= ly, "profile_bin_width",
          bin_width, "in (0, Ly] with Ly = " + std::to_string(ly));
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(ly / bin_width)));
}

ProfileSampler::ProfileSampler(std::shared_ptr<H5MDWriter> writer) : writer_(std::move(writer)) {
  if (!writer_) throw InputError("ProfileSampler: the writer must not be None");
  if (writer_->options().profile.every < 1)
    throw InputError("ProfileSampler: the writer was made without in-run sums (profile_every = 0)");
}

bool ProfileSampler::due(Index step) const {
  const auto& o = writer_->options();
  return step % o.profile.every == 0 || step == o.last_step;
}

bool ProfileSampler::wants_particle_stress(const Scene& scene) const { return due(scene.step()); }

std::shared_ptr<Trigger> ProfileSampler::trigger() const {
  const auto& o = writer_->options();
  std::vector<std::shared_ptr<Trigger>> any{std::make_shared<PeriodicTrigger>(o.profile.every)};
  if (o.last_step >= 0) any.push_back(std::make_shared<OnTrigger>(o.last_step));
  return std::make_shared<OrTrigger>(std::move(any));
}

void ProfileSampler::apply(Scene& scene) {
  if (!due(scene.step())) return;
  sample(scene, writer_->options().profile, writer_->profile_nbins(), sample_);
  writer_->append_profile_sums(scene.step(), scene.time(), sample_);
}

namespace {

// Mat3 as the writer stores it (its nine doubles in memory order).
void push_tensor(const Mat3& s, std::vector<double>& out) {
  out.insert(out.end(), s.data(), s.data() + 9);
}

// Each rod's union volume from its members' body-frame offsets (no periodic images, which
// the Lees-Edwards boundary would shift) and its member count.
void rod_volumes(const Scene& scene, std::vector<double>& volume,
                 std::vector<std::size_t>& members) {
  const RigidBodies& B = scene.bodies;
  volume.clear();
  members.clear();
  std::vector<double> r;
  for (Index b = 0; b < B.size(); ++b) {
    r.clear();
    for (Index k = 0; k < B.count[b]; ++k)
      r.push_back(scene.particles.radius[static_cast<std::size_t>(B.first[b] + k)]);
    const auto o = static_cast<std::size_t>(B.first_offset[b]);
    volume.push_back(profile::rod_union_volume(r, [&](std::size_t x, std::size_t z) {
      return (B.offset[o + z] - B.offset[o + x]).norm();
    }));
    members.push_back(r.size());
  }
}

void push_particle(profile::ParticleData& d, double y, const Vec3& u, const Mat3& s, double vol) {
  d.y.push_back(y);
  d.ux.push_back(u[0]);
  d.uy.push_back(u[1]);
  d.uz.push_back(u[2]);
  push_tensor(s, d.stress);
  d.volume.push_back(vol);
}

}  // namespace

void ProfileSampler::sample(const Scene& scene, const ProfileSumsOptions& options,
                            std::size_t nbins, ProfileSample& out) {
  const Particles& p = scene.particles;
  const RigidBodies& B = scene.bodies;
  FullStepState fs;
  fs.compute(scene);
  // in id order, as the snapshots are written (the sums then add in the same order)
  const std::size_t n = p.x.size(), nb = static_cast<std::size_t>(B.size());
  std::vector<Index> where;
  if (!p.in_id_order()) where = p.index_of_id();
  auto at = [&](std::size_t k) { return where.empty() ? k : static_cast<std::size_t>(where[k]); };
  const Vec3& e = scene.box.edges();
  const profile::SlabGeometry g{e[0], e[1], e[2], nbins};
  if (body_volume_.size() != nb) rod_volumes(scene, body_volume_, members_);
  const std::vector<double>& body_volume = body_volume_;
  profile::ParticleData sp;
  std::vector<Mat3> stress(n);
  for (std::size_t i = 0; i < n; ++i) stress[i] = p.stress_contact[i] + p.stress_lubrication[i];
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = at(k);
    if (p.has_walls() && p.wall[i] != 0) continue;  // the profiles are the suspension's
    const double r = p.radius[i];
    const auto b = static_cast<std::size_t>(p.body[i]);
    const double vol = p.body[i] < 0 ? 4.0 / 3.0 * std::numbers::pi * r * r * r
                                     : body_volume[b] / static_cast<double>(members_[b]);
    push_particle(sp, p.x[i][1], fs.v[i], stress[i], vol);
    sp.sphere_r.push_back(r);
  }
  sp.sphere_y = sp.y;
  sp.sphere_volume = sp.volume;
  profile::frame_sums(sp, g, options.delta, out.spheres);
  if (nb) {
    profile::ParticleData bp;
    for (std::size_t b = 0; b < nb; ++b) {
      Mat3 s = Mat3::Zero();
      for (Index k = 0; k < B.count[b]; ++k) s += stress[static_cast<std::size_t>(B.first[b] + k)];
      push_particle(bp, B.x[b][1], fs.body_v[b], s, body_volume[b]);
    }
    bp.sphere_y = sp.sphere_y;
    bp.sphere_r = sp.sphere_r;
    bp.sphere_volume = sp.sphere_volume;
    profile::frame_sums(bp, g, options.delta, out.bodies);
  }
  out.migration_amplitude = profile::migration_amplitude(sp.sphere_y, sp.sphere_r, e[1]);
  out.box_height = e[1];
}

}  // namespace densus
