#!/usr/bin/python3
"""Kill campaign: runs killed with SIGKILL at random moments resume to the very same result.

    /usr/bin/python3 tools/kill_campaign.py --runs 20 [--disk] [--workdir DIR] [--n 100]

1. One uninterrupted reference run (scripts/shear.py, 1 thread).
2. `--runs` runs, each killed once with SIGKILL: a third at a random wall-clock moment,
   a third inside a checkpoint write, a third inside a snapshot append (the last two through
   the DENSUS_KILL_AT hook of the engine, engine/io/kill_point.hpp, at a random occurrence).
   After each kill: the run file (if any) and the checkpoint (if any) open; then the run is
   resumed with --resume and must finish (exit 0) with every time series equal to the
   reference bit for bit, every sample present once (same steps), the file marked complete.
3. With --disk (needs root: mounts small tmpfs file systems): a run on a file system too
   small for it stops with a one-line error naming the full disk, its last checkpoint still
   opens and, moved to a larger disk, resumes to the reference result; a killed run whose
   folder became read-only gets a one-line error on --resume, the checkpoint unchanged,
   and resumes once the folder is writable again.

Prints one line per run and exits 1 on the first failure (message says which check).
"""
import argparse
import hashlib
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHEAR = os.path.join(ROOT, "scripts", "shear.py")


class Failure(Exception):
    pass


def run_args(a):
    return ["--n", str(a.n), "--phi", "0.5", "--strain", str(a.strain), "--seed", "3",
            "--snapshot-every", str(a.snapshot_every), "--observable-every",
            str(a.snapshot_every // 5), "--checkpoint-every", str(a.checkpoint_every),
            "--threads", "1", "--quiet", "--no-log-term"]


def env(**extra):
    e = dict(os.environ, OMP_NUM_THREADS="1")
    e.pop("DENSUS_KILL_AT", None)
    e.update(extra)
    return e


def script(args, out, *more, **kw):
    return subprocess.run([sys.executable, SHEAR, *args, "--out", out, *more],
                          capture_output=True, text=True, env=env(), **kw)


def series(f):
    """{path: (step, value)} of every time series in a run file."""
    found = {}

    def visit(name, obj):
        if isinstance(obj, h5py.Group) and {"step", "time", "value"} <= set(obj.keys()):
            found[name] = (obj["step"][...], obj["time"][...], obj["value"][...])
    f.visititems(visit)
    return found


def open_run(path):
    """Opens a run file read-only as any reader would (SWMR while it may be in progress)."""
    try:
        return h5py.File(path, "r", swmr=True)
    except OSError:
        return h5py.File(path, "r")


def compare(ref, out, label):
    with open_run(ref) as a, open_run(out) as b:
        sa, sb = series(a), series(b)
        if set(sa) != set(sb):
            raise Failure(f"{label}: time series differ: {sorted(set(sa) ^ set(sb))}")
        for name, (step, t, v) in sa.items():
            step2, t2, v2 = sb[name]
            if len(np.unique(step2)) != len(step2):
                raise Failure(f"{label}: {name}: duplicated samples")
            if not np.array_equal(step, step2):
                raise Failure(f"{label}: {name}: steps differ ({len(step)} vs {len(step2)} samples)")
            if not (np.array_equal(t, t2) and np.array_equal(v, v2)):
                diff = np.max(np.abs(v.astype(float) - v2.astype(float)))
                raise Failure(f"{label}: {name}: values not bit-identical (max diff {diff:.3g})")
        if b.attrs.get("run_status") not in ("complete", b"complete"):
            raise Failure(f"{label}: resumed file not marked complete")
    return len(sa)


def check_opens(out, label):
    for path in (out, out + ".checkpoint.h5"):
        if os.path.exists(path):
            try:
                with open_run(path) as f:
                    list(f.keys())
            except OSError as e:
                raise Failure(f"{label}: {path} does not open after the kill: {e}")


def kill_one(a, args, out, mode, rng, ref_wall, n_ckpt, n_snap):
    e = env()
    delay = None
    if mode == "checkpoint":
        e["DENSUS_KILL_AT"] = f"checkpoint:{rng.randint(1, n_ckpt)}"
    elif mode == "snapshot":
        e["DENSUS_KILL_AT"] = f"snapshot:{rng.randint(1, n_snap)}"
    else:
        delay = rng.uniform(0.05, 0.95) * ref_wall
    p = subprocess.Popen([sys.executable, SHEAR, *args, "--out", out], env=e,
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if delay is not None:
        try:
            p.wait(timeout=delay)
        except subprocess.TimeoutExpired:
            p.send_signal(signal.SIGKILL)
    p.wait()
    what = e.get("DENSUS_KILL_AT") or f"after {delay:.2f} s"
    if p.returncode not in (-signal.SIGKILL, 0):
        raise Failure(f"{mode} kill ({what}): run failed before the kill: {p.stderr.read()}")
    return what, p.returncode == -signal.SIGKILL


def campaign(a, work):
    rng = random.Random(a.seed)
    args = run_args(a)
    ref = os.path.join(work, "ref.h5")
    t0 = time.monotonic()
    r = script(args, ref)
    ref_wall = time.monotonic() - t0
    if r.returncode:
        raise Failure(f"reference run failed: {r.stderr}")
    with h5py.File(ref, "r") as f:
        total = int(f["parameters"].attrs["total_steps"])
    n_snap = total // a.snapshot_every + 1
    n_ckpt = max(1, total // a.checkpoint_every)
    print(f"reference: {total} steps, {n_snap} snapshots, {n_ckpt} checkpoints, {ref_wall:.1f} s")
    modes = ["random", "checkpoint", "snapshot"]
    for k in range(a.runs):
        mode = modes[k % 3]
        out = os.path.join(work, f"kill{k:02d}.h5")
        what, killed = kill_one(a, args, out, mode, rng, ref_wall, n_ckpt, n_snap)
        label = f"run {k} ({mode}, {what})"
        check_opens(out, label)
        r = script(args, out, "--resume")
        if r.returncode:
            raise Failure(f"{label}: --resume failed (exit {r.returncode}): {r.stderr.strip()}")
        n = compare(ref, out, label)
        print(f"{label}: {'killed' if killed else 'finished before the kill'}; resumed: "
              f"{n} time series bit-identical to the reference")
        for suffix in ("", ".checkpoint.h5"):
            os.remove(out + suffix)
    if a.disk:
        disk_checks(a, args, ref, work)


def mount_tmpfs(path, size, readonly=False):
    os.makedirs(path, exist_ok=True)
    opts = f"size={size}" + (",ro" if readonly else "")
    subprocess.run(["mount", "-t", "tmpfs", "-o", opts, "tmpfs", path], check=True)


def umount(path):
    subprocess.run(["umount", path], check=False)


def digest(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def disk_checks(a, args, ref, work):
    if os.geteuid() != 0:
        print("disk checks skipped: need root to mount a small tmpfs")
        return
    ref_size = os.path.getsize(ref) + os.path.getsize(ref + ".checkpoint.h5")
    # Full disk: room for the checkpoints and part of the run file only.
    mnt = os.path.join(work, "small")
    # The reference run and its checkpoint just fit; a second copy of the checkpoint (the
    # .tmp written before the rename) does not: the disk fills after the first checkpoints.
    mount_tmpfs(mnt, max(64 * 1024, ref_size))
    try:
        out = os.path.join(mnt, "full.h5")
        r = script(args, out)
        line = r.stderr.strip().splitlines()[-1] if r.stderr.strip() else ""
        if r.returncode != 2 or "full" not in line or "Traceback" in r.stderr:
            raise Failure(f"full disk: expected exit 2 and a 'full' message, got {r.returncode}: "
                          f"{r.stderr.strip()}")
        print(f"full disk: exit 2: {line}")
        ck = out + ".checkpoint.h5"
        if not os.path.exists(ck) or "intact" not in line:
            raise Failure(f"full disk: no checkpoint before the disk was full, or the message "
                          f"does not say it is intact: {line}")
        with h5py.File(ck, "r") as f:
            step = int(f["checkpoint"].attrs["step"])
        with open_run(out) as f:
            status = f.attrs.get("run_status")
        if status == "complete":
            raise Failure("full disk: the unfinished run file is marked complete")
        print(f"full disk: last checkpoint (step {step}) opens; run file marked {status!r}")
        moved = os.path.join(work, "full.h5")
        for suffix in ("", ".checkpoint.h5"):
            if os.path.exists(out + suffix):
                shutil.copy(out + suffix, moved + suffix)
        r = script(args, moved, "--resume")
        if r.returncode:
            raise Failure(f"full disk: resume on a larger disk failed: {r.stderr.strip()}")
        compare(ref, moved, "full disk, resumed elsewhere")
        print("full disk: resumed on a larger disk, bit-identical to the reference")
    finally:
        umount(mnt)
    # Read-only folder: a killed run, its folder remounted read-only, then --resume.
    mnt = os.path.join(work, "ro")
    mount_tmpfs(mnt, "64m")
    try:
        out = os.path.join(mnt, "ro.h5")
        # Killed at a snapshot after the first checkpoint, so there is one to protect.
        e = env(DENSUS_KILL_AT=f"snapshot:{a.checkpoint_every // a.snapshot_every + 2}")
        subprocess.run([sys.executable, SHEAR, *args, "--out", out], env=e,
                       capture_output=True)
        ck = out + ".checkpoint.h5"
        before = digest(ck) if os.path.exists(ck) else None
        subprocess.run(["mount", "-o", "remount,ro", mnt], check=True)
        r = script(args, out, "--resume")
        line = r.stderr.strip().splitlines()[-1] if r.stderr.strip() else ""
        if r.returncode != 2 or "Traceback" in r.stderr or "cannot write" not in line:
            raise Failure(f"read-only folder: expected exit 2 and 'cannot write', got "
                          f"{r.returncode}: {r.stderr.strip()}")
        if before is not None and digest(ck) != before:
            raise Failure("read-only folder: the checkpoint changed")
        print(f"read-only folder: exit 2: {line}; checkpoint unchanged")
        subprocess.run(["mount", "-o", "remount,rw", mnt], check=True)
        r = script(args, out, "--resume")
        if r.returncode:
            raise Failure(f"read-only folder: resume once writable failed: {r.stderr.strip()}")
        compare(ref, out, "read-only folder, resumed")
        print("read-only folder: resumed once writable, bit-identical to the reference")
    finally:
        umount(mnt)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--n", type=int, default=100, help="particles per run")
    ap.add_argument("--strain", type=float, default=0.04)
    ap.add_argument("--snapshot-every", type=int, default=500)
    ap.add_argument("--checkpoint-every", type=int, default=500)
    ap.add_argument("--seed", type=int, default=1, help="of the kill moments")
    ap.add_argument("--disk", action="store_true", help="also full-disk and read-only checks")
    ap.add_argument("--workdir", default=None)
    a = ap.parse_args()
    if a.runs < 0 or a.n < 10 or a.snapshot_every < 5:
        ap.error("--runs >= 0, --n >= 10, --snapshot-every >= 5")
    work = a.workdir or tempfile.mkdtemp(prefix="densus_kill_")
    os.makedirs(work, exist_ok=True)
    try:
        campaign(a, work)
    except Failure as e:
        print(f"kill campaign: FAILED: {e}", file=sys.stderr)
        return 1
    print(f"kill campaign: all checks passed ({a.runs} kills{', disk checks' if a.disk else ''})")
    if a.workdir is None:
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
