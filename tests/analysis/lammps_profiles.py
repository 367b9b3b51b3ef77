#!/usr/bin/python3
"""End to end: `densus-analyze profiles` gives the same profiles from a LAMMPS dump as from
densus' own run file of the same state (docs/ANALYSIS.md, "LAMMPS runs").

1. A short densus run (bench/run_benchmarks.py's packing and warm-up, then 300 explicit steps
   written as H5MD) with the physics LAMMPS' bench deck has: frictionless (no tangential
   springs, whose history LAMMPS would start afresh), squeeze-only lubrication in LAMMPS' form
   (ambient strain). The file's last snapshot is the state handed to LAMMPS, sampled at a
   vanishing time step so that the file's full-step velocities equal the half-step ones the
   forces used.
2. That state as a LAMMPS data file (bench/run_benchmarks.write_lammps_data, which
   bench/lammps/validate.py uses), and Debian's LAMMPS runs bench/lammps/in.profiles: the
   dump at step 2 is that state, then 300 steps onward.
3. Both files through `densus-analyze profiles`; the LAMMPS flow and shear rate come from its
   log. Profiles of positions and velocities must agree to the dump's %.17g, those of the
   stress to LAMMPS' own evaluation of the same pair forces (~1e-12 relative, measured).

    PYTHONPATH=build/python /usr/bin/python3 tests/analysis/lammps_profiles.py \
        --analyze build/analysis/densus-analyze --work /tmp/lmp_profiles

Exit 77 (ctest: skipped) with a one-line reason when no LAMMPS binary is found.
"""
import argparse
import gzip
import math
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "bench", "lammps"))
sys.path.insert(0, os.path.join(ROOT, "bench"))
import run_benchmarks as rb  # noqa: E402  (packing, warm-up, state as a LAMMPS data file)
import validate as vl  # noqa: E402  (its LAMMPS deck's set-up constants)

import densus  # noqa: E402

N, PHI, SEED, STEPS, EVERY = 400, 0.52, 3, 300, 100
# Profile columns from positions and velocities (exact up to %.17g) and from the stress.
KINEMATIC = ("n", "phi", "phi_overlap", "ux", "gammadot", "du")
STRESS = ("sigma", "P_local", "P", "mu", "J", "Theta_s")
TOL_KINEMATIC, TOL_STRESS = 1e-13, 1e-10


def densus_run(d):
    """The densus run file and the LAMMPS data file of its last snapshot."""
    rb.PHI = PHI
    ck, npz, _, warm = rb.prepare(N, SEED, 2000, 300, d)
    saved = np.load(npz)
    scene, _ = rb.make_scene(warm.box, saved["radius"], saved["species"], rb.RATE, mu_p=0.0,
                             integrate=True, integrator="explicit", ambient_strain=True)
    densus.restore_checkpoint(scene, None, ck)
    out = os.path.join(d, "densus.h5")
    writer = densus.H5MDWriter(scene, out, EVERY, 10, dict(
        flow="simple_shear", shear_rate=rb.RATE, mu_p=0.0, eta=1.0, radius_small=1.0))
    scene.add_operation(writer, writer.trigger)
    scene.run(STEPS)
    # in.profiles' first dump is at the set-up of its run, after in.validate's two set-up steps
    # have each moved the tilt on by rate Ly dtpre: the data file's tilt is set back by both
    ly = scene.box.edges[1]
    data = os.path.join(d, "state.data")
    rb.write_lammps_data(data, scene, dipoles=True, tilt_shift=2 * rb.RATE * ly * vl.DT_PRE)
    # last snapshot: the same state, forces on it, no integration; dt -> 0 makes the file's
    # full-step velocity v + dt/2 F/m the half-step v that the forces (and LAMMPS) see
    scene.integrator = None
    scene.dt = 1e-16
    scene.run(1)
    writer.close()
    return out, data, ly


def run_lammps(lmp, data, ly, d):
    dump, log = os.path.join(d, "lammps.dump"), os.path.join(d, "log.lammps")
    cmd = [lmp, "-in", os.path.join(ROOT, "bench", "lammps", "in.profiles"), "-log", log,
           "-screen", "none", "-var", "validate", os.path.join(ROOT, "bench", "lammps", "in.validate"),
           "-var", "data", data, "-var", "nsteps", str(STEPS), "-var", "mu_p", "0.0",
           "-var", "rate", repr(rb.RATE), "-var", "dt", repr(vl.DT), "-var", "dtpre", repr(vl.DT_PRE),
           "-var", "ey", repr(vl.torque_field(ly)), "-var", "every", str(EVERY),
           "-var", "dumpfile", dump]
    r = subprocess.run(cmd, cwd=d, capture_output=True, text=True,
                       env=dict(os.environ, OMP_NUM_THREADS="1"))
    if r.returncode != 0:
        sys.exit(f"LAMMPS failed ({' '.join(cmd)}):\n{r.stdout[-2000:]}\n{r.stderr[-2000:]}")
    return dump, log


def profiles(analyze, args, out):
    r = subprocess.run([analyze, "profiles", *args, "-o", out], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"densus-analyze profiles {' '.join(args)} failed:\n{r.stdout}{r.stderr}")
    with h5py.File(out, "r") as f:
        return {k: f["profiles"][k][()] for k in f["profiles"]}, r.stdout + r.stderr


def compare(a, b, names, tol, what):
    worst = 0.0
    for k in names:
        scale = float(np.abs(a[k]).max()) or 1.0
        d = float(np.abs(a[k] - b[k]).max()) / scale
        print(f"  {k:12s} max |LAMMPS - densus| / max |densus| = {d:.2e}")
        worst = max(worst, d)
    ok = worst <= tol
    print(f"{what}: worst {worst:.2e} (tolerance {tol:g}) {'ok' if ok else 'FAILED'}")
    return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--analyze", required=True, help="the densus-analyze binary")
    ap.add_argument("--work", required=True, help="folder for the runs (emptied first)")
    ap.add_argument("--lmp", default=None, help="LAMMPS binary (default: lmp or lmp_serial)")
    a = ap.parse_args()
    lmp = a.lmp or shutil.which("lmp") or shutil.which("lmp_serial")
    if not lmp:
        print("SKIP: no LAMMPS binary (lmp, lmp_serial) on PATH: apt-get install lammps")
        return 77
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    d = a.work
    run_file, data, ly = densus_run(d)
    dump, log = run_lammps(lmp, data, ly, d)
    with h5py.File(run_file, "r") as f:
        t_last = float(f["particles/all/position/time"][-1])
    t_first_dump = 2 * vl.DT_PRE  # the time of the step-2 dump (ITEM: TIME)

    ref, _ = profiles(a.analyze, [run_file, "--t-start", repr(t_last * (1 - 1e-12))],
                      os.path.join(d, "densus.profiles.h5"))
    # flow and shear rate from the log; the one-body stresslet of lubricate/poly's flagfld 1
    # is not in densus' pair stress
    lam, text = profiles(a.analyze, [dump, "--lammps-log", log, "--lammps-remove-stresslet",
                                     "--t-end", repr(t_first_dump * 1.5)],
                         os.path.join(d, "lammps_step2.profiles.h5"))
    assert "converted from the LAMMPS dump" in text, text
    print(f"state of step {int(round(t_last / rb.DT))}: N {N}, phi {PHI}, Ly {ly:.4f}, "
          f"{len(ref['y'])} bins")
    ok = compare(lam, ref, KINEMATIC, TOL_KINEMATIC, "positions and velocities")
    ok &= compare(lam, ref, STRESS, TOL_STRESS, "stresses")

    # the same from the gzip'ed dump, with the flow given by options instead of the log
    with open(dump, "rb") as src, gzip.open(dump + ".gz", "wb") as dst:
        shutil.copyfileobj(src, dst)
    gz, _ = profiles(a.analyze, [dump + ".gz", "--lammps-flow", "shear", "--shear-rate",
                                 repr(rb.RATE), "--lammps-remove-stresslet", "--t-end",
                                 repr(t_first_dump * 1.5)],
                     os.path.join(d, "lammps_gz.profiles.h5"))
    same = all(np.array_equal(gz[k], lam[k]) for k in KINEMATIC + STRESS)
    print(f"gzip dump, flow from options: {'identical' if same else 'DIFFERENT'}")
    ok &= same

    # the whole LAMMPS run (4 frames, the tilt moving on): a working multi-frame analysis
    whole, text = profiles(a.analyze, [dump, "--lammps-log", log, "--lammps-remove-stresslet",
                                       "--t-start", "0"],
                           os.path.join(d, "lammps_all.profiles.h5"))
    frames = STEPS // EVERY + 1
    used = f"{frames} of {frames} snapshots" in text
    phi_mean = float(np.mean(whole["phi"]))
    with h5py.File(run_file, "r") as f:
        a3 = f["particles/all/radius"][()] ** 3
        phi_bar = 4 / 3 * math.pi * a3.sum() / np.prod(f["particles/all/box/edges"][()])
    sane = used and abs(phi_mean - phi_bar) < 1e-12 and np.isfinite(whole["mu"]).all()
    print(f"whole LAMMPS run: {frames} frames used: {used}; mean phi {phi_mean:.12f} against "
          f"{phi_bar:.12f}; {'ok' if sane else 'FAILED'}")
    ok &= sane
    print("lammps_profiles: " + ("PASSED" if ok else "FAILED"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
