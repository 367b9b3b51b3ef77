// The scene: particles + box + flow, and the operations of a step in a fixed structure (as
// HOOMD-blue's Simulation: forces, one integrator, operations on triggers, updaters):
//   force engines -> integrator's pre-observe part -> triggered operations (observers)
//   -> integrator's advance -> updaters (the box) -> after-step operations (checkpoints,
//   progress), which see the step complete.
#pragma once

#include <memory>
#include <vector>

#include "core/box.hpp"
#include "core/engine.hpp"
#include "core/flow.hpp"
#include "core/integrator.hpp"
#include "core/pair_state.hpp"
#include "core/particles.hpp"
#include "core/rigid_bodies.hpp"
#include "core/trigger.hpp"

namespace densus {

// Sums the pair loop leaves behind each step: W = sum over pairs of r_ij (x) F_ij (F_ij the
// force on j), so that the bulk stress is sigma = -W / V (SPEC §5).
struct PairSums {
  Mat3 virial_contact = Mat3::Zero();
  Mat3 virial_lubrication = Mat3::Zero();
  Index contacts = 0;
  // Total Stokes drag on the suspension (scenes with walls only: StokesDrag fills it).
  Vec3 drag_force = Vec3::Zero();
  void clear() { *this = PairSums{}; }
};

struct Observables {
  Mat3 stress, stress_contact, stress_lubrication;  // bulk sigma (tension positive)
  double pressure = 0;                              // P = -tr(sigma)/3
  double shear_stress = 0;                          // sigma_xy
  double mu = 0;                                    // sigma_xy / P
  double viscous_number = 0;  // J = eta |gammadot| / P (gammadot: the flow's max shear rate)
  double contact_number = 0;  // 2 contacts / N
  double max_stokes = 0;      // rho gammadot_max a_max^2 / eta
  double strain = 0;          // gammadot_max * t
  double phi = 0;             // solid volume fraction (rods: union volume of their members)
  double box_height = 0;      // Ly (changes under pressure control)
  // Scenes with walls (docs/walls.md): the force on each wall (the sum of the step's forces
  // on its particles: contacts, lubrication, squeeze impulses / dt; walls get no drag), the
  // total drag on the suspension, and the wall area Lx Lz. Zero without walls.
  Vec3 wall_force_bottom = Vec3::Zero(), wall_force_top = Vec3::Zero();
  Vec3 drag_force = Vec3::Zero();
  double wall_area = 0;
};

// An operation of the scene (an observer: writer, check) and when it runs.
struct Operation {
  std::shared_ptr<Engine> engine;
  std::shared_ptr<Trigger> trigger;
};

class Scene {
 public:
  Scene(Box box, std::shared_ptr<Flow> flow, double eta = 1.0, double rho = 1.0);

  Particles particles;
  RigidBodies bodies;  // rods; their members are entries of `particles` (body >= 0)
  Box box;
  PairSums sums;  // of the last step

  // The step's structure. Force engines add to the force and torque arrays, in this order.
  std::vector<std::shared_ptr<Engine>> forces;
  // Observers (writers, checks): run after the integrator's pre-observe part, when their
  // trigger fires for the step, so they see the step's forces complete (squeeze impulses / dt
  // included) and the state before it is advanced.
  std::vector<Operation> operations;
  // Run after the integrator's advance: changes of the box that follow the step's stress
  // (PressureControl). A scene with updaters has a box that changes.
  std::vector<std::shared_ptr<Engine>> updaters;
  // Run when the step is complete (clock advanced): checkpoints, progress. Their trigger
  // tests the number of steps done, step() after the step, so that a checkpoint taken at
  // step() = s is the state a resumed run starts step s from.
  std::vector<Operation> after_step;
  // The integrator (none: the state is not advanced, forces are only evaluated). Setting it
  // attaches it (Integrator::attach).
  void set_integrator(std::shared_ptr<Integrator> integrator);
  const std::shared_ptr<Integrator>& integrator() const { return integrator_; }
  void add_operation(std::shared_ptr<Engine> engine,
                     std::shared_ptr<Trigger> trigger = std::make_shared<PeriodicTrigger>());
  void add_after_step(std::shared_ptr<Engine> engine,
                      std::shared_ptr<Trigger> trigger = std::make_shared<PeriodicTrigger>());
  // Removes the operations of `engine` (observers and after-step); false if it had none.
  bool remove_operation(const std::shared_ptr<Engine>& engine);
  // Every engine in the order of a step (forces, pre-observe sub-steps, operations, advance
  // sub-steps, updaters, after-step operations), whatever the triggers.
  std::vector<std::shared_ptr<Engine>> engines() const;

  // The per-pair state (neighbour list, contact springs, squeeze impulses; core/pair_state.hpp)
  // is the scene's: a copy of the scene copies it, and a checkpoint needs nothing else.
  PairState& pair_state() { return *pair_state_.p; }
  const PairState& pair_state() const { return *pair_state_.p; }
  // The same object, for engines that refer to the state of the scene they last ran on. It
  // keeps its address when the scene is moved.
  std::shared_ptr<PairState> pair_state_ptr() const { return pair_state_.p; }
  // Lets the integrator and every engine take their part of the scene's state before a step
  // (Integrator::attach, Engine::attach); restore_checkpoint calls it before it puts the
  // per-pair state back.
  void attach_engines();

  const Flow& flow() const { return *flow_; }
  std::shared_ptr<Flow> flow_ptr() const { return flow_; }
  double eta() const { return eta_; }
  double rho() const { return rho_; }
  double dt() const { return dt_; }
  void set_dt(double dt);
  double time() const { return time_; }
  Index step() const { return step_; }
  void set_clock(Index step, double time) {
    step_ = step;
    time_ = time;
  }
  bool particle_stress_requested() const { return want_stress_; }

  // Reorders the particles (new index k <- old order[k]; rigid-body members must stay
  // contiguous and in order), relabels the per-pair state and tells every engine. Particles::id
  // follows the particles.
  void reorder(const std::vector<Index>& order);
  // Sorts the particles in spatial order (core/spatial_order.hpp) now.
  void sort_particles();
  // Sort at the start of every step that is a multiple of `steps` (0 = never, the default,
  // so that indices stay those of Particles::add; the scene scripts sort every 1000 steps,
  // as LAMMPS does). The schedule depends on the step only, so a run resumed from a
  // checkpoint (which stores the order) continues exactly.
  void set_sort_every(Index steps);
  Index sort_every() const { return sort_every_; }

  // Limits of every engine; choose_time_step() attaches them, sets dt to the smallest and
  // returns them.
  TimeStepLimits time_step_limits() const;
  TimeStepLimits choose_time_step();

  void run(Index steps);
  Observables observables() const;
  // Solid volume: spheres' volumes plus the rods' union volumes.
  double solid_volume() const;

  // Sets the box height Ly (pressure control). move_particles: the particles follow the box
  // affinely, y -> y Ly'/Ly (rods: their centres of mass, the members rigidly with them), and
  // every x velocity keeps its difference from the streaming flow, u_x -> u_x + U'(y') - U(y),
  // so that the suspension is compressed as a whole, not at the boundary; the flow and the
  // Lees-Edwards velocity follow the new height. Without move_particles only the box and the
  // flow change (restoring a checkpoint, whose positions follow).
  void set_box_height(double ly, bool move_particles = true);

  // Wall seconds spent in each engine (same order as engines()) since the last
  // reset_timing(), as LAMMPS' timing breakdown: where a run's time goes. A structure
  // changed since gets fresh zeros.
  const std::vector<double>& engine_seconds() const { return engine_seconds_; }
  void reset_timing() { engine_seconds_.assign(engines().size(), 0.0); }

 private:
  void step_once();
  // Throws unless at most one engine holds the per-pair state (Engine::holds_pair_state).
  void check_one_pair_engine() const;
  // On the heap so that engines can hold on to it; copies of the scene get their own.
  struct OwnedPairState {
    std::shared_ptr<PairState> p = std::make_shared<PairState>();
    OwnedPairState() = default;
    OwnedPairState(const OwnedPairState& o) : p(std::make_shared<PairState>(*o.p)) {}
    OwnedPairState& operator=(const OwnedPairState& o) {
      if (this != &o) p = std::make_shared<PairState>(*o.p);
      return *this;
    }
    OwnedPairState(OwnedPairState&&) = default;
    OwnedPairState& operator=(OwnedPairState&&) = default;
  };
  OwnedPairState pair_state_;
  std::shared_ptr<Integrator> integrator_;
  std::shared_ptr<Flow> flow_;
  double eta_, rho_;
  double dt_ = 0;
  double time_ = 0;
  Index step_ = 0;
  bool want_stress_ = false;
  Index sort_every_ = 0;
  std::vector<double> engine_seconds_;
};

}  // namespace densus
