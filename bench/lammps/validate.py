#!/usr/bin/python3
"""Same physics in densus and LAMMPS: densus' ambient-strain lubrication against LAMMPS'
lubricate/poly with its drag-torque offset compensated (bench/README.md).

For each phi and seed: a densus packing (N spheres, bidisperse), the warm-up of
bench/run_benchmarks.py (3000 steps at shear rate 0.3, 300 at 0.01; explicit, dt 2e-4), and
from that one state
  * LAMMPS (bench/lammps/in.validate): gran/hooke/history (mu_p) + lubricate/poly squeeze
    only (flaglog 0, flagfld 1), fix deform xy erate + nve/sphere at dt 2e-4, and frozen point
    dipoles mu = a^3 x^ in fix efield E_y = 4 pi eta rate (Ly - 1), which add the torque
    +8 pi eta a^3 rate (Ly - 1)/2 that lubricate/poly's drag torque lacks (difference 2);
  * densus: Lubrication(log_term=False, ambient_strain=True) (LAMMPS' squeeze velocity
    v_n - h n.E.n, difference 1), HookeanContact(mu_p), StokesDrag, the default implicit
    integrator at its automatic step,
both with fresh tangential springs. First a one-step check on each state: forces, torques and
the pair stress of the two codes particle by particle (measured: ~1e-7 globally, 1e-8 in the
stress, 1e-9 in the torques; in.validate's set-up steps avoid the rounding of fix deform's
rate that limits run_benchmarks.py's check to ~1e-5). Then both run to `--strain`, sampling
mu, J, P and the contact number Z every 0.01 strain (instantaneous, pair stress only: LAMMPS'
flagfld stresslet is removed), and the table gives block averages over the strain window
(10 blocks; error = sd of the block means / sqrt(10)) with |difference| / combined error in
brackets, and how far the instantaneous series of each run get from LAMMPS'.

    PYTHONPATH=build/python /usr/bin/python3 bench/lammps/validate.py \
        --out runs/lmp_validate [--jobs 2] [--default-form]

Finished runs under --out are reused (delete them to rerun); --check-only stops after the
one-step checks.
"""
import argparse
import itertools
import math
import os
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
import run_benchmarks as rb  # noqa: E402  (packing, warm-up, state hand-over, dump reader)

import densus  # noqa: E402

INPUT = os.path.join(HERE, "in.validate")
RATE, DT, ETA = rb.RATE, rb.DT, 1.0
SAMPLE_STRAIN = 0.01  # between samples (both codes)
DT_PRE = 1e-6  # LAMMPS' two set-up steps with the particles held still (in.validate)


def torque_field(ly):
    """E_y such that a^3 x^ x E_y y^ = 8 pi eta a^3 rate (Ly - 1)/2 z^ (difference 2)."""
    return 4 * math.pi * ETA * RATE * (ly - 1.0)


def write_data(path, scene):
    """The state for atom_style hybrid sphere dipole (run_benchmarks.write_lammps_data): the x
    velocities shifted by rate Ly/2, q = 0 and a point dipole mu = a^3 x^ on every sphere. The
    tilt is densus' offset less rate Ly DT_PRE, which in.validate's first set-up step adds
    back."""
    rb.write_lammps_data(path, scene, dipoles=True,
                         tilt_shift=RATE * scene.box.edges[1] * DT_PRE)


def lammps_cmd(lmp, data, steps, mu_p, ly, every, dump=None):
    return [lmp, "-in", INPUT, "-log", "none", "-var", "data", data, "-var", "steps", str(steps),
            "-var", "mu_p", repr(mu_p), "-var", "rate", repr(RATE), "-var", "dt", repr(DT),
            "-var", "dtpre", repr(DT_PRE), "-var", "ey", repr(torque_field(ly)),
            "-var", "every", str(every),
            "-var", "dump", "0" if dump is None else "1", "-var", "dumpfile", dump or "none"]


def parse_thermo(text):
    """Rows of the last thermo block: step, P_con, pxy_con, P_lub, pxy_lub, Z, diagonals."""
    blocks, cur = [], None
    for line in text.splitlines():
        if line.startswith("Step") and "c_pcon" in line:
            cur = []
            blocks.append(cur)
        elif line.startswith("Loop time"):
            cur = None
        elif cur is not None:
            try:
                cur.append([float(v) for v in line.split()])
            except ValueError:
                pass  # warnings between thermo lines
    if not blocks or not blocks[-1]:
        raise RuntimeError("no thermo output in the LAMMPS log")
    return np.array(blocks[-1])


def lammps_observables(rows, volume, sum_a3):
    """mu, J, P, Z from LAMMPS' pair virials: sigma = -(p_con + p_lub) without flagfld's
    one-body stresslet, which adds -RS0 a^3 E_xy = -(10/3) pi eta rate a^3 per sphere to the
    xy virial (no trace), i.e. -(10/3) pi eta rate sum a^3 / V to p_xy."""
    stresslet_pxy = -(10.0 / 3.0) * math.pi * ETA * RATE * sum_a3 / volume
    p = rows[:, 1] + rows[:, 3]
    sxy = -(rows[:, 2] + rows[:, 4] - stresslet_pxy)
    return dict(strain=RATE * DT * (rows[:, 0] - 2), mu=sxy / p, J=ETA * RATE / p, P=p,
                Z=rows[:, 5], sxy=sxy)


def prepare_state(phi, seed, n, d):
    """Packing + warm-up (run_benchmarks.prepare) once per (phi, seed); reused if present."""
    ck, npz, data = (os.path.join(d, f) for f in ("state.h5", "state.npz", "state.data"))
    if not all(os.path.exists(f) for f in (ck, npz, data)):
        rb.PHI = phi
        ck0, npz0, info, scene = rb.prepare(n, seed, 3000, 300, d)
        os.replace(ck0, ck)
        os.replace(npz0, npz)
        write_data(data, scene)
    return ck, npz, data


def densus_scene(ck, npz, mu_p, integrator="implicit", ambient=True):
    scene, pairs = rb.load_scene(ck, npz, mu_p=mu_p, integrate=integrator is not None,
                                 integrator=integrator or "explicit", ambient_strain=ambient)
    return scene, pairs


def rel(a, b):
    scale = np.linalg.norm(b, axis=1)
    floor = 1e-6 * scale.max()
    return (float((np.linalg.norm(a - b, axis=1) / np.maximum(scale, floor)).max()),
            float(np.linalg.norm(a - b) / np.linalg.norm(b)))


def check(ck, npz, data, lmp, mu_p, d):
    """One step of both codes on the state: forces, torques, pair stress."""
    scene, _ = densus_scene(ck, npz, mu_p, integrator=None)
    ly = scene.box.edges[1]
    dump = os.path.join(d, f"check_mu{mu_p}.dump")
    out = subprocess.run(lammps_cmd(lmp, data, 0, mu_p, ly, 1, dump), cwd=d, capture_output=True,
                         text=True, env=dict(os.environ, OMP_NUM_THREADS="1"))
    if out.returncode != 0:
        sys.exit(f"LAMMPS check failed:\n{out.stdout[-3000:]}\n{out.stderr[-2000:]}")
    scene.dt = 2 * DT_PRE  # LAMMPS' springs after its two set-up steps (in.validate)
    scene.run(1)
    fd, td = np.array(scene.particles.f), np.array(scene.particles.t)
    fl, tl = rb.read_dump(dump, len(fd))
    a = np.array(scene.particles.radius)
    lo = lammps_observables(parse_thermo(out.stdout)[-1:], scene.box.volume, float((a ** 3).sum()))
    o = scene.observables()
    # Torques relative to the compensated offset of each sphere (most free spheres have
    # T = 0 in densus: w = Omega), and globally.
    offset = 8 * math.pi * ETA * a ** 3 * RATE * (ly - 1) / 2
    torque = (float((np.linalg.norm(tl - td, axis=1) / offset).max()),
              float(np.linalg.norm(tl - td) / np.linalg.norm(td)))
    return dict(force=rel(fl, fd), torque=torque, sxy=(lo["sxy"][0], o.shear_stress),
                P=(lo["P"][0], o.pressure), Z=(lo["Z"][0], o.contact_number))


def run_lammps(lmp, data, d, mu_p, strain):
    """Full LAMMPS run; its screen output goes to lammps.out (reused when complete)."""
    log = os.path.join(d, "lammps.out")
    if os.path.exists(log) and open(log).read().count("Loop time") >= 2:
        return log, 0.0
    steps = int(round(strain / (RATE * DT)))
    every = int(round(SAMPLE_STRAIN / (RATE * DT)))
    ly = float(np.load(os.path.join(d, "state.npz"))["edges"][1])
    t0 = time.time()
    with open(log + ".part", "w") as f:
        r = subprocess.run(["nice", "-n", "10"] + lammps_cmd(lmp, data, steps, mu_p, ly, every),
                           cwd=d, stdout=f, stderr=subprocess.STDOUT,
                           env=dict(os.environ, OMP_NUM_THREADS="1"))
    if r.returncode != 0:
        sys.exit(f"LAMMPS run failed, see {log}.part")
    os.replace(log + ".part", log)
    return log, time.time() - t0


def run_densus(ck, npz, d, mu_p, strain, form="ambient"):
    """densus run in its own process; form "default": the paper's squeeze form, for contrast."""
    out = os.path.join(d, "densus.csv" if form == "ambient" else "densus_default.csv")
    if os.path.exists(out):
        return out, 0.0
    t0 = time.time()
    r = subprocess.run(["nice", "-n", "10", sys.executable, os.path.abspath(__file__), "--worker",
                        ck, npz, out, repr(mu_p), repr(strain), form],
                       env=dict(os.environ, OMP_NUM_THREADS="1"))
    if r.returncode != 0:
        sys.exit(f"densus run failed ({d})")
    return out, time.time() - t0


def worker(ck, npz, out, mu_p, strain, form="ambient"):
    """densus run from the state, sampling every SAMPLE_STRAIN; writes out (CSV) at the end."""
    scene, _ = densus_scene(ck, npz, mu_p, ambient=form == "ambient")
    every = max(1, int(round(SAMPLE_STRAIN / (RATE * scene.dt))))
    total = int(math.ceil(strain / (RATE * scene.dt)))
    t_start = scene.observables().strain
    rows = []
    done = 0
    while done < total:
        k = min(every, total - done)
        scene.run(k)
        done += k
        o = scene.observables()
        rows.append((o.strain - t_start, o.mu, o.viscous_number, o.pressure, o.contact_number))
    with open(out + ".part", "w") as f:
        f.write(f"# densus {densus.__version__}, {form} squeeze form, implicit, dt {scene.dt!r}\n")
        f.write("strain,mu,J,P,Z\n")
        for r in rows:
            f.write(",".join(repr(float(v)) for v in r) + "\n")
    os.replace(out + ".part", out)


def read_densus(path):
    a = np.loadtxt(path, delimiter=",", comments="#", skiprows=2)
    return dict(strain=a[:, 0], mu=a[:, 1], J=a[:, 2], P=a[:, 3], Z=a[:, 4])


def block_stats(strain, v, window, blocks=10):
    sel = (strain >= window[0]) & (strain <= window[1])
    means = np.array([b.mean() for b in np.array_split(v[sel], blocks)])
    return v[sel].mean(), means.std(ddof=1) / np.sqrt(blocks)


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default="runs/lmp_validate")
    ap.add_argument("--phis", type=float, nargs="+", default=[0.50, 0.56])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--mu-p", type=float, default=0.2)
    ap.add_argument("--strain", type=float, default=2.0)
    ap.add_argument("--window", type=float, nargs=2, default=[0.4, 2.0])
    ap.add_argument("--jobs", type=int, default=2, help="runs at a time (each one process)")
    ap.add_argument("--lmp", default="/usr/bin/lmp")
    ap.add_argument("--check-only", action="store_true")
    ap.add_argument("--table-only", action="store_true",
                    help="no checks, no runs: the table from the run files under --out")
    ap.add_argument("--partial", action="store_true",
                    help="with --table-only: also LAMMPS runs still going (lammps.out.part), "
                         "the window cut at the strain they reached")
    ap.add_argument("--default-form", action="store_true",
                    help="also densus with its default (paper's) squeeze form from the same "
                         "states, for contrast (rows 'densus-def')")
    ap.add_argument("--no-lammps", action="store_true",
                    help="only the densus runs (e.g. beside a LAMMPS campaign already running)")
    ap.add_argument("--worker", nargs="+", help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.worker:
        ck, npz, out, mu_p, strain = a.worker[:5]
        return worker(ck, npz, out, float(mu_p), float(strain), *a.worker[5:])
    if a.jobs < 1:
        ap.error(f"--jobs = {a.jobs}: must be >= 1")
    if a.n < 100:
        ap.error(f"--n = {a.n}: must be >= 100 (the box must hold twice the neighbour range)")
    if not 0 < a.strain:
        ap.error(f"--strain = {a.strain}: must be > 0")
    if not 0 <= a.window[0] < a.window[1] <= a.strain:
        ap.error(f"--window = {a.window[0]} {a.window[1]}: must satisfy 0 <= start < end <= --strain")
    if any(not 0 < phi <= 0.635 for phi in a.phis):
        ap.error(f"--phis = {a.phis}: each must be in (0, 0.635]")
    root = os.path.abspath(a.out)
    cases = list(itertools.product(a.phis, a.seeds))
    dirs = {c: os.path.join(root, f"phi{c[0]:.2f}_seed{c[1]}") for c in cases}
    if a.table_only:
        return table(a, cases, dirs)
    states = {}
    print(f"densus {densus.__version__} (ambient_strain, implicit) vs {a.lmp} (in.validate, "
          f"dt {DT}, dipole torque compensation); N {a.n}, mu_p {a.mu_p}, rate {RATE}")
    for c in cases:
        os.makedirs(dirs[c], exist_ok=True)
        states[c] = prepare_state(c[0], c[1], a.n, dirs[c])
        r = check(*states[c], a.lmp, a.mu_p, dirs[c])
        print(f"check phi {c[0]:.2f} seed {c[1]}: max per-particle |dF|/|F| {r['force'][0]:.2e} "
              f"(global {r['force'][1]:.2e}), max |dT| / compensated offset "
              f"{r['torque'][0]:.2e} (global |dT|/|T| {r['torque'][1]:.2e}); sigma_xy LAMMPS "
              f"{r['sxy'][0]:.8g} densus {r['sxy'][1]:.8g}; P {r['P'][0]:.8g} / "
              f"{r['P'][1]:.8g}; Z {r['Z'][0]:.4f} / {r['Z'][1]:.4f}",
              flush=True)
    if a.check_only:
        return
    # Seed by seed (every phi of seed 1 first), LAMMPS runs `--jobs` at a time, the (much
    # cheaper) densus runs one at a time beside them.
    order = sorted(cases, key=lambda c: (c[1], c[0]))
    lam = [] if a.no_lammps else [
        (c, lambda c=c: run_lammps(a.lmp, states[c][2], dirs[c], a.mu_p, a.strain)) for c in order]
    den = [(c, lambda c=c: run_densus(states[c][0], states[c][1], dirs[c], a.mu_p, a.strain))
           for c in order]
    if a.default_form:
        den += [(c, lambda c=c: run_densus(states[c][0], states[c][1], dirs[c], a.mu_p,
                                           a.strain, "default")) for c in order]
    with ThreadPoolExecutor(a.jobs) as lpool, ThreadPoolExecutor(1) as dpool:
        futures = [("densus", c, dpool.submit(f)) for c, f in den] + \
                  [("lammps", c, lpool.submit(f)) for c, f in lam]
        for code, c, fut in futures:
            path, wall = fut.result()
            if wall:
                print(f"ran {code} phi {c[0]:.2f} seed {c[1]}: {wall:.0f} s wall ({path})",
                      flush=True)
    table(a, cases, dirs)


def table(a, cases, dirs):
    qs = ("mu", "J", "P", "Z")
    print(f"\nN {a.n}, mu_p {a.mu_p}, rate {RATE}, log term off; block averages over strain "
          f"{a.window[0]}-{a.window[1]} (10 blocks); [|densus - LAMMPS| / combined error]; "
          "densus: ambient-strain form; densus-def: default (paper's) form")
    print(f"{'phi':>5} {'seed':>5} {'code':>10} " + " ".join(f"{q:>19}" for q in qs))
    per_phi = {}
    for c in cases:
        d = dirs[c]
        log = os.path.join(d, "lammps.out")
        if not os.path.exists(log) and a.partial:
            log += ".part"
        if not os.path.exists(log) or not os.path.exists(os.path.join(d, "densus.csv")):
            print(f"{c[0]:>5.2f} {c[1]:>5}  (no finished runs yet)")
            continue
        npz = np.load(os.path.join(d, "state.npz"))
        e = npz["edges"]
        rows = parse_thermo(open(log).read())
        lam = lammps_observables(rows, float(np.prod(e)), float((npz["radius"] ** 3).sum()))
        den = read_densus(os.path.join(d, "densus.csv"))
        window = (a.window[0], min(a.window[1], float(lam["strain"][-1])))
        if window[1] < window[0] + 0.2:  # 20 samples: 2 per block
            print(f"{c[0]:>5.2f} {c[1]:>5}  LAMMPS at strain {window[1]:.2f}: not in the "
                  "window yet")
            continue
        if window[1] < a.window[1]:
            print(f"{c[0]:>5.2f} {c[1]:>5}  LAMMPS still running: window {window[0]:g}-"
                  f"{window[1]:.2f} for both codes")
        series = [("LAMMPS", lam), ("densus", den)]
        default = os.path.join(d, "densus_default.csv")
        if os.path.exists(default):
            series.append(("densus-def", read_densus(default)))
        stats = {}
        for code, s in series:
            stats[code] = {q: block_stats(s["strain"], s[q], window) for q in qs}
            per_phi.setdefault((c[0], code), []).append(stats[code])
        print_rows(c[0], str(c[1]), stats, qs)
        # Same start, same physics: how far apart the two instantaneous series get (densus'
        # samples interpolated to LAMMPS' strains), relative to the window mean.
        sel = (lam["strain"] >= window[0]) & (lam["strain"] <= window[1])
        for code, s in series[1:]:
            dev = {q: float(np.abs(np.interp(lam["strain"][sel], s["strain"], s[q])
                                   - lam[q][sel]).max() / abs(lam[q][sel].mean())) for q in qs}
            print(f"{'':>5} {'':>5} {code:>10}  max |instantaneous - LAMMPS| / mean: "
                  + ", ".join(f"{q} {v:.2g}" for q, v in dev.items()))
    # Seed means: mean of the runs' means, error from their block errors combined.
    for phi in sorted({c[0] for c in cases}):
        if len(per_phi.get((phi, "LAMMPS"), [])) < 2:
            continue
        stats = {}
        for code in ("LAMMPS", "densus", "densus-def"):
            runs = per_phi.get((phi, code), [])
            if len(runs) != len(per_phi[(phi, "LAMMPS")]):
                continue
            stats[code] = {q: (np.mean([r[q][0] for r in runs]),
                               np.sqrt(sum(r[q][1] ** 2 for r in runs)) / len(runs)) for q in qs}
        print_rows(phi, "mean", stats, qs)


def print_rows(phi, seed, stats, qs):
    for code in stats:
        cells = []
        for q in qs:
            m, e = stats[code][q]
            cell = f"{m:.4g} ± {e:.2g}"
            if code != "LAMMPS":
                m0, e0 = stats["LAMMPS"][q]
                cell += f" [{abs(m - m0) / math.hypot(e, e0):.1f}]"
            cells.append(f"{cell:>19}")
        print(f"{phi:>5.2f} {seed:>5} {code:>10} " + " ".join(cells))


if __name__ == "__main__":
    main()
