#include "io/h5md_writer.hpp"

#include <optional>
#include <vector>

#include "core/errors.hpp"
#include "core/scene.hpp"
#include "core/tabulated_wall_flow.hpp"
#include "core/version.hpp"
#include "h5/h5.hpp"
#include "io/full_step_state.hpp"
#include "io/kill_point.hpp"
#include "io/profile_sums_series.hpp"

namespace densus {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");
static_assert(sizeof(Mat3) == 9 * sizeof(double), "Mat3 must be nine packed doubles");

namespace {
const char* observable_names[] = {
    "stress", "stress_contact", "stress_lubrication", "pressure", "shear_stress",
    "mu",     "viscous_number", "contact_number",     "strain",   "max_stokes_number"};
}

struct H5MDWriter::Impl {
  std::string filename;
  Options options;
  std::optional<h5::File> file_;
  h5::File& file() {
    if (!file_) throw InputError("H5MDWriter: the run file was closed");
    return *file_;
  }
  h5::Storage particle_storage;
  Index snapshot_every, observable_every, last_step;
  // In-run sums (/observables/profile_sums); none without them.
  std::optional<ProfileSumsSeries> sums;
  bool snapshot_due(Index step) const { return step % snapshot_every == 0 || step == last_step; }
  bool observables_due(Index step) const {
    return step % observable_every == 0 || step == last_step;
  }
  // A run resumed to a larger strain continues a file whose previous run ended with its own
  // last step, off the intervals' grid: that sample would stay as an extra one in between.
  void drop_earlier_last_step(const h5::TimeSeries& ts, Index every) const {
    const hsize_t n = ts.samples();
    if (n == 0) return;
    const auto last = ts.step().read_rows<std::int64_t>(n - 1, 1).at(0);
    if (last % every != 0 && last != last_step) ts.truncate_after(last - 1);
  }
  std::vector<h5::TimeSeries> obs;  // in observable_names order
  // A box whose height changes (pressure control, an updater of the scene): box/edges is an
  // H5MD time-dependent element, sampled with the snapshots, and the observables gain
  // volume_fraction and box_height.
  bool dynamic_box = false;
  std::optional<h5::TimeSeries> edges, b_edges, obs_phi, obs_height;
  // Walls (docs/walls.md): /particles/all/wall, and the observables gain the stress on each
  // wall (force / wall area) and the total drag on the suspension.
  bool has_walls = false;
  std::optional<h5::TimeSeries> obs_wall_bottom, obs_wall_top, obs_drag;
  // Filled in the constructor body (TimeSeries has no empty state).
  std::optional<h5::TimeSeries> le_offset, position, image, velocity, angular_velocity, stress,
      stress_contact;
  std::vector<Vec3> vbuf;
  FullStepState full;
  std::vector<Mat3> sbuf;
  std::vector<std::int32_t> ibuf;
  // Rigid bodies (only when the scene has some): /particles/bodies.
  bool has_bodies = false;
  std::optional<h5::TimeSeries> b_position, b_image, b_orientation, b_velocity, b_angular_velocity,
      b_stress;
  std::vector<double> bbuf;
  // Per-particle data go out in id order (Particles::id), so that a scene whose particles
  // were sorted writes the same file as one that was not. where[id] = current index; empty
  // while the particles are in id order.
  std::vector<Index> where;
  std::vector<Vec3> gbuf;
  std::vector<Mat3> gsbuf;
  void find_ids(const Particles& p) {
    if (p.in_id_order())
      where.clear();
    else
      where = p.index_of_id();
  }
  std::size_t index(std::size_t id) const {
    return where.empty() ? id : static_cast<std::size_t>(where[id]);
  }
  template <class T>
  const T* by_id(const std::vector<T>& v, std::vector<T>& buf) const {
    if (where.empty()) return v.data();
    buf.resize(v.size());
    for (std::size_t k = 0; k < v.size(); ++k) buf[k] = v[static_cast<std::size_t>(where[k])];
    return buf.data();
  }

  static h5::TimeSeries series(const h5::Group& g, const std::string& name, const h5::Dims& d,
                               bool create, bool integer = false, const h5::Storage& st = {}) {
    if (!create) return h5::TimeSeries::open(g, name);
    return integer ? h5::TimeSeries::create<std::int32_t>(g, name, d, st)
                   : h5::TimeSeries::create<double>(g, name, d, st);
  }
  h5::TimeSeries particle_series(const h5::Group& g, const std::string& name, const h5::Dims& d,
                                 bool create, bool integer = false) const {
    if (create && !integer && options.single_precision)
      return h5::TimeSeries::create<float>(g, name, d, particle_storage);
    return series(g, name, d, create, integer, particle_storage);
  }

  Impl(const Scene& scene, const std::string& fn, Index snap, Index obs_every,
       const RunParameters& params, bool create, const Options& opts)
      : filename(fn),
        options(opts),
        // A new file is built under a temporary name and moved into place once it is
        // readable (SWMR): a reader never finds a half-built, locked file.
        file_(std::in_place, create ? fn + ".new" : fn,
              create ? (options.live ? h5::File::Mode::create_live : h5::File::Mode::create)
                     : h5::File::Mode::read_write),
        snapshot_every(snap),
        observable_every(obs_every),
        last_step(options.last_step) {
    // Per-particle series: a few frames per chunk, so a short run is not padded to 1024
    // frames (25 MB per dataset at N = 1000) and a snapshot read decompresses little.
    // Compressed: one frame per chunk, since a chunk appended to frame by frame would be
    // recompressed and reallocated at every append (HDF5 does not reuse the old space of a
    // SWMR file), costing more than compression saves.
    particle_storage.max_frames = options.compress ? 1 : h5::kParticleFrames;
    particle_storage.compress = options.compress;
    const auto n = static_cast<hsize_t>(scene.particles.size());
    const h5::Group root = file().root();
    dynamic_box = !scene.updaters.empty();  // (updaters change the box)
    if (create) {
      auto h5md = root.create_group("h5md");
      h5md.set_attr("version", std::vector<std::int64_t>{1, 1});
      h5md.create_group("author").set_attr("name", "densus user");
      auto creator = h5md.create_group("creator");
      creator.set_attr("name", "densus");
      creator.set_attr("version", version());
      auto pg = root.create_group("parameters");
      for (const auto& [k, v] : params.items())
        std::visit([&, &key = k](const auto& x) { pg.set_attr(key, x); }, v);
      pg.set_attr("flow", scene.flow().name());
      // A tabulated flow is its samples: without them the file would not say what U(y) was.
      if (const auto* tab = dynamic_cast<const TabulatedFlow*>(&scene.flow()))
        pg.write("flow_samples", tab->samples().data(), {tab->samples().size()});
      if (const auto* tab = dynamic_cast<const TabulatedWallFlow*>(&scene.flow()))
        pg.write("flow_samples", tab->samples().data(), {tab->samples().size()});
      pg.set_attr("dt", scene.dt());
      pg.set_attr("eta", scene.eta());
      pg.set_attr("rho", scene.rho());
      pg.set_attr("n_particles", static_cast<std::int64_t>(n));
      pg.set_attr("snapshot_every", static_cast<std::int64_t>(snap));
      pg.set_attr("observable_every", static_cast<std::int64_t>(obs_every));
      std::vector<std::string> engines;
      for (const auto& e : scene.engines()) engines.push_back(e->name());
      pg.set_attr("engines", engines);
      auto all = root.create_group("particles").create_group("all");
      auto box = all.create_group("box");
      box.set_attr("dimension", std::int64_t{3});
      box.set_attr("boundary", std::vector<std::string>{"periodic", "periodic", "periodic"});
      if (!dynamic_box) box.write("edges", scene.box.edges().data(), {3});
      const auto& p = scene.particles;
      find_ids(p);
      std::vector<double> dbuf;
      all.write("radius", by_id(p.radius, dbuf), {n});
      all.write("mass", by_id(p.mass, dbuf), {n});
      std::vector<std::int32_t> sp, body;
      for (std::size_t k = 0; k < p.species.size(); ++k) {
        sp.push_back(p.species[index(k)]);
        body.push_back(p.body[index(k)]);
      }
      all.write("species", sp.data(), {n});
      if (p.has_walls()) {
        std::vector<std::int32_t> wall;
        for (std::size_t k = 0; k < p.wall.size(); ++k) wall.push_back(p.wall[index(k)]);
        all.write("wall", wall.data(), {n});
      } else if (options.host_walls) {
        all.write("wall", std::vector<std::int32_t>(n, 0).data(), {n});
      }
      if (scene.bodies.size() > 0) {
        all.write("body", body.data(), {n});
        const RigidBodies& B = scene.bodies;
        const auto nb = static_cast<hsize_t>(B.size());
        auto bg = root.open_group("particles").create_group("bodies");
        auto bbox = bg.create_group("box");
        bbox.set_attr("dimension", std::int64_t{3});
        bbox.set_attr("boundary", std::vector<std::string>{"periodic", "periodic", "periodic"});
        if (!dynamic_box) bbox.write("edges", scene.box.edges().data(), {3});
        bg.write("mass", B.mass.data(), {nb});
        bg.write("volume", B.volume.data(), {nb});
        bg.write("inertia", B.inertia.data()->data(), {nb, 3});
        std::vector<std::int32_t> first, count;
        for (Index b = 0; b < B.size(); ++b) {
          // In id order a body's members are where they were added: from its first one's id.
          first.push_back(static_cast<std::int32_t>(p.id[static_cast<std::size_t>(B.first[b])]));
          count.push_back(static_cast<std::int32_t>(B.count[b]));
        }
        bg.write("first_member", first.data(), {nb});
        bg.write("member_count", count.data(), {nb});
        bg.write("member_offset", B.offset.data()->data(), {static_cast<hsize_t>(B.members()), 3});
        bg.write("spacing", B.spacing.data(), {nb});
      }
      root.create_group("observables");
    }
    has_bodies = scene.bodies.size() > 0;
    has_walls = scene.particles.has_walls() || options.host_walls;
    if (has_bodies) {
      const auto bg = root.open_group("particles/bodies");
      const auto nb = static_cast<hsize_t>(scene.bodies.size());
      b_position = particle_series(bg, "position", {nb, 3}, create);
      b_image = particle_series(bg, "image", {nb, 3}, create, true);
      b_orientation = particle_series(bg, "orientation", {nb, 4}, create);
      b_velocity = particle_series(bg, "velocity", {nb, 3}, create);
      b_angular_velocity = particle_series(bg, "angular_velocity", {nb, 3}, create);
      b_stress = particle_series(bg, "stress", {nb, 3, 3}, create);
    }
    const auto all = root.open_group("particles/all");
    const auto box = all.open_group("box");
    const auto og = root.open_group("observables");
    for (const char* name : observable_names) {
      const bool tensor = std::string(name).rfind("stress", 0) == 0;
      obs.push_back(series(og, name, tensor ? h5::Dims{3, 3} : h5::Dims{}, create));
    }
    le_offset = series(box, "lees_edwards_offset", {}, create);
    if (dynamic_box) {
      edges = series(box, "edges", {3}, create);
      if (has_bodies)
        b_edges = series(root.open_group("particles/bodies/box"), "edges", {3}, create);
      obs_phi = series(og, "volume_fraction", {}, create);
      obs_height = series(og, "box_height", {}, create);
    }
    if (has_walls) {
      obs_wall_bottom = series(og, "wall_stress_bottom", {3}, create);
      obs_wall_top = series(og, "wall_stress_top", {3}, create);
      obs_drag = series(og, "drag_force", {3}, create);
    }
    position = particle_series(all, "position", {n, 3}, create);
    image = particle_series(all, "image", {n, 3}, create, true);
    velocity = particle_series(all, "velocity", {n, 3}, create);
    angular_velocity = particle_series(all, "angular_velocity", {n, 3}, create);
    stress = particle_series(all, "stress", {n, 3, 3}, create);
    stress_contact = particle_series(all, "stress_contact", {n, 3, 3}, create);
    if (create && options.profile.every > 0)
      sums = ProfileSumsSeries::create(scene, options.profile, og);
    if (!create) {
      sums = ProfileSumsSeries::open(og);
      if (!sums && options.profile.every > 0)
        throw InputError(fn +
                         ": resume with in-run profile sums (profile_every > 0), but the run "
                         "file has none: resume with the options the run was started with");
    }
    if (!create) {
      // Drop what was written after the checkpoint we resume from.
      const std::int64_t keep_upto = scene.step() - 1;
      for (auto& ts : obs) ts.truncate_after(keep_upto);
      if (sums)
        for (auto& ts : sums->series()) ts.truncate_after(keep_upto);
      if (sums && options.profile.every > 0)
        for (auto& ts : sums->series()) drop_earlier_last_step(ts, options.profile.every);
      for (auto* ts :
           {&edges, &b_edges, &obs_phi, &obs_height, &obs_wall_bottom, &obs_wall_top, &obs_drag})
        if (*ts) (*ts)->truncate_after(keep_upto);
      for (auto* ts :
           {&le_offset, &position, &image, &velocity, &angular_velocity, &stress, &stress_contact})
        (*ts)->truncate_after(keep_upto);
      if (has_bodies)
        for (auto* ts :
             {&b_position, &b_image, &b_orientation, &b_velocity, &b_angular_velocity, &b_stress})
          (*ts)->truncate_after(keep_upto);
      for (auto& ts : obs) drop_earlier_last_step(ts, observable_every);
      for (auto* ts : {&obs_phi, &obs_height, &obs_wall_bottom, &obs_wall_top, &obs_drag})
        if (*ts) drop_earlier_last_step(**ts, observable_every);
      for (auto* ts : {&edges, &b_edges})
        if (*ts) drop_earlier_last_step(**ts, snapshot_every);
      for (auto* ts :
           {&le_offset, &position, &image, &velocity, &angular_velocity, &stress, &stress_contact})
        drop_earlier_last_step(**ts, snapshot_every);
      if (has_bodies)
        for (auto* ts :
             {&b_position, &b_image, &b_orientation, &b_velocity, &b_angular_velocity, &b_stress})
          drop_earlier_last_step(**ts, snapshot_every);
    }
    // "running" until close() after the last step: a killed or failed run never looks
    // complete (SWMR allows no attribute changes, so close() sets it after reopening).
    root.set_attr("run_status", "running");
    file().flush();
    // From here on only appends: readers may open the file while the run goes on.
    if (options.live) file().start_swmr();
    if (create) file().rename(fn);
  }
};

H5MDWriter::H5MDWriter(const Scene& scene, const std::string& filename, Index snapshot_every,
                       Index observable_every, const RunParameters& parameters, Mode mode,
                       const Options& options) {
  require(snapshot_every >= 1, "snapshot_every", static_cast<double>(snapshot_every), ">= 1");
  require(observable_every >= 1, "observable_every", static_cast<double>(observable_every), ">= 1");
  if (scene.particles.size() == 0) throw InputError("H5MDWriter: the scene has no particles");
  if (options.host_walls && scene.particles.has_walls())
    throw InputError(
        "H5MDWriter: host_walls is for walls that are not particles, but the "
        "scene has wall particles");
  impl_ = std::make_unique<Impl>(scene, filename, snapshot_every, observable_every, parameters,
                                 mode == Mode::create, options);
}

H5MDWriter::~H5MDWriter() = default;

const std::string& H5MDWriter::filename() const { return impl_->filename; }
void H5MDWriter::flush() { impl_->file().flush(); }
bool H5MDWriter::live_readable() const { return impl_->file().swmr(); }
const H5MDWriter::Options& H5MDWriter::options() const { return impl_->options; }
std::size_t H5MDWriter::profile_nbins() const { return impl_->sums ? impl_->sums->nbins() : 0; }

void H5MDWriter::append_profile_sums(Index step, double time, const ProfileSample& sample) {
  Impl& m = *impl_;
  m.file();  // throws if closed
  if (!m.sums) throw InputError("H5MDWriter: the run file has no in-run profile sums");
  m.sums->append(step, time, sample);
  m.file().flush();
}

void H5MDWriter::append_host_walls(Index step, double time, const Vec3& stress_bottom,
                                   const Vec3& stress_top, const Vec3& drag_force) {
  Impl& m = *impl_;
  m.file();  // throws if closed
  if (!m.options.host_walls)
    throw InputError("H5MDWriter: append_host_walls needs a writer made with host_walls");
  m.obs_wall_bottom->append(step, time, stress_bottom.data());
  m.obs_wall_top->append(step, time, stress_top.data());
  m.obs_drag->append(step, time, drag_force.data());
  m.file().flush();
}

void H5MDWriter::close(bool complete) {
  Impl& m = *impl_;
  if (!m.file_) return;
  m.obs.clear();
  m.sums.reset();
  for (auto* ts : {&m.le_offset, &m.position, &m.image, &m.velocity, &m.angular_velocity, &m.stress,
                   &m.stress_contact, &m.b_position, &m.b_image, &m.b_orientation, &m.b_velocity,
                   &m.b_angular_velocity, &m.b_stress})
    ts->reset();
  if (!complete) {
    // After a failure (disk full, blow-up): close what can be closed, never throw, and
    // leave run_status "running"; HDF5 would otherwise close the file at exit, on a full
    // disk, after the interpreter has torn down half of the objects.
    try {
      m.file_->flush();
    } catch (const h5::Error&) {
    }
    m.file_.reset();
    return;
  }
  m.file_->flush();
  m.file_.reset();
  h5::File(m.filename, h5::File::Mode::read_write).root().set_attr("run_status", "complete");
}

bool H5MDWriter::wants_particle_stress(const Scene& scene) const {
  return impl_->snapshot_due(scene.step());
}

std::shared_ptr<Trigger> H5MDWriter::trigger() const {
  const Impl& m = *impl_;
  std::vector<std::shared_ptr<Trigger>> any{std::make_shared<PeriodicTrigger>(m.snapshot_every),
                                            std::make_shared<PeriodicTrigger>(m.observable_every)};
  if (m.last_step >= 0) any.push_back(std::make_shared<OnTrigger>(m.last_step));
  return std::make_shared<OrTrigger>(std::move(any));
}

void H5MDWriter::apply(Scene& scene) {
  Impl& m = *impl_;
  m.file();  // throws if closed
  const Index step = scene.step();
  const double time = scene.time();
  bool wrote = false;
  if (m.observables_due(step)) {
    const Observables o = scene.observables();
    const double scalars[] = {o.pressure,       o.shear_stress, o.mu,        o.viscous_number,
                              o.contact_number, o.strain,       o.max_stokes};
    m.obs[0].append(step, time, o.stress.data());
    m.obs[1].append(step, time, o.stress_contact.data());
    m.obs[2].append(step, time, o.stress_lubrication.data());
    for (std::size_t k = 0; k < 7; ++k) m.obs[3 + k].append(step, time, &scalars[k]);
    if (m.dynamic_box) {
      m.obs_phi->append(step, time, &o.phi);
      m.obs_height->append(step, time, &o.box_height);
    }
    if (m.has_walls && !m.options.host_walls) {
      const Vec3 bottom = o.wall_force_bottom / o.wall_area, top = o.wall_force_top / o.wall_area;
      m.obs_wall_bottom->append(step, time, bottom.data());
      m.obs_wall_top->append(step, time, top.data());
      m.obs_drag->append(step, time, o.drag_force.data());
    }
    wrote = true;
  }
  if (m.snapshot_due(step)) {
    const Particles& p = scene.particles;
    const double half = 0.5 * scene.dt();
    const std::size_t n = p.x.size();
    m.le_offset->append(step, time, std::vector<double>{scene.box.le_offset()}.data());
    if (m.dynamic_box) {
      m.edges->append(step, time, scene.box.edges().data());
      if (m.b_edges) m.b_edges->append(step, time, scene.box.edges().data());
    }
    m.find_ids(p);
    m.position->append(step, time, m.by_id(p.x, m.gbuf)->data());
    if (std::getenv("DENSUS_KILL_AT")) {  // test hook: a snapshot half on disk
      m.file().flush();
      kill_point("snapshot");
    }
    m.ibuf.resize(3 * n);
    for (std::size_t i = 0; i < n; ++i)
      for (int d = 0; d < 3; ++d) m.ibuf[3 * i + d] = p.image[m.index(i)][d];
    m.image->append(step, time, m.ibuf.data());
    // Full-step velocities: the integrator keeps half-step ones (see velocity_verlet.hpp).
    m.full.compute(scene);
    m.vbuf = m.full.v;
    const RigidBodies& B = scene.bodies;
    const auto nb = static_cast<std::size_t>(B.size());
    const std::vector<Vec3>& bv = m.full.body_v;
    const std::vector<Vec3>& bw = m.full.body_w;
    m.velocity->append(step, time, m.by_id(m.vbuf, m.gbuf)->data());
    for (std::size_t i = 0; i < n; ++i)
      m.vbuf[i] = p.body[i] >= 0 ? bw[static_cast<std::size_t>(p.body[i])]
                                 : Vec3(p.w[i] + p.t[i] * (half * p.inv_inertia[i]));
    m.angular_velocity->append(step, time, m.by_id(m.vbuf, m.gbuf)->data());
    m.sbuf.resize(n);
    for (std::size_t i = 0; i < n; ++i) m.sbuf[i] = p.stress_contact[i] + p.stress_lubrication[i];
    m.stress->append(step, time, m.by_id(m.sbuf, m.gsbuf)->data());
    if (m.has_bodies) {
      m.b_position->append(step, time, B.x.data()->data());
      m.ibuf.resize(3 * nb);
      for (std::size_t b = 0; b < nb; ++b)
        for (int d = 0; d < 3; ++d) m.ibuf[3 * b + d] = B.image[b][d];
      m.b_image->append(step, time, m.ibuf.data());
      m.bbuf.resize(4 * nb);
      for (std::size_t b = 0; b < nb; ++b) {
        m.bbuf[4 * b] = B.q[b].w();
        m.bbuf[4 * b + 1] = B.q[b].x();
        m.bbuf[4 * b + 2] = B.q[b].y();
        m.bbuf[4 * b + 3] = B.q[b].z();
      }
      m.b_orientation->append(step, time, m.bbuf.data());
      m.b_velocity->append(step, time, bv.data()->data());
      m.b_angular_velocity->append(step, time, bw.data()->data());
      std::vector<Mat3> bs(nb, Mat3::Zero());
      for (std::size_t b = 0; b < nb; ++b)
        for (Index k = 0; k < B.count[b]; ++k)
          bs[b] += m.sbuf[static_cast<std::size_t>(B.first[b] + k)];
      m.b_stress->append(step, time, bs.data()->data());
    }
    m.stress_contact->append(step, time, m.by_id(p.stress_contact, m.gsbuf)->data());
    wrote = true;
  }
  if (wrote) m.file().flush();
}

}  // namespace densus
