#include "sheared_state.hpp"

#include <map>
#include <utility>

#include "forces/drag_engine.hpp"
#include "integrate/split_integrator.hpp"
#include "setup/packing.hpp"

namespace densus::bench {

namespace {

constexpr double kMuP = 0.2;
constexpr std::uint64_t kSeed = 1;
// Warm-up: a faster shear (30x: strain 0.18, contact number ~1.4 at N = 1000) then relaxation at
// the benchmark rate.
constexpr double kWarmRate = 0.3;
constexpr Index kWarmSteps = 3000;
constexpr Index kRelaxSteps = 300;

PackingParams packing_params(double phi) {
  PackingParams p;
  p.phi = phi;
  p.seed = kSeed;
  return p;
}

std::unique_ptr<Scene> shear_scene(const Box& box, double rate) {
  return std::make_unique<Scene>(box, std::make_shared<SimpleShear>(rate, box.edges().y()));
}

void set_engines(Scene& s, std::shared_ptr<PairForces> pairs) {
  s.forces = {pairs, std::make_shared<StokesDrag>()};
  s.set_integrator(std::make_shared<SplitIntegrator>());
}

std::shared_ptr<PairForces> make_pairs() {
  LubricationParams lub;
  lub.log_term = false;
  ContactParams con;
  con.mu_p = kMuP;
  return std::make_shared<PairForces>(lub, con);
}

}  // namespace

Packing make_packing(Index n, double phi) {
  const PackingParams p = packing_params(phi);
  return random_packing(box_for_particles(n, p, Vec3(1, 1, 1)), n, p);
}

// Packing, then shear at kWarmRate (contacts form), then at kRate (the benchmark's state).
const Prepared& prepared(Index n, double phi) {
  static std::map<std::pair<Index, double>, Prepared> cache;
  auto it = cache.find({n, phi});
  if (it != cache.end()) return it->second;
  const Packing pack = make_packing(n, phi);
  const double ly = pack.box.edges().y();
  auto warm = shear_scene(pack.box, kWarmRate);
  for (std::size_t i = 0; i < pack.x.size(); ++i)
    warm->particles.add(pack.x[i], pack.radius[i], 1.0, pack.species[i]);
  for (Index i = 0; i < n; ++i) {
    warm->particles.v[i].x() = kWarmRate * (pack.x[i].y() - 0.5 * ly);
    warm->particles.w[i].z() = -0.5 * kWarmRate;
  }
  set_engines(*warm, make_pairs());
  warm->choose_time_step();
  warm->run(kWarmSteps);

  Prepared out;
  out.scene = shear_scene(warm->box, kRate);
  out.scene->box.set_le_offset(warm->box.unwrapped_offset());
  out.scene->particles = warm->particles;
  const double scale = kRate / kWarmRate;  // same flow pattern, slower
  for (Index i = 0; i < n; ++i) {
    out.scene->particles.v[i] *= scale;
    out.scene->particles.w[i] *= scale;
  }
  out.pairs = make_pairs();
  set_engines(*out.scene, out.pairs);
  out.scene->choose_time_step();
  out.scene->run(kRelaxSteps);
  out.contact_number = out.scene->observables().contact_number;
  return cache.emplace(std::make_pair(n, phi), std::move(out)).first->second;
}

Copy copy_of(const Prepared& pr, bool implicit) {
  Copy c;
  c.scene = shear_scene(pr.scene->box, kRate);
  c.scene->box = pr.scene->box;
  c.scene->particles = pr.scene->particles;
  c.pairs = std::make_shared<PairForces>(*pr.pairs);
  if (implicit) {
    c.splitting = std::make_shared<LubricationSplitting>(c.pairs);
    c.scene->forces = {c.pairs, std::make_shared<StokesDrag>()};
    c.scene->set_integrator(std::make_shared<SplitIntegrator>(c.splitting));
    c.scene->choose_time_step();
  } else {
    set_engines(*c.scene, c.pairs);
    c.scene->set_dt(pr.scene->dt());
  }
  return c;
}

}  // namespace densus::bench
