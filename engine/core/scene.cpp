#include "core/scene.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/errors.hpp"
#include "core/spatial_order.hpp"

namespace densus {

double TimeStepLimits::chosen() const { return std::min({contact, lubrication, drag}); }

std::string TimeStepLimits::limiting() const {
  const double c = chosen();
  if (c == lubrication) return "lubrication";
  if (c == contact) return "contact";
  return "drag";
}

Scene::Scene(Box b, std::shared_ptr<Flow> flow, double eta, double rho)
    : box(std::move(b)), flow_(std::move(flow)), eta_(eta), rho_(rho) {
  if (!flow_) throw InputError("flow must be given (simple_shear, sinusoidal or tabulated)");
  require_positive("eta", eta);
  require_positive("rho", rho);
  box.set_le_velocity(flow_->lees_edwards_velocity());
}

void Scene::set_dt(double dt) {
  require(std::isfinite(dt) && dt > 0, "dt", dt, "finite and > 0");
  dt_ = dt;
}

void Scene::set_integrator(std::shared_ptr<Integrator> integrator) {
  integrator_ = std::move(integrator);
  if (integrator_) integrator_->attach(*this);
}

void Scene::add_operation(std::shared_ptr<Engine> engine, std::shared_ptr<Trigger> trigger) {
  if (!engine) throw InputError("add_operation: the engine must be given");
  if (!trigger) throw InputError("add_operation: the trigger must be given");
  operations.push_back(Operation{std::move(engine), std::move(trigger)});
}

void Scene::add_after_step(std::shared_ptr<Engine> engine, std::shared_ptr<Trigger> trigger) {
  if (!engine) throw InputError("add_after_step: the engine must be given");
  if (!trigger) throw InputError("add_after_step: the trigger must be given");
  after_step.push_back(Operation{std::move(engine), std::move(trigger)});
}

bool Scene::remove_operation(const std::shared_ptr<Engine>& engine) {
  const auto old = operations.size();
  const auto old_after = after_step.size();
  std::erase_if(operations, [&](const Operation& o) { return o.engine == engine; });
  std::erase_if(after_step, [&](const Operation& o) { return o.engine == engine; });
  return operations.size() != old || after_step.size() != old_after;
}

std::vector<std::shared_ptr<Engine>> Scene::engines() const {
  std::vector<std::shared_ptr<Engine>> all(forces);
  if (integrator_)
    for (auto& e : integrator_->pre_observe_steps(*this)) all.push_back(std::move(e));
  for (const auto& o : operations) all.push_back(o.engine);
  if (integrator_)
    for (auto& e : integrator_->advance_steps(*this)) all.push_back(std::move(e));
  all.insert(all.end(), updaters.begin(), updaters.end());
  for (const auto& o : after_step) all.push_back(o.engine);
  return all;
}

TimeStepLimits Scene::time_step_limits() const {
  TimeStepLimits lim;
  for (const auto& e : engines()) e->add_time_step_limits(*this, lim);
  return lim;
}

TimeStepLimits Scene::choose_time_step() {
  attach_engines();
  const TimeStepLimits lim = time_step_limits();
  if (!std::isfinite(lim.chosen()))
    throw InputError("no engine limits the time step: add force engines before choosing dt");
  set_dt(lim.chosen());
  return lim;
}

void Scene::run(Index steps) {
  require(steps > 0, "steps", static_cast<double>(steps), ">= 1");
  if (dt_ <= 0) throw InputError("dt is not set: call choose_time_step() or set dt > 0");
  if (particles.size() == 0) throw InputError("the scene has no particles");
  check_one_pair_engine();
  for (Index s = 0; s < steps; ++s) step_once();
}

void Scene::set_sort_every(Index steps) {
  require(steps >= 0, "sort_every", static_cast<double>(steps),
          ">= 0 steps (0 = never sort the particles)");
  sort_every_ = steps;
}

void Scene::reorder(const std::vector<Index>& order) {
  const Index n = particles.size();
  if (static_cast<Index>(order.size()) != n)
    throw InputError("particle order has " + std::to_string(order.size()) +
                     " entries, the scene has " + std::to_string(n) + " particles");
  // Check everything before changing anything, so that a bad order leaves the scene intact.
  std::vector<Index> new_index(static_cast<std::size_t>(n), -1);
  for (Index k = 0; k < n; ++k) {
    const Index old = order[static_cast<std::size_t>(k)];
    if (old < 0 || old >= n || new_index[static_cast<std::size_t>(old)] >= 0)
      throw InputError("particle order is not a permutation of 0.." + std::to_string(n - 1));
    new_index[static_cast<std::size_t>(old)] = k;
  }
  std::vector<Index> first(static_cast<std::size_t>(bodies.size()));
  for (Index b = 0; b < bodies.size(); ++b) {
    first[b] = new_index[static_cast<std::size_t>(bodies.first[b])];
    for (Index k = 1; k < bodies.count[b]; ++k)
      if (new_index[static_cast<std::size_t>(bodies.first[b] + k)] != first[b] + k)
        throw InputError("particle order splits the members of rigid body " + std::to_string(b) +
                         ": members must stay contiguous and in order");
  }
  particles.permute(order);
  for (Index b = 0; b < bodies.size(); ++b) bodies.first[b] = first[b];
  pair_state_.p->list().permute(new_index);
  for (const auto& e : engines()) e->reorder_particles(new_index);
}

void Scene::check_one_pair_engine() const {
  std::string names;
  int count = 0;
  for (const auto& e : engines())
    if (e->holds_pair_state()) {
      names += (count++ ? ", " : "") + e->name();
    }
  if (count > 1)
    throw InputError("the scene has " + std::to_string(count) + " pair engines (" + names +
                     "): the per-pair state (neighbour list, contact springs, squeeze "
                     "impulses) is the scene's and one pair engine fills it; put every pair law "
                     "into one engine (PairLawEngine<Laws...>, docs/pair_laws.md)");
}

void Scene::attach_engines() {
  if (integrator_) integrator_->attach(*this);
  for (const auto& e : engines()) e->attach(*this);
}

void Scene::sort_particles() {
  if (particles.size() > 0) reorder(spatial_order(particles, bodies, box));
}

void Scene::step_once() {
  if (sort_every_ > 0 && step_ % sort_every_ == 0) sort_particles();
  if (integrator_) integrator_->attach(*this);
  // The step's engines in order; operations whose trigger does not fire this step are null.
  std::vector<std::shared_ptr<Engine>> steps(forces);
  if (integrator_)
    for (auto& e : integrator_->pre_observe_steps(*this)) steps.push_back(std::move(e));
  for (const auto& o : operations) steps.push_back((*o.trigger)(step_) ? o.engine : nullptr);
  if (integrator_)
    for (auto& e : integrator_->advance_steps(*this)) steps.push_back(std::move(e));
  steps.insert(steps.end(), updaters.begin(), updaters.end());
  want_stress_ = std::any_of(steps.begin(), steps.end(),
                             [&](const auto& e) { return e && e->wants_particle_stress(*this); });
  // After-step operations follow in the same timing slots; their triggers are tested once the
  // clock has advanced.
  const std::size_t n_within = steps.size();
  steps.resize(n_within + after_step.size());
  {
    // Cleared by the threads that write them next (the engines' loops split the particles
    // the same way), so that each thread's share of the force arrays stays in its own cache.
    const Index n = particles.size();
    Vec3* f = particles.f.data();
    Vec3* t = particles.t.data();
#pragma omp parallel for schedule(static) if (n >= kMinParallel)
    for (Index i = 0; i < n; ++i) {
      f[i].setZero();
      t[i].setZero();
    }
  }
  if (want_stress_) {
    std::fill(particles.stress_contact.begin(), particles.stress_contact.end(), Mat3::Zero());
    std::fill(particles.stress_lubrication.begin(), particles.stress_lubrication.end(),
              Mat3::Zero());
  }
  sums.clear();
  if (engine_seconds_.size() != steps.size()) engine_seconds_.assign(steps.size(), 0.0);
  using clock = std::chrono::steady_clock;
  auto t0 = clock::now();
  auto run_timed = [&](std::size_t k, Engine& e) {
    e.apply(*this);
    const auto t1 = clock::now();
    engine_seconds_[k] += std::chrono::duration<double>(t1 - t0).count();
    t0 = t1;
  };
  for (std::size_t k = 0; k < n_within; ++k)
    if (steps[k]) run_timed(k, *steps[k]);
  ++step_;
  time_ += dt_;
  if (after_step.empty()) return;
  // A copy: an operation may remove itself (or others) from the scene.
  const std::vector<Operation> after = after_step;
  for (std::size_t k = 0; k < after.size(); ++k)
    if ((*after[k].trigger)(step_)) run_timed(n_within + k, *after[k].engine);
}

Observables Scene::observables() const {
  Observables o;
  const double V = box.volume();
  o.stress_contact = -sums.virial_contact / V;
  o.stress_lubrication = -sums.virial_lubrication / V;
  o.stress = o.stress_contact + o.stress_lubrication;
  o.pressure = -o.stress.trace() / 3;
  o.shear_stress = o.stress(0, 1);
  const double rate = flow_->max_shear_rate();
  o.mu = o.pressure != 0 ? o.shear_stress / o.pressure : 0.0;
  o.viscous_number = o.pressure > 0 ? eta_ * rate / o.pressure : 0.0;
  const Index n = particles.size();
  o.contact_number = n > 0 ? 2.0 * static_cast<double>(sums.contacts) / static_cast<double>(n) : 0;
  double amax = 0;
  for (double a : particles.radius) amax = std::max(amax, a);
  o.max_stokes = rho_ * rate * amax * amax / eta_;
  o.strain = rate * time_;
  o.phi = solid_volume() / V;
  o.box_height = box.edges().y();
  if (particles.has_walls()) {
    for (Index i = 0; i < n; ++i) {
      if (particles.wall[i] == 1) o.wall_force_bottom += particles.f[i];
      if (particles.wall[i] == 2) o.wall_force_top += particles.f[i];
    }
    o.drag_force = sums.drag_force;
    o.wall_area = box.edges().x() * box.edges().z();
  }
  return o;
}

double Scene::solid_volume() const {
  double v = 0;
  const Index n = particles.size();
  for (Index i = 0; i < n; ++i)
    if (particles.body[i] < 0) v += 4.0 / 3.0 * pi * std::pow(particles.radius[i], 3);
  for (double vb : bodies.volume) v += vb;
  return v;
}

void Scene::set_box_height(double ly, bool move_particles) {
  require(std::isfinite(ly) && ly > 0, "box height Ly", ly, "finite and > 0");
  if (particles.has_walls())
    throw InputError(
        "the box height of a scene with walls is fixed (the walls bound the "
        "gap): pressure control needs simple shear without walls");
  const double old = box.edges().y();
  const double s = ly / old;
  flow_->set_height(ly);  // throws, before anything has moved, if the flow cannot follow
  flow_->set_height(old);
  if (move_particles) {
    const Flow& f = *flow_;
    const Index n = particles.size();
    for (Index i = 0; i < n; ++i) {
      if (particles.body[i] >= 0) continue;
      Vec3& x = particles.x[i];
      // The streaming flow at the new position is s U(y) for U = gammadot (y - Ly/2).
      particles.v[i].x() += (s - 1) * f.ux(x.y());
      x.y() *= s;
    }
    for (Index b = 0; b < bodies.size(); ++b) {
      bodies.v[b].x() += (s - 1) * f.ux(bodies.x[b].y());
      bodies.x[b].y() *= s;
    }
  }
  box.set_height(ly);
  flow_->set_height(ly);
  box.set_le_velocity(flow_->lees_edwards_velocity());
  if (move_particles) {
    // Rounding can put y*s at exactly Ly: fold it back as Box::wrap does.
    for (Index i = 0; i < particles.size(); ++i)
      if (particles.body[i] < 0 && particles.x[i].y() >= ly) particles.x[i].y() = 0.0;
    for (Index b = 0; b < bodies.size(); ++b)
      if (bodies.x[b].y() >= ly) bodies.x[b].y() = 0.0;
    bodies.place_all_members(particles, box);
  }
}

}  // namespace densus
