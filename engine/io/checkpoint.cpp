#include "io/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "core/errors.hpp"
#include "core/scene.hpp"
#include "core/version.hpp"
#include "forces/pair_forces.hpp"
#include "h5/h5.hpp"
#include "io/kill_point.hpp"

namespace densus {

namespace {
// Data and directory entry on stable storage before and after the rename, so that a crash
// of the node (not only of the process) leaves the old or the new checkpoint, never a
// renamed but empty one.
void sync_path(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) return;  // best effort: some file systems refuse to open directories
  ::fsync(fd);
  ::close(fd);
}

// The checkpoint being replaced stays as <name>.prev.h5 (GROMACS keeps state_prev.cpt): if
// the newest is ever damaged on disk, --resume falls back to it. A hard link and a rename,
// so at every moment both names hold a whole checkpoint (or prev does not exist yet).
void keep_previous(const std::string& filename) {
  std::error_code ec;
  if (!std::filesystem::exists(filename, ec)) return;
  const std::string prev = previous_checkpoint_name(filename);
  const std::string link = prev + ".tmp";
  std::filesystem::remove(link, ec);
  std::filesystem::create_hard_link(filename, link, ec);
  if (!ec) std::filesystem::rename(link, prev, ec);
  if (ec) std::filesystem::remove(link, ec);  // no hard links here: keep only the newest
}
}  // namespace

std::string previous_checkpoint_name(const std::string& filename) {
  const std::string ext = ".h5";
  if (filename.size() > ext.size() &&
      filename.compare(filename.size() - ext.size(), ext.size(), ext) == 0)
    return filename.substr(0, filename.size() - ext.size()) + ".prev.h5";
  return filename + ".prev";
}

namespace {
Checkpoint capture(const Scene& scene, bool with_pairs) {
  Checkpoint c;
  const Particles& p = scene.particles;
  c.step = scene.step();
  c.time = scene.time();
  c.dt = scene.dt();
  c.le_offset_unwrapped = scene.box.unwrapped_offset();
  c.box_height = scene.box.edges().y();
  c.x = p.x;
  c.v = p.v;
  c.w = p.w;
  c.image = p.image;
  c.radius = p.radius;
  c.species = p.species;
  c.id = p.id;
  if (p.has_walls()) c.wall.assign(p.wall.begin(), p.wall.end());
  const RigidBodies& B = scene.bodies;
  c.body_x = B.x;
  c.body_v = B.v;
  c.body_L = B.L;
  c.body_image = B.image;
  for (const Quat& q : B.q) c.body_q.emplace_back(q.w(), q.x(), q.y(), q.z());
  if (with_pairs && scene.pair_state().claimed()) {
    const auto& nl = scene.pair_state().list();
    const auto& off = nl.offsets();
    for (Index i = 0; i + 1 < static_cast<Index>(off.size()); ++i)
      for (std::int64_t k = off[i]; k < off[i + 1]; ++k)
        if (nl.pair_state()[k].squaredNorm() > 0 || nl.pair_impulse()[k] != 0 ||
            nl.pair_impulse_before()[k] != 0) {
          c.pair_i.push_back(i);
          c.pair_j.push_back(nl.partners()[k]);
          c.pair_xi.push_back(nl.pair_state()[k]);
          c.pair_impulse.push_back(nl.pair_impulse()[k]);
          c.pair_impulse_before.push_back(nl.pair_impulse_before()[k]);
        }
  }
  return c;
}
}  // namespace

Checkpoint capture_checkpoint(const Scene& scene) { return capture(scene, true); }

Checkpoint capture_checkpoint(const Scene& scene, const PairForces* pairs) {
  return capture(scene, pairs != nullptr);
}

void save_checkpoint(const Scene& scene, const std::string& filename) {
  save_checkpoint(capture_checkpoint(scene), filename);
}

void save_checkpoint(const Checkpoint& c, const std::string& filename) {
  const std::string tmp = filename + ".tmp";
  try {
    h5::File f(tmp, h5::File::Mode::create);
    auto g = f.root().create_group("checkpoint");
    g.set_attr("step", static_cast<std::int64_t>(c.step));
    g.set_attr("time", c.time);
    g.set_attr("dt", c.dt);
    g.set_attr("le_offset_unwrapped", c.le_offset_unwrapped);
    g.set_attr("box_height", c.box_height);
    g.set_attr("version", version());
    const auto n = static_cast<hsize_t>(c.x.size());
    g.write("position", c.x.data()->data(), {n, 3});
    g.write("velocity_half_step", c.v.data()->data(), {n, 3});
    f.flush();
    kill_point("checkpoint");  // test hook: half a checkpoint on disk
    g.write("angular_velocity_half_step", c.w.data()->data(), {n, 3});
    std::vector<std::int32_t> img;
    for (const auto& im : c.image) img.insert(img.end(), {im.x(), im.y(), im.z()});
    g.write("image", img.data(), {n, 3});
    g.write("radius", c.radius.data(), {n});
    std::vector<std::int32_t> sp(c.species.begin(), c.species.end());
    g.write("species", sp.data(), {n});
    std::vector<std::int64_t> ids(c.id.begin(), c.id.end());
    g.write("particle_id", ids.data(), {n});
    if (!c.wall.empty()) {
      std::vector<std::int32_t> wall(c.wall.begin(), c.wall.end());
      g.write("wall", wall.data(), {n});
    }
    const auto np = static_cast<hsize_t>(c.pair_i.size());
    std::vector<std::int64_t> ij;
    for (std::size_t k = 0; k < c.pair_i.size(); ++k)
      ij.insert(ij.end(), {c.pair_i[k], c.pair_j[k]});
    g.write("contact_pairs", ij.data(), {np, 2});
    g.write("contact_springs", np ? c.pair_xi.data()->data() : nullptr, {np, 3});
    g.write("squeeze_impulses", np ? c.pair_impulse.data() : nullptr, {np});
    g.write("squeeze_impulses_before", np ? c.pair_impulse_before.data() : nullptr, {np});
    if (!c.body_x.empty()) {
      auto bg = g.create_group("bodies");
      const auto nb = static_cast<hsize_t>(c.body_x.size());
      bg.write("position", c.body_x.data()->data(), {nb, 3});
      bg.write("velocity_half_step", c.body_v.data()->data(), {nb, 3});
      bg.write("angular_momentum_half_step", c.body_L.data()->data(), {nb, 3});
      std::vector<std::int32_t> bimg;
      for (const auto& im : c.body_image) bimg.insert(bimg.end(), {im.x(), im.y(), im.z()});
      bg.write("image", bimg.data(), {nb, 3});
      bg.write("orientation", c.body_q.data()->data(), {nb, 4});
    }
    f.flush();
  } catch (const h5::Error& e) {
    // Disk full, read-only or vanished folder: the previous checkpoint is untouched.
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw h5::Error(std::string("checkpoint not written (") + e.what() + "); " +
                    (std::filesystem::exists(filename, ec)
                         ? "the previous checkpoint " + filename + " is intact"
                         : std::string("no earlier checkpoint exists")));
  }
  sync_path(tmp, false);
  std::error_code ec;
  keep_previous(filename);
  std::filesystem::rename(tmp, filename, ec);  // atomic on POSIX: old or new, never half
  if (ec)
    throw h5::Error("checkpoint not written (rename " + tmp + ": " + ec.message() +
                    "); the previous checkpoint " + filename + " is intact");
  const auto dir = std::filesystem::path(filename).parent_path();
  sync_path(dir.empty() ? std::string(".") : dir.string(), true);
}

Checkpoint load_checkpoint(const std::string& filename) {
  h5::File f(filename, h5::File::Mode::read);
  auto g = f.root().open_group("checkpoint");
  Checkpoint c;
  c.step = g.attr_int("step");
  c.time = g.attr_double("time");
  c.dt = g.attr_double("dt");
  c.le_offset_unwrapped = g.attr_double("le_offset_unwrapped");
  if (g.has_attr("box_height")) c.box_height = g.attr_double("box_height");
  auto to_vec3 = [](const std::vector<double>& flat) {
    std::vector<Vec3> out(flat.size() / 3);
    for (std::size_t i = 0; i < out.size(); ++i)
      out[i] = Vec3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
    return out;
  };
  c.x = to_vec3(g.open_dataset("position").read_all<double>());
  c.v = to_vec3(g.open_dataset("velocity_half_step").read_all<double>());
  c.w = to_vec3(g.open_dataset("angular_velocity_half_step").read_all<double>());
  const auto img = g.open_dataset("image").read_all<std::int32_t>();
  for (std::size_t i = 0; i + 2 < img.size(); i += 3)
    c.image.emplace_back(img[i], img[i + 1], img[i + 2]);
  c.radius = g.open_dataset("radius").read_all<double>();
  const auto sp = g.open_dataset("species").read_all<std::int32_t>();
  c.species.assign(sp.begin(), sp.end());
  if (g.exists("particle_id")) {
    const auto ids = g.open_dataset("particle_id").read_all<std::int64_t>();
    c.id.assign(ids.begin(), ids.end());
  } else {
    c.id.resize(c.x.size());
    for (std::size_t i = 0; i < c.id.size(); ++i) c.id[i] = static_cast<Index>(i);
  }
  if (g.exists("wall")) {
    const auto wall = g.open_dataset("wall").read_all<std::int32_t>();
    c.wall.assign(wall.begin(), wall.end());
  }
  const auto ij = g.open_dataset("contact_pairs").read_all<std::int64_t>();
  for (std::size_t k = 0; k + 1 < ij.size(); k += 2) {
    c.pair_i.push_back(ij[k]);
    c.pair_j.push_back(ij[k + 1]);
  }
  c.pair_xi = to_vec3(g.open_dataset("contact_springs").read_all<double>());
  // Warm start of the squeeze splitting; checkpoints written before it have none (zeros).
  if (g.exists("squeeze_impulses"))
    c.pair_impulse = g.open_dataset("squeeze_impulses").read_all<double>();
  else
    c.pair_impulse.assign(c.pair_i.size(), 0.0);
  if (g.exists("squeeze_impulses_before"))
    c.pair_impulse_before = g.open_dataset("squeeze_impulses_before").read_all<double>();
  else
    c.pair_impulse_before.assign(c.pair_i.size(), 0.0);
  if (g.exists("bodies")) {
    const auto bg = g.open_group("bodies");
    c.body_x = to_vec3(bg.open_dataset("position").read_all<double>());
    c.body_v = to_vec3(bg.open_dataset("velocity_half_step").read_all<double>());
    c.body_L = to_vec3(bg.open_dataset("angular_momentum_half_step").read_all<double>());
    const auto bimg = bg.open_dataset("image").read_all<std::int32_t>();
    for (std::size_t i = 0; i + 2 < bimg.size(); i += 3)
      c.body_image.emplace_back(bimg[i], bimg[i + 1], bimg[i + 2]);
    const auto q = bg.open_dataset("orientation").read_all<double>();
    for (std::size_t i = 0; i + 3 < q.size(); i += 4)
      c.body_q.emplace_back(q[i], q[i + 1], q[i + 2], q[i + 3]);
    if (c.body_v.size() != c.body_x.size() || c.body_L.size() != c.body_x.size() ||
        c.body_image.size() != c.body_x.size() || c.body_q.size() != c.body_x.size())
      throw h5::Error("checkpoint " + filename + ": body state is inconsistent (truncated?)");
  }
  if (c.v.size() != c.x.size() || c.w.size() != c.x.size() || c.radius.size() != c.x.size() ||
      c.pair_xi.size() != c.pair_i.size() || c.pair_impulse.size() != c.pair_i.size() ||
      c.pair_impulse_before.size() != c.pair_i.size() || c.id.size() != c.x.size() ||
      (!c.wall.empty() && c.wall.size() != c.x.size()))
    throw h5::Error("checkpoint " + filename + " is inconsistent (truncated?)");
  return c;
}

namespace {
void restore(const Checkpoint& c, Scene& scene, bool with_pairs) {
  Particles& p = scene.particles;
  if (static_cast<std::size_t>(p.size()) != c.x.size())
    throw InputError("checkpoint has " + std::to_string(c.x.size()) + " particles, the scene has " +
                     std::to_string(p.size()));
  // The scene (built afresh, or running) takes the checkpoint's particle order first.
  {
    const auto n = static_cast<Index>(c.x.size());
    std::vector<Index> order(c.x.size(), -1);
    const std::vector<Index> where = p.index_of_id();
    for (std::size_t k = 0; k < c.id.size(); ++k) {
      if (c.id[k] < 0 || c.id[k] >= n)
        throw InputError("checkpoint particle id " + std::to_string(c.id[k]) +
                         " is out of range 0.." + std::to_string(n - 1));
      order[k] = where[static_cast<std::size_t>(c.id[k])];
    }
    bool same = true;
    for (std::size_t k = 0; k < order.size(); ++k) same = same && order[k] == static_cast<Index>(k);
    if (!same) scene.reorder(order);  // throws, naming the problem, if not a permutation
  }
  for (std::size_t i = 0; i < c.x.size(); ++i)
    if (p.radius[i] != c.radius[i])
      throw InputError("checkpoint radius of particle " + std::to_string(i) +
                       " differs from the scene's: not the same scene");
  for (std::size_t i = 0; i < c.x.size(); ++i)
    if (p.wall[i] != (c.wall.empty() ? 0 : c.wall[i]))
      throw InputError("checkpoint wall membership of particle " + std::to_string(p.id[i]) +
                       " differs from the scene's: not the same walls");
  RigidBodies& B = scene.bodies;
  if (static_cast<std::size_t>(B.size()) != c.body_x.size())
    throw InputError("checkpoint has " + std::to_string(c.body_x.size()) +
                     " rigid bodies, the scene has " + std::to_string(B.size()));
  for (std::size_t b = 0; b < c.body_x.size(); ++b) {
    B.x[b] = c.body_x[b];
    B.v[b] = c.body_v[b];
    B.L[b] = c.body_L[b];
    B.image[b] = c.body_image[b];
    B.q[b] = Quat(c.body_q[b][0], c.body_q[b][1], c.body_q[b][2], c.body_q[b][3]);
    B.w[b] = B.angular_velocity(static_cast<Index>(b), B.q[b], B.L[b]);
  }
  // The box first (the flow and the Lees-Edwards velocity follow it), then the positions.
  if (std::isfinite(c.box_height) && c.box_height != scene.box.edges().y())
    scene.set_box_height(c.box_height, false);
  p.x = c.x;
  p.v = c.v;
  p.w = c.w;
  p.image = c.image;
  scene.box.set_le_offset(c.le_offset_unwrapped);
  scene.set_clock(c.step, c.time);
  scene.set_dt(c.dt);
  if (with_pairs && scene.pair_state().claimed()) {
    NeighbourList& nl = scene.pair_state().list();
    nl.build(p, scene.box);
    for (std::size_t k = 0; k < c.pair_i.size(); ++k)
      nl.set_pair_state(c.pair_i[k], c.pair_j[k], c.pair_xi[k], c.pair_impulse[k],
                        c.pair_impulse_before[k]);
  }
}
}  // namespace

void restore_checkpoint(const Checkpoint& c, Scene& scene) {
  scene.attach_engines();
  restore(c, scene, true);
}

void restore_checkpoint(Scene& scene, const std::string& filename) {
  restore_checkpoint(load_checkpoint(filename), scene);
}

void restore_checkpoint(const Checkpoint& c, Scene& scene, PairForces* pairs) {
  if (pairs) pairs->attach(scene);
  restore(c, scene, pairs != nullptr);
}

}  // namespace densus
