#!/usr/bin/python3
"""densus vs LAMMPS, side by side, in one invocation (bench/README.md).

For each N: a random packing at phi = 0.55 made by densus (same seed), a short densus warm-up
so contacts exist, then the same state is run for the same number of steps by
  * LAMMPS (Debian /usr/bin/lmp, 1 process; gran/hooke/history + lubricate/poly squeeze only
    + fix deform xy erate + nve/sphere, bench/lammps/in.shear), and
  * densus (PairForces squeeze-only + HookeanContact + StokesDrag + VelocityVerlet) on 1 and
    2 OpenMP threads (each in its own process, OMP_NUM_THREADS set before import),
and a table of microseconds per particle-step is printed. With --check (default on) the forces
of one step on the first N's state are compared between the two codes.

    PYTHONPATH=build-bench/python /usr/bin/python3 bench/run_benchmarks.py [--quick]
"""
import argparse
import math
import os
import re
import subprocess
import sys
import tempfile
import time

os.environ.setdefault("OMP_NUM_THREADS", "2")  # warm-ups in this process
import numpy as np  # noqa: E402

import densus  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
LAMMPS_INPUT = os.path.join(HERE, "lammps", "in.shear")
PHI, RATE, MU_P, DT = 0.55, 0.01, 0.2, 2e-4
WARM_RATE = 0.3  # warm-up shear rate (contacts form quickly), then relaxation at RATE


def make_scene(box, radius, species, rate, mu_p=MU_P, integrate=True, integrator="explicit",
               ambient_strain=False):
    """The benchmark's scene. integrator "explicit" runs at LAMMPS' dt (DT); "implicit" or
    "shardlow" (LubricationSplitting) at densus' automatic, contact-limited step.
    ambient_strain: LAMMPS' squeeze form v_n - h n.E.n (bench/README.md difference 1)."""
    scene = densus.Scene(box, densus.SimpleShear(rate, box.edges[1]))
    for a, s in zip(radius, species):
        scene.particles.add([0.0, 0.0, 0.0], float(a), 1.0, int(s))
    pairs = densus.PairForces(densus.Lubrication(log_term=False, ambient_strain=ambient_strain),
                              densus.HookeanContact(mu_p=mu_p))
    scene.forces = [pairs, densus.StokesDrag()]
    if integrate:
        squeeze = None
        if integrator != "explicit":
            squeeze = densus.LubricationSplitting(pairs, scheme=integrator)
        scene.integrator = densus.SplitIntegrator(squeeze)
    elif integrator != "explicit":
        raise ValueError("a split squeeze is solved by the integrator: integrate=True")
    if integrator == "explicit":
        scene.dt = DT
    else:
        scene.choose_time_step()
    return scene, pairs


def prepare(n, seed, warm_steps, relax_steps, workdir):
    """Packing + warm-up; returns the state file names (checkpoint, npz) and info."""
    t0 = time.time()
    pack = densus.random_packing(phi=PHI, n=n, seed=seed)
    t_pack = time.time() - t0
    box = pack.box
    ly = box.edges[1]
    radius = np.array(pack.radius)
    species = np.array(pack.species)
    # Warm-up at WARM_RATE from the streaming flow, then the same pattern slowed to RATE.
    warm, wpairs = make_scene(box, radius, species, WARM_RATE)
    p = warm.particles
    p.x = np.array(pack.x)
    p.v[:, 0] = WARM_RATE * (p.x[:, 1] - 0.5 * ly)
    p.w[:, 2] = -0.5 * WARM_RATE
    if warm_steps:
        warm.run(warm_steps)
    ck_warm = os.path.join(workdir, f"warm{n}.h5")
    densus.save_checkpoint(warm, wpairs, ck_warm)
    scene, pairs = make_scene(box, radius, species, RATE)
    densus.restore_checkpoint(scene, pairs, ck_warm)
    scene.particles.v = scene.particles.v * (RATE / WARM_RATE)
    scene.particles.w = scene.particles.w * (RATE / WARM_RATE)
    if relax_steps:
        scene.run(relax_steps)
    ck = os.path.join(workdir, f"state{n}.h5")
    densus.save_checkpoint(scene, pairs, ck)
    npz = os.path.join(workdir, f"state{n}.npz")
    np.savez(npz, radius=radius, species=species, edges=np.array(box.edges))
    info = dict(pack_s=t_pack, contact_number=scene.observables().contact_number,
                le_offset=scene.box.le_offset, edges=list(box.edges))
    return ck, npz, info, scene


def load_scene(ck, npz, mu_p=MU_P, integrate=True, integrator="explicit", ambient_strain=False):
    """Scene in the saved state with fresh contact springs (as LAMMPS starts)."""
    d = np.load(npz)
    e = d["edges"]
    scene, pairs = make_scene(densus.Box(*e), d["radius"], d["species"], RATE, mu_p, integrate,
                              integrator, ambient_strain)
    densus.restore_checkpoint(scene, None, ck)  # no pairs: springs start at zero
    if integrator != "explicit":
        scene.choose_time_step()  # the checkpoint carries the explicit warm-up's dt
    return scene, pairs


def write_lammps_data(path, scene, dipoles=False, tilt_shift=0.0):
    """The state as a LAMMPS data file (atom_style sphere; with dipoles, hybrid sphere dipole
    with q = 0 and a point dipole mu = a^3 x^ on every sphere). tilt_shift is subtracted from
    densus' offset (a set-up step of the LAMMPS input adds it back)."""
    p = scene.particles
    lx, ly, lz = scene.box.edges
    off = scene.box.le_offset - tilt_shift
    xy = off - lx * round(off / lx)  # the image above sits at +xy in x (LAMMPS triclinic b)
    # densus streams U_x = rate (y - Ly/2); LAMMPS' fix deform streams rate (y - ylo), ylo = 0:
    # the same flow seen from a frame moving at -rate Ly/2 (Galilean shift of all velocities).
    v = np.array(p.v)
    v[:, 0] += RATE * 0.5 * ly
    radius = np.array(p.radius)
    types = np.where(radius > 1.2, 2, 1)
    with open(path, "w") as f:
        f.write(f"densus state ({'hybrid sphere dipole' if dipoles else 'sphere'})\n\n")
        f.write(f"{len(p)} atoms\n2 atom types\n\n")
        f.write(f"0 {lx!r} xlo xhi\n0 {ly!r} ylo yhi\n0 {lz!r} zlo zhi\n{xy!r} 0 0 xy xz yz\n\n")
        if dipoles:
            # hybrid: id type x y z, then sphere's (diameter density), then dipole's (q mux muy muz)
            f.write("Atoms # hybrid\n\n")
            for i, (x, a, t) in enumerate(zip(p.x, radius, types)):
                f.write(f"{i + 1} {t} {x[0]!r} {x[1]!r} {x[2]!r} {2 * a!r} 1 0 {a ** 3!r} 0 0\n")
        else:
            f.write("Atoms # sphere\n\n")
            for i, (x, a, t) in enumerate(zip(p.x, radius, types)):
                f.write(f"{i + 1} {t} {2 * a!r} 1 {x[0]!r} {x[1]!r} {x[2]!r}\n")
        f.write("\nVelocities\n\n")
        for i, (vi, wi) in enumerate(zip(v, p.w)):
            f.write(f"{i + 1} {vi[0]!r} {vi[1]!r} {vi[2]!r} {wi[0]!r} {wi[1]!r} {wi[2]!r}\n")


def run_lammps(lmp, data, steps, workdir, mu_p=MU_P, dump=None):
    cmd = [lmp, "-in", LAMMPS_INPUT, "-log", "none", "-var", "data", data,
           "-var", "steps", str(steps), "-var", "mu_p", repr(mu_p),
           "-var", "rate", repr(RATE), "-var", "dt", repr(DT), "-var", "dump", "0" if dump is None else "1",
           "-var", "dumpfile", dump or "none"]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    out = subprocess.run(cmd, cwd=workdir, env=env, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"LAMMPS failed ({' '.join(cmd)}):\n{out.stdout[-3000:]}\n{out.stderr[-2000:]}")
    m = re.findall(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms",
                  out.stdout)
    if not m:
        sys.exit("could not parse the LAMMPS loop time:\n" + out.stdout[-3000:])
    builds = re.findall(r"Neighbor list builds = (\d+)", out.stdout)
    loop, procs, nsteps, atoms = m[-1]  # the last run is the timed one
    return dict(loop_s=float(loop), procs=int(procs), steps=int(nsteps), atoms=int(atoms),
                builds=int(builds[-1]) if builds else -1)


def run_densus(ck, npz, steps, threads, integrator="explicit"):
    """Times `steps` steps in a fresh process with OMP_NUM_THREADS = threads."""
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    out = subprocess.run([sys.executable, os.path.abspath(__file__), "--worker", ck, npz,
                          str(steps), integrator], env=env, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"densus worker failed:\n{out.stdout}\n{out.stderr}")
    loop_s, builds, z, dt = (float(v) for v in out.stdout.split()[-4:])
    return dict(loop_s=loop_s, builds=int(builds), contact_number=z, dt=dt)


def worker(ck, npz, steps, integrator="explicit"):
    scene, pairs = load_scene(ck, npz, integrator=integrator)
    scene.run(1)  # list build + first forces, like LAMMPS' setup (outside its loop time)
    b0 = pairs.neighbour_builds
    t0 = time.perf_counter()
    if steps > 0:
        scene.run(steps)
    dt = time.perf_counter() - t0
    print(dt, pairs.neighbour_builds - b0, scene.observables().contact_number, scene.dt)


def count_instructions(cmd, toggle, env):
    """Instructions executed inside `toggle` (valgrind --tool=callgrind), as an int."""
    out = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null",
                          "--collect-atstart=no", f"--toggle-collect={toggle}"] + cmd,
                         env=env, capture_output=True, text=True)
    m = re.search(r"Collected : (\d+)", out.stderr)
    if out.returncode != 0 or not m:
        sys.exit(f"callgrind failed ({' '.join(cmd)}):\n{out.stderr[-3000:]}")
    return int(m.group(1))


def instructions_per_particle_step(ck, npz, data, lmp, n, steps):
    """Load-independent comparison: instructions per particle-step of the stepping loops
    (LAMMPS: Verlet::run; densus: Scene::run), from two runs (steps and 0 timed steps) so
    that set-up steps (LAMMPS' pre-steps, densus' first step with its list build) cancel."""
    env1 = dict(os.environ, OMP_NUM_THREADS="1")

    def lammps(s):
        cmd = [lmp, "-in", LAMMPS_INPUT, "-log", "none", "-screen", "none", "-var", "data", data,
               "-var", "steps", str(s), "-var", "mu_p", repr(MU_P), "-var", "rate", repr(RATE),
               "-var", "dt", repr(DT), "-var", "dump", "0", "-var", "dumpfile", "none"]
        return count_instructions(cmd, "LAMMPS_NS::Verlet::run(int)", env1)

    def dens(s):
        cmd = [sys.executable, os.path.abspath(__file__), "--worker", ck, npz, str(s)]
        return count_instructions(cmd, "densus::Scene::run(long)", env1)

    li = (lammps(steps) - lammps(0)) / (steps * n)
    di = (dens(steps) - dens(0)) / (steps * n)
    return li, di


def read_dump(path, n):
    rows = []
    with open(path) as f:
        lines = f.read().splitlines()
    # the frame of step 2 (the first whose forces see the sheared box, see in.shear)
    frame = next(k for k in range(len(lines) - 1)
                 if lines[k] == "ITEM: TIMESTEP" and lines[k + 1].strip() == "2")
    start = frame + next(k for k, l in enumerate(lines[frame:]) if l.startswith("ITEM: ATOMS"))
    for l in lines[start + 1:start + 1 + n]:
        rows.append([float(v) for v in l.split()])
    a = np.array(rows)
    a = a[np.argsort(a[:, 0])]
    return a[:, 1:4], a[:, 4:7]


def lammps_strain_term(scene):
    """Force LAMMPS adds that densus does not. lubricate/poly takes the normal relative
    velocity relative to the imposed strain between the two surface points, which with the
    streaming velocity it subtracts at the centres leaves -h (n.E.n) in the normal relative
    velocity, h = r - a_i - a_j the true gap: the force on i gets
    -zeta(h_eff) h gammadot n_x n_y n for every pair within the outer cut-off
    (bench/README.md)."""
    p = scene.particles
    x = np.array(p.x)
    a = np.array(p.radius)
    lx, ly, lz = scene.box.edges
    off = scene.box.le_offset
    f = np.zeros_like(x)
    for i in range(len(x)):
        d = x - x[i]
        ky = np.rint(d[:, 1] / ly)
        d[:, 1] -= ky * ly
        d[:, 0] -= ky * off
        d[:, 0] -= lx * np.rint(d[:, 0] / lx)
        d[:, 2] -= lz * np.rint(d[:, 2] / lz)
        r = np.linalg.norm(d, axis=1)
        amin = np.minimum(a, a[i])
        sel = (r < a + a[i] + 0.5 * amin) & (r > 0)
        n = d[sel] / r[sel, None]
        h = r[sel] - a[sel] - a[i]
        h_eff = np.maximum(h, 1e-3 * amin[sel])
        ared = a[i] * a[sel] / (a[i] + a[sel])
        coef = -6 * math.pi * ared ** 2 / h_eff * h * RATE * n[:, 0] * n[:, 1]
        f[i] = (coef[:, None] * n).sum(axis=0)
    return f


def compare_forces(ck, npz, lmp, workdir, mu_p):
    scene, _ = load_scene(ck, npz, mu_p=mu_p, integrate=False)
    data = os.path.join(workdir, "check.data")
    write_lammps_data(data, scene)
    dump = os.path.join(workdir, f"check_mu{mu_p}.dump")
    run_lammps(lmp, data, 0, workdir, mu_p=mu_p, dump=dump)
    # LAMMPS' forces are those of its step 2 after two steps of 1e-9 (in.shear): the springs
    # of new contacts have grown by v_t * 2e-9 there; the same here in one step.
    scene.dt = 2e-9
    scene.run(1)  # forces of the saved state (no integrator)
    fd, td = np.array(scene.particles.f), np.array(scene.particles.t)
    fl, tl = read_dump(dump, len(fd))
    corr = lammps_strain_term(scene)

    def rel(a, b):
        scale = np.linalg.norm(b, axis=1)
        floor = 1e-6 * scale.max()
        return float((np.linalg.norm(a - b, axis=1) / np.maximum(scale, floor)).max()), \
            float(np.linalg.norm(a - b) / np.linalg.norm(b))

    raw = rel(fl, fd)
    fixed = rel(fl, fd + corr)
    # The same state with densus' own ambient-strain form (Lubrication(ambient_strain=True)):
    # LAMMPS' squeeze law without any add-on.
    amb, _ = load_scene(ck, npz, mu_p=mu_p, integrate=False, ambient_strain=True)
    amb.dt = 2e-9
    amb.run(1)
    ambient = rel(fl, np.array(amb.particles.f))
    # LAMMPS' one-body torque is taken relative to -rate Ly/2 instead of -rate/2 (SPEC §9).
    a = np.array(scene.particles.radius)
    t_bug = np.zeros_like(td)
    t_bug[:, 2] = -8 * math.pi * a ** 3 * 0.5 * RATE * (scene.box.edges[1] - 1.0)
    trq = rel(tl, td + t_bug)
    return dict(mu_p=mu_p, raw=raw, with_strain_term=fixed, ambient=ambient, torque_with_bug=trq,
                contacts=scene.observables().contact_number)


def main():
    global PHI
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="N = 500, 200 steps (CI-sized)")
    ap.add_argument("--sizes", type=int, nargs="+", default=[1000, 4000, 16000])
    ap.add_argument("--steps", type=int, default=1000, help="timed steps per run")
    ap.add_argument("--warm-steps", type=int, default=3000,
                    help=f"warm-up steps at shear rate {WARM_RATE}")
    ap.add_argument("--relax-steps", type=int, default=300, help=f"then at {RATE}")
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--lmp", default="/usr/bin/lmp")
    ap.add_argument("--no-check", action="store_true", help="skip the force comparison")
    ap.add_argument("--workdir", default=None, help="keep data files here")
    ap.add_argument("--instructions", type=int, default=0, metavar="STEPS",
                    help="also count instructions per particle-step (callgrind, 1 thread) "
                         "for the first N over STEPS steps: independent of the machine's load")
    ap.add_argument("--time-to-solution", action="store_true",
                    help="wall seconds per strain unit (phi 0.56 by default, N 1000 and 4000): "
                         "densus explicit (dt 2e-4), densus implicit and shardlow (automatic "
                         "dt) and LAMMPS (dt 2e-4), side by side with ratios")
    ap.add_argument("--phi", type=float, default=None,
                    help=f"volume fraction (default {PHI}; 0.56 with --time-to-solution)")
    ap.add_argument("--worker", nargs="+", help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.worker:
        worker(a.worker[0], a.worker[1], int(a.worker[2]), *a.worker[3:])
        return
    if a.phi is not None:
        PHI = a.phi
    elif a.time_to_solution:
        PHI = 0.56
    if a.time_to_solution:
        if a.sizes == [1000, 4000, 16000]:
            a.sizes = [1000, 4000]
        return time_to_solution(a)
    if a.quick:
        a.sizes, a.steps, a.warm_steps, a.relax_steps = [500], 200, 600, 100
    workdir = a.workdir or tempfile.mkdtemp(prefix="densus-bench-")
    os.makedirs(workdir, exist_ok=True)
    load = os.getloadavg()
    print(f"densus {densus.__version__} vs {a.lmp}; phi {PHI}, shear rate {RATE}, mu_p {MU_P}, "
          f"dt {DT}, {a.steps} timed steps; load average {load[0]:.2f} {load[1]:.2f} "
          f"{load[2]:.2f} on {os.cpu_count()} CPUs; files in {workdir}", flush=True)
    rows = []
    for k, n in enumerate(a.sizes):
        ck, npz, info, scene = prepare(n, a.seed, a.warm_steps, a.relax_steps, workdir)
        data = os.path.join(workdir, f"state{n}.data")
        write_lammps_data(data, scene)
        print(f"N {n}: box {' x '.join(f'{e:.2f}' for e in info['edges'])}, packing "
              f"{info['pack_s']:.1f} s, contact number after warm-up "
              f"{info['contact_number']:.2f}", flush=True)
        if k == 0 and not a.no_check:
            for mu in (0.0, MU_P):
                c = compare_forces(ck, npz, a.lmp, workdir, mu)
                print(f"  force check mu_p {mu}: max per-particle |dF|/|F| raw {c['raw'][0]:.2e} "
                      f"(global {c['raw'][1]:.2e}); with LAMMPS' strain term added to densus "
                      f"{c['with_strain_term'][0]:.2e} (global {c['with_strain_term'][1]:.2e}); "
                      f"densus ambient_strain=True (no add-on) {c['ambient'][0]:.2e} "
                      f"(global {c['ambient'][1]:.2e}); torque with LAMMPS' drag-torque offset "
                      f"{c['torque_with_bug'][0]:.2e} "
                      f"(global {c['torque_with_bug'][1]:.2e})", flush=True)
        if k == 0 and a.instructions:
            li, di = instructions_per_particle_step(ck, npz, data, a.lmp, n, a.instructions)
            print(f"  instructions per particle-step (callgrind, {a.instructions} steps): "
                  f"LAMMPS {li:.0f}, densus {di:.0f}, ratio {li / di:.2f}", flush=True)
        lm = run_lammps(a.lmp, data, a.steps, workdir)
        res = dict(n=n, lammps=1e6 * lm["loop_s"] / (lm["steps"] * lm["atoms"]),
                   lammps_builds=lm["builds"])
        for t in a.threads:
            d = run_densus(ck, npz, a.steps, t)
            res[t] = 1e6 * d["loop_s"] / (a.steps * n)
            res[f"builds{t}"] = d["builds"]
            res["z"] = d["contact_number"]
        rows.append(res)
        print(f"  LAMMPS {res['lammps']:.3f} us/particle-step ({lm['builds']} list builds), "
              + ", ".join(f"densus {t} thr {res[t]:.3f} ({res[f'builds{t}']} builds)"
                          for t in a.threads), flush=True)
    t1 = a.threads[0]
    print()
    print("us per particle-step (wall time of the timed steps / (steps * N))")
    head = f"{'N':>7} " + " ".join(f"{f'densus {t} thr':>13}" for t in a.threads) + \
        f" {'LAMMPS 1 thr':>13} {f'LAMMPS/densus({t1})':>19} {'scaling d/L':>13}"
    print(head)
    for r in rows:
        base = rows[0]
        sc = f"{r[t1] / base[t1]:.2f}/{r['lammps'] / base['lammps']:.2f}"
        print(f"{r['n']:>7} " + " ".join(f"{r[t]:>13.3f}" for t in a.threads) +
              f" {r['lammps']:>13.3f} {r['lammps'] / r[t1]:>19.2f} {sc:>13}")
    print("scaling: us/particle-step relative to the smallest N (1.00 = linear in N)")
    load = os.getloadavg()
    print(f"load average at the end {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")


def time_to_solution(a):
    """Seconds of wall time per strain unit: (wall time per step) / (rate dt)."""
    workdir = a.workdir or tempfile.mkdtemp(prefix="densus-tts-")
    os.makedirs(workdir, exist_ok=True)
    if a.quick:
        a.sizes, a.steps, a.warm_steps, a.relax_steps = [500], 200, 600, 100
    load = os.getloadavg()
    print(f"time to solution: phi {PHI}, shear rate {RATE}, mu_p {MU_P}, log term off, "
          f"{a.steps} timed steps per run; load average {load[0]:.2f} on {os.cpu_count()} CPUs",
          flush=True)
    codes = ["explicit", "implicit", "shardlow"]
    rows = []
    for n in a.sizes:
        ck, npz, info, scene = prepare(n, a.seed, a.warm_steps, a.relax_steps, workdir)
        data = os.path.join(workdir, f"state{n}.data")
        write_lammps_data(data, scene)
        lm = run_lammps(a.lmp, data, a.steps, workdir)
        per_strain = lambda wall, steps, dt: wall / steps / (RATE * dt)  # noqa: E731
        row = dict(n=n, lammps=per_strain(lm["loop_s"], lm["steps"], DT))
        for code in codes:
            for t in a.threads:
                d = run_densus(ck, npz, a.steps, t, code)
                row[(code, t)] = per_strain(d["loop_s"], a.steps, d["dt"])
                row[("dt", code)] = d["dt"]
                row[("us", code, t)] = 1e6 * d["loop_s"] / (a.steps * n)
        rows.append(row)
        print(f"N {n}: LAMMPS {row['lammps']:.1f} s/strain (dt {DT}); " + "; ".join(
            f"{c} dt {row[('dt', c)]:.3g}: " + ", ".join(
                f"{t} thr {row[(c, t)]:.1f} s ({row[('us', c, t)]:.3f} us/particle-step)"
                for t in a.threads) for c in codes), flush=True)
    print()
    print("wall seconds per strain unit (LAMMPS on 1 process; ratio = LAMMPS / densus)")
    cols = [(c, t) for c in codes for t in a.threads]
    print(f"{'N':>6} {'LAMMPS':>8} " + " ".join(f"{f'{c} {t}thr':>13}" for c, t in cols) + "   "
          + " ".join(f"{f'ratio {c} {t}thr':>18}" for c, t in cols))
    for r in rows:
        print(f"{r['n']:>6} {r['lammps']:>8.1f} " + " ".join(f"{r[k]:>13.1f}" for k in cols)
              + "   " + " ".join(f"{r['lammps'] / r[k]:>18.2f}" for k in cols))
    load = os.getloadavg()
    print(f"load average at the end {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")


if __name__ == "__main__":
    main()
