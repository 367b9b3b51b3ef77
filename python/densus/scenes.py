"""Standard scenes and the run driver shared by the scripts in scripts/.

A run writes `<out>.h5` (H5MD) and keeps `<out>.checkpoint.h5` up to date, so an interrupted
run is resumed from its last checkpoint with the same command plus --resume.
"""
import math
import os
import sys

from . import _densus as core
from . import output as run_output
from . import parameters as table
from .progress import Progress, ProgressOperation


def _check(name, value, ok, allowed):
    if not ok:
        raise ValueError(f"{name} = {value!r} is invalid: must be {allowed}")


def _finite_positive(name, value):
    _check(name, value, isinstance(value, (int, float)) and math.isfinite(value) and value > 0,
           "a finite number > 0")


# The model is for St << 1 (SPEC §1; warned above 0.01): at St = rho gammadot a^2 / eta > 1
# inertia dominates the lubrication it is built on, and the time step no longer resolves it.
MAX_STOKES = 1.0
# An overridden time step at most this many times the automatic (stability-limited) one: the
# implicit squeeze keeps the rheology within a few % up to ~8x (bench/README.md), beyond that
# the contact springs are not resolved and runs blow up or give wrong stresses.
MAX_DT_FACTOR = 20.0
# Runs longer than this are refused as a typo in --strain (1e12 steps of one particle take
# days; a step count this large also loses the step's resolution in the float64 time).
MAX_STEPS = 10 ** 12


def _max_rate(name, value, rate):
    _check(name, value, rate <= MAX_STOKES,
           f"such that the largest shear rate {rate:.3g} <= {MAX_STOKES:g} (Stokes number "
           "rho gammadot a^2 / eta <= 1: the model is for St << 1, SPEC §1)")


def _number(name, value):
    # The engine checks the range; a string or None would end in pybind's overload dump.
    _check(name, value, isinstance(value, (int, float)) and not isinstance(value, bool),
           "a number")


# The periodic flows; the wall-bounded ones (couette, channel, tabulated_walls) are built by
# wall_scene (wall_scenes.py), which needs the wall planes.
FLOWS = tuple(f for f in table.choices("flow") if f in ("simple_shear", "sinusoidal", "tabulated"))


def make_flow(name, ly, shear_rate=None, kappa=None, profile=None):
    """Periodic flow by name: simple_shear (shear_rate), sinusoidal (kappa) or tabulated
    (profile)."""
    if name == "simple_shear":
        return core.SimpleShear(shear_rate, ly)
    if name == "sinusoidal":
        return core.Sinusoidal(kappa, ly)
    if name == "tabulated":
        return core.TabulatedFlow(list(profile), ly)
    raise ValueError(f"flow = {name!r} is invalid: must be one of {', '.join(FLOWS)}")


INTEGRATORS = table.choices("integrator")
DEFAULT_INTEGRATOR = table.default("integrator")
# Steps between spatial sorts of the particles (Scene.sort_every; LAMMPS' atom_modify sort
# default): keeps neighbours close in memory over long runs. Run files are in id order.
DEFAULT_SORT_EVERY = table.default("sort_every")

# Relaxation strain of the pressure loop: at least 4x the strain over which the suspension's
# stress answers a change of phi (~0.1-0.25 near jamming), so that the loop does not ring
# (docs/pressure_control.md).
DEFAULT_BAROSTAT_STRAIN = table.default("barostat_strain")
PRESSURE_MEASURES = table.choices("pressure_measure")
# The model constants of the Python API (k_n = k_t: the engine's contact stiffness).
K_N = K_T = core.CONTACT_STIFFNESS
H_C, H_OUT, SKIN = (table.default(k) for k in ("h_c", "h_out", "skin"))


def _suspension(packing, flow, mu_p, log_term, k_n, k_t, h_c, h_out, skin, dt,
                integrator=DEFAULT_INTEGRATOR, ambient_strain=False,
                sort_every=DEFAULT_SORT_EVERY, add_first=None):
    """Scene of the packing's spheres in `flow`, starting with the streaming velocity.

    integrator: how the stiff squeeze lubrication is integrated (SPEC §4): "implicit"
    (backward Euler by pairwise Gauss-Seidel, LubricationSplitting), "shardlow" (exact
    pairwise splitting) or "explicit" (velocity Verlet on every force; dt ~6x smaller), the
    scene's SplitIntegrator."""
    table.check("mu_p", mu_p)
    table.check("integrator", integrator)
    table.check("sort_every", sort_every)
    scene = core.Scene(packing.box, flow)
    scene.sort_every = sort_every
    if add_first is not None:
        add_first(scene)  # particles before the packing's (the wall layer of rods in a gap)
    rods = isinstance(packing, core.RodPacking)
    if rods:
        # Rigid rods (SPEC §3.4), at the streaming velocity and rotation of their centres.
        packing.add_to_scene(scene)
        ys = scene.bodies.x[:, 1]
        scene.set_body_velocities([[flow.ux(y), 0.0, 0.0] for y in ys],
                                  [[0.0, 0.0, -0.5 * flow.dux_dy(y)] for y in ys])
    else:
        for x, a, s in zip(packing.x, packing.radius, packing.species):
            scene.particles.add(x, a, 1.0, s)
        # Start from the streaming flow: shortens the transient, changes nothing in steady state.
        p = scene.particles
        y = p.x[:, 1]
        p.v[:, 0] = [flow.ux(yy) for yy in y]
        p.w[:, 2] = [-0.5 * flow.dux_dy(yy) for yy in y]
    lub = core.Lubrication(h_c=h_c, h_out=h_out, log_term=log_term,
                           ambient_strain=bool(ambient_strain))
    pairs = core.PairForces(lub, core.HookeanContact(k_n=k_n, k_t=k_t, mu_p=mu_p), skin)
    scene.forces = [pairs, core.StokesDrag()]
    # One integrator: the squeeze split off and solved (implicit, shardlow) or not (explicit),
    # velocity Verlet, and the rigid-body update when the scene has rods.
    squeeze = None
    if integrator != "explicit":
        squeeze = core.LubricationSplitting(pairs, scheme=integrator)
    scene.integrator = core.SplitIntegrator(squeeze)
    limits = scene.choose_time_step()
    if dt is not None:
        auto = scene.dt
        scene.dt = dt  # the engine refuses dt <= 0 and non-finite values
        _check("dt", dt, dt <= MAX_DT_FACTOR * auto,
               f"in (0, {MAX_DT_FACTOR * auto:.3g}]: at most {MAX_DT_FACTOR:g} x the automatic "
               f"{limits.limiting}-limited step {auto:.3g}")
    lx, ly, lz = packing.box.edges
    parameters = dict(
        flow=flow.name, phi=float(packing.phi), mu_p=float(mu_p), k_n=float(k_n),
        k_t=float(k_t), h_c=float(h_c), h_out=float(h_out), log_term=bool(log_term),
        Lx=lx, Ly=ly, Lz=lz, radius_small=core.RADIUS_SMALL,
        radius_large=core.RADIUS_SMALL * core.SIZE_RATIO, skin=float(skin),
        dt_limit_contact=limits.contact, dt_limit_lubrication=limits.lubrication,
        dt_limit_drag=limits.drag, dt_limiting=limits.limiting,
        packing_min_gap=float(packing.min_gap), max_shear_rate=flow.max_shear_rate,
        integrator=integrator, ambient_strain=bool(ambient_strain),
        sort_every=int(sort_every),
    )
    if rods:
        parameters.update(rods=True, aspect_ratio=float(packing.shape.aspect_ratio),
                          n_s=int(packing.shape.n_s), spacing=float(packing.shape.spacing),
                          n_bodies=len(scene.bodies), radius_large=core.RADIUS_SMALL)
    return scene, pairs, parameters


def shear_scene(phi, mu_p, shear_rate=None, n=None, box=None, aspect=(1.0, 1.0, 1.0), seed=1,
                log_term=True, k_n=K_N, k_t=K_T, h_c=H_C, h_out=H_OUT, skin=SKIN,
                dt=None, packing=None, rods=False, aspect_ratio=2.0,
                integrator=DEFAULT_INTEGRATOR, ambient_strain=False,
                sort_every=DEFAULT_SORT_EVERY, pressure=None, viscous_number=None,
                pressure_measure="normal_stress", barostat_strain=DEFAULT_BAROSTAT_STRAIN):
    """Bidisperse frictional spheres in homogeneous simple shear (SPEC §1-5); with
    rods=True, rigid rods of aspect_ratio (1.5, 2, 3, ...: n_s = 2 AR - 1 spheres of radius a
    at spacing a, SPEC §3.4; the paper's rods are frictionless, mu_p = 0).

    Give n (spheres, or rods with rods=True; with a box aspect, e.g. (1, 5, 1) for the
    paper's 20 x 100 x 20 shape) or box.

    pressure: imposes the particle normal stress -sigma_yy (pressure_measure "normal_stress",
    the default) or P (pressure_measure "pressure") instead of the volume: the box height
    follows it (PressureControl, docs/pressure_control.md) and phi only sets the start. Give
    shear_rate, or viscous_number J, which sets shear_rate = J pressure / eta. The loop relaxes
    in about barostat_strain strain units.
    Returns (scene, pairs, parameters): pairs is the PairForces engine (the scene holds its
    contact springs and squeeze impulses, so checkpoints need the scene only), parameters
    every run parameter, for the output file.
    """
    control = _pressure_control(pressure, viscous_number, shear_rate, pressure_measure,
                                barostat_strain, k_n)
    if control is not None:
        shear_rate = control["shear_rate"]
    table.check("shear_rate", shear_rate)
    _max_rate("shear_rate", shear_rate, shear_rate)
    _number("phi", phi)
    if packing is None and rods and phi > core.MAX_ROD_PACKING_PHI:
        packing = dense_packing(phi, mu_p, rods=True, n=n, box=box, aspect=aspect, seed=seed,
                                aspect_ratio=aspect_ratio, log_term=log_term, k_n=k_n, k_t=k_t,
                                h_c=h_c, h_out=h_out, skin=skin, integrator=integrator)
    if packing is None and rods:
        packing = core.rod_packing(phi=phi, n_rods=n, box=box, aspect_ratio=aspect_ratio,
                                   aspect=list(aspect), seed=seed)
    if packing is None:
        packing = core.random_packing(phi=phi, n=n, box=box, aspect=list(aspect), seed=seed)
    flow = core.SimpleShear(shear_rate, packing.box.edges[1])
    scene, pairs, parameters = _suspension(packing, flow, mu_p, log_term, k_n, k_t, h_c, h_out,
                                           skin, dt, integrator, ambient_strain, sort_every)
    parameters.update(shear_rate=float(shear_rate), kappa=0.0, phi_target=float(phi),
                      seed=int(seed))
    if control is not None:
        barostat = core.PressureControl(
            control["pressure"], relaxation_time=barostat_strain / shear_rate,
            stiffness=control["stiffness"], measure=pressure_measure)
        scene.updaters = scene.updaters + [barostat]
        parameters.update(pressure_control=True, pressure_target=float(control["pressure"]),
                          pressure_measure=pressure_measure,
                          viscous_number_target=float(control["viscous_number"]),
                          barostat_strain=float(barostat_strain),
                          barostat_stiffness=float(control["stiffness"]))
    return scene, pairs, table.record(parameters)


# The contacts stay stiff (overlap ~ P a / k_n, SPEC §1's hard-sphere limit) up to this
# imposed stress; SanityCheck stops a run at overlaps of 0.1 a'.
MAX_PRESSURE_OVER_KN = 0.05
# J below this needs more than 1e6 time units per strain unit at P ~ 1 and is jammed for
# every practical purpose; J above 1 is the dilute, inertia-free limit of no interest here.
VISCOUS_NUMBER_RANGE = table.declared("viscous_number_target")["range"][:2]
MAX_BAROSTAT_STRAIN = table.declared("barostat_strain")["range"][1]


def _pressure_control(pressure, viscous_number, shear_rate, measure, barostat_strain, k_n):
    """The pressure loop's settings, or None for a volume-imposed run; checks the options."""
    if pressure is None:
        if viscous_number is not None:
            raise ValueError(f"viscous_number = {viscous_number!r} needs pressure: J sets the "
                             "shear rate from the imposed pressure (give --pressure)")
        return None
    _check("pressure", pressure, isinstance(pressure, (int, float)) and math.isfinite(pressure)
           and 0 < pressure <= MAX_PRESSURE_OVER_KN * k_n,
           f"in (0, {MAX_PRESSURE_OVER_KN * k_n:g}] (at most {MAX_PRESSURE_OVER_KN:g} k_n / a, "
           "so that overlaps ~ P a / k_n stay small)")
    table.check("pressure_measure", measure)
    table.check("barostat_strain", barostat_strain)
    eta = 1.0
    if viscous_number is not None:
        table.check("viscous_number_target", viscous_number, "viscous_number")
        if shear_rate is not None:
            raise ValueError("give shear_rate or viscous_number with pressure, not both "
                             "(J = eta gammadot / P sets the shear rate)")
        shear_rate = viscous_number * pressure / eta
    table.check("shear_rate", shear_rate)
    j = eta * shear_rate / pressure
    return dict(pressure=float(pressure), shear_rate=float(shear_rate), viscous_number=j,
                stiffness=core.PressureControl.stiffness_at(j))


def kolmogorov_scene(phi, mu_p, kappa, box, seed=1, log_term=True, k_n=K_N, k_t=K_T,
                     h_c=H_C, h_out=H_OUT, skin=SKIN, dt=None, profile=None, packing=None,
                     rods=False, aspect_ratio=2.0, integrator=DEFAULT_INTEGRATOR,
                     ambient_strain=False, sort_every=DEFAULT_SORT_EVERY):
    """Spheres (or, rods=True, rigid rods of aspect_ratio) in the sinusoidal flow
    U_x = kappa sin(2 pi y / Ly) (fixed periodic box), or in a tabulated periodic profile
    (`profile`: U_x samples at y_k = k Ly / n)."""
    if profile is None:
        table.check("kappa", kappa)
    _number("phi", phi)
    if packing is None and rods and phi > core.MAX_ROD_PACKING_PHI:
        packing = dense_packing(phi, mu_p, rods=True, box=box, seed=seed,
                                aspect_ratio=aspect_ratio, log_term=log_term, k_n=k_n, k_t=k_t,
                                h_c=h_c, h_out=h_out, skin=skin, integrator=integrator)
    if packing is None and rods:
        packing = core.rod_packing(phi=phi, box=list(box), aspect_ratio=aspect_ratio, seed=seed)
    if packing is None:
        packing = core.random_packing(phi=phi, box=list(box), seed=seed)
    ly = packing.box.edges[1]
    flow = core.Sinusoidal(kappa, ly) if profile is None else core.TabulatedFlow(list(profile), ly)
    _max_rate("kappa" if profile is None else "profile", kappa if profile is None else "table",
              flow.max_shear_rate)
    scene, pairs, parameters = _suspension(packing, flow, mu_p, log_term, k_n, k_t, h_c, h_out,
                                           skin, dt, integrator, ambient_strain, sort_every)
    parameters.update(shear_rate=0.0, kappa=float(kappa or 0.0), phi_target=float(phi),
                      seed=int(seed))
    return scene, pairs, table.record(parameters)


# Dense starts (rods above MAX_ROD_PACKING_PHI): pack this far below the packer's limit, then
# compress under shear over (60 AR - 30) strain units per unit of phi (at least one), up to
# MAX_COMPRESSED_ROD_PHI. Measured for 200 frictionless rods compressed from 0.61 to 0.65:
# AR 1.5 at 50 per unit phi ends with a largest overlap of 0.011 a', AR 2 0.025 a'; AR 3
# needed 150 (at 50: 0.103 a', past the 0.1 a' limit; at 150: 0.082 a').
DENSE_START_BELOW = 0.01
MAX_COMPRESSED_ROD_PHI = 0.70


def compression_strain_per_phi(aspect_ratio):
    return 60.0 * aspect_ratio - 30.0


def dense_packing(phi, mu_p, rods, n=None, box=None, aspect=(1.0, 1.0, 1.0), seed=1,
                  aspect_ratio=2.0, log_term=True, k_n=K_N, k_t=K_T, h_c=H_C,
                  h_out=H_OUT, skin=SKIN, integrator=DEFAULT_INTEGRATOR, shear_rate=0.01):
    """A packing at phi beyond the packer's reach: the packer's densest start in a box taller
    by phi / phi_start, sheared and compressed affinely (core.compress_to) to the box that
    holds phi (given box or n and aspect, as for the packer). Returns a Packing or
    RodPacking for shear_scene / kolmogorov_scene (packing=)."""
    if not rods:
        raise ValueError(f"phi = {phi!r} is invalid: must be <= {core.MAX_PACKING_PHI} for "
                         "spheres (the packer's limit; dense starts by compression are for rods)")
    _check("phi", phi, isinstance(phi, (int, float)) and math.isfinite(phi) and
           phi <= MAX_COMPRESSED_ROD_PHI,
           f"<= {MAX_COMPRESSED_ROD_PHI} for rods (above {core.MAX_ROD_PACKING_PHI} the start "
           "is compressed under shear)")
    start = core.MAX_ROD_PACKING_PHI - DENSE_START_BELOW
    r = phi / start
    if box is not None:
        tall = dict(box=[box[0], box[1] * r, box[2]])
    else:
        tall = dict(n=n, aspect=(aspect[0], aspect[1] * r, aspect[2]))
    scene, _, _ = shear_scene(phi=start, mu_p=mu_p, shear_rate=shear_rate, seed=seed, rods=True,
                              aspect_ratio=aspect_ratio, log_term=log_term, k_n=k_n, k_t=k_t,
                              h_c=h_c, h_out=h_out, skin=skin, integrator=integrator, **tall)
    phi0 = scene.observables().phi
    # With a box, end exactly at its height (the packer's phi is that of a whole number of rods).
    target = phi0 * scene.box.edges[1] / box[1] if box is not None else phi
    core.compress_to(scene, target,
                     max(1.0, compression_strain_per_phi(aspect_ratio) * (target - phi0)))
    return core.rod_packing_of(scene)


# Steps between two calls of the progress operation: the progress line (itself throttled to
# one line per few seconds) and Ctrl-C are handled there (a call costs ~10 us, a step of
# N = 40 ~50 us).
_PROGRESS_EVERY = 200


def _every(what, every, total_steps):
    if every > total_steps:
        return f"{what} at the first and last step only (every {every} > {total_steps} steps)"
    return f"{what} every {every} steps"


def output_plan(total_steps, snapshot_every, observable_every, checkpoint_every):
    """One line saying what a run of total_steps writes, for the start line."""
    ckpt = (f"checkpoints every {checkpoint_every} steps and at the end"
            if checkpoint_every <= total_steps else
            f"a checkpoint at the end only (every {checkpoint_every} > {total_steps} steps)")
    return ", ".join([_every("snapshots", snapshot_every, total_steps),
                      _every("observables", observable_every, total_steps), ckpt]) + \
        "; the last step is always written"


def run(scene, pairs, parameters, out, strain, snapshot_every, observable_every=None,
        checkpoint_every=None, resume=False, quiet=False, compress=False, profile_every=None,
        profile_bin_width=1.0, profile_delta=0.1, precision="float64"):
    """Runs to total `strain` (max shear rate x time), writing `out` as H5MD (closed at the
    end; compress: lossless deflate of the per-particle series; precision: float32 or float64
    per-particle series). In-run profile sums every `profile_every` steps (densus.output;
    None: 0.01 strain, 0: none) in bins of profile_bin_width with the du window
    profile_delta. `pairs` is not used (the scene holds the per-pair state); it stays in the
    signature for the scripts that pass it."""
    _finite_positive("strain", strain)
    rate = scene.flow.max_shear_rate
    _finite_positive("max shear rate of the flow", rate)
    total_steps = int(math.ceil(strain / (rate * scene.dt)))
    _check("strain", strain, total_steps <= MAX_STEPS,
           f"at most {MAX_STEPS * rate * scene.dt:.3g} here ({MAX_STEPS:.0e} steps of dt "
           f"{scene.dt:.3g} at the largest shear rate {rate:.3g}); this one would take "
           f"{total_steps:.3g} steps")
    _check("total steps (strain / (rate dt))", total_steps, total_steps >= 1, ">= 1")
    _check("snapshot_every", snapshot_every, snapshot_every >= 1, ">= 1 step")
    # The run length follows from `strain` alone; the output intervals only say what is
    # written on the way. The writer also samples the last step, so the file always ends with
    # the state at the full strain.
    # Defaults that do not vanish with a long snapshot interval, so that a run asked for few
    # or no snapshots still has its rheology as a time series and can be resumed.
    # Observables: ten per snapshot, and at least one per 0.001 strain.
    observable_every = observable_every or min(max(1, snapshot_every // 10),
                                               max(1, int(round(0.001 / (rate * scene.dt)))))
    # Checkpoints: every ten snapshots, and at least one per 0.1 strain.
    checkpoint_every = checkpoint_every or min(snapshot_every * 10,
                                               max(1, int(round(0.1 / (rate * scene.dt)))))
    profile_every = run_output.profile_interval(profile_every, rate, scene.dt)
    outputs = run_output.recorded(profile_every, profile_bin_width, profile_delta, precision)
    parameters = dict(parameters, total_strain=float(strain), total_steps=total_steps,
                      checkpoint_every=int(checkpoint_every), command=" ".join(sys.argv),
                      **outputs)
    ckpt = out + ".checkpoint.h5"
    if resume and not os.path.exists(ckpt):
        # Killed before its first checkpoint: nothing to continue, so start over (a job
        # script can always add --resume).
        print(f"--resume: no checkpoint {ckpt} yet: starting the run from step 0",
              file=sys.stderr)
        resume = False
    if resume:
        from .resume_check import check_same_run, restore_newest
        check_same_run(out, dict(parameters, dt=scene.dt, snapshot_every=int(snapshot_every),
                                 observable_every=int(observable_every)))
        restore_newest(scene, ckpt)
    writer = core.H5MDWriter(scene, out, snapshot_every, observable_every, parameters,
                             resume=resume, compress=compress, live=True,
                             last_step=total_steps, **run_output.writer_options(outputs))
    # The blow-up check sees this step's forces before anything is written; both run as the
    # scene's operations, after the step's forces (squeeze impulses included) and before the
    # state advances.
    # Above St = 0.01 (warned below) inertia legitimately drives overlaps past 0.1 a'.
    st_nominal = scene.rho * rate / scene.eta
    check = core.SanityCheck(max_overlap=0.1 if st_nominal <= 0.01 else 0.2,
                             check_overlaps=True)
    scene.add_operation(check, core.Periodic(1))
    scene.add_operation(writer, writer.trigger)
    sampler = run_output.add_sampler(scene, writer)
    # Checkpoints and the progress line see complete steps. Checkpoints at multiples of
    # checkpoint_every steps done and after the last step (steps 0..total_steps are all
    # evaluated, so the file ends with the state at the full strain).
    checkpoint = core.CheckpointWriter(ckpt)
    scene.add_after_step(checkpoint, core.Or([core.Periodic(checkpoint_every),
                                              core.On(total_steps + 1)]))
    progress = Progress(total_steps, first_step=scene.step)
    shown = ProgressOperation(None if quiet else progress)
    scene.add_after_step(shown, core.Periodic(_PROGRESS_EVERY))

    def leave():  # the run's operations leave with it (the writer with its closed file)
        for op in (check, writer, sampler, checkpoint, shown):
            if op is not None:
                scene.remove_operation(op)
    st = scene.rho * rate / scene.eta  # SPEC §1: St = rho gammadot a^2 / eta with a = 1
    if st > 0.01 and not quiet:
        print(f"warning: Stokes number {st:.3g} > 0.01: not in the rate-independent regime "
              "(SPEC §1); lower the shear rate", file=sys.stderr)
    if not quiet:
        lim = scene.time_step_limits()
        print(f"densus {core.__version__}: {len(scene.particles)} particles, box "
              f"{' x '.join(f'{e:.2f}' for e in scene.box.edges)}, phi {parameters['phi']:.4f}, "
              f"dt {scene.dt:.3g} ({lim.limiting}-limited; limits contact {lim.contact:.3g}, "
              f"lubrication {lim.lubrication:.3g}, drag {lim.drag:.3g}), {total_steps} steps",
              file=sys.stderr)
        print("output: " + output_plan(total_steps, snapshot_every, observable_every,
                                       checkpoint_every) + "; " +
              run_output.plan(profile_every, writer, precision, total_steps), file=sys.stderr)
    try:
        if scene.step <= total_steps:
            scene.run(total_steps + 1 - scene.step)
    except BaseException as e:
        leave()
        writer.close(complete=False)  # still "running": never mistaken for a result
        if isinstance(e, KeyboardInterrupt):
            # Raised by the progress operation, between two complete steps.
            last = (f"its last checkpoint is at step {checkpoint.last_step}"
                    if checkpoint.last_step >= 0 else
                    "its checkpoint is that of the run it resumed" if os.path.exists(ckpt) else
                    "it has no checkpoint yet")
            raise KeyboardInterrupt(
                f"interrupted at step {scene.step} of {total_steps}: {out} is kept, marked "
                f"running; {last}: the same command with --resume continues it") from None
        if not isinstance(e, core.BlowUpError):
            raise
        # The bad state, for a look at it; the last checkpoint (good) is left alone.
        diag = out + ".blowup.h5"
        core.save_checkpoint(scene, diag)
        kept = f"the last good checkpoint {ckpt} is kept" if os.path.exists(ckpt) else \
            "there is no checkpoint yet"
        raise core.BlowUpError(f"{e}. State of that step written to {diag}; {kept}") from None
    if not quiet:
        progress.close(scene)
    leave()
    writer.close()
    from .xdmf import write_xdmf
    write_xdmf(out)  # ParaView / VisIt sidecar: <out minus .h5>.xdmf
    return writer


# Wall-bounded scenes (plane Couette, channel): python/densus/wall_scenes.py.
from .wall_scenes import channel_scene, couette_scene, wall_scene  # noqa: E402,F401
