"""Command-line pieces shared by the scene scripts in scripts/: common options, their
post-processing, and the closing rheology summary."""
import os
import sys

from . import _densus as core
from . import parameters as table


def add_common_arguments(ap, out_default):
    """Options every scene script has (material, particles, output, run control). The run
    parameters' options, defaults and help come from the parameter table (densus.parameters);
    the others (threads, output, resume) are not recorded as run parameters."""
    for name in ("phi_target", "mu_p", "rods", "aspect_ratio", "seed", "log_term",
                 "ambient_strain", "integrator", "dt"):
        table.add_option(ap, name)
    # The run length comes from --strain alone; an interval longer than the run writes the
    # first and the last step only (the last step is always written).
    for name in ("snapshot_every", "observable_every", "checkpoint_every"):
        table.add_option(ap, name)
    # What is written besides snapshots and observables (densus.output): the in-run profile
    # sums, and the precision of the per-particle series.
    for name in ("profile_every", "profile_bin_width", "profile_delta", "precision"):
        table.add_option(ap, name)
    ap.add_argument("--threads", type=int, default=None, help="OpenMP threads")
    table.add_option(ap, "sort_every")
    ap.add_argument("--out", default=out_default)
    ap.add_argument("--resume", action="store_true", help="continue from <out>.checkpoint.h5")
    ap.add_argument("--compress", action="store_true",
                    help="lossless compression (shuffle + deflate) of the per-particle series")
    ap.add_argument("--quiet", action="store_true")


# Checked here, under their option names, against the table's ranges; the other options are
# checked where the scene uses them (densus.scenes, the engine), so that the Python API gets
# the same checks.
_CHECKED_OPTIONS = ("seed", "sort_every", "snapshot_every", "observable_every",
                    "checkpoint_every", "profile_every", "profile_bin_width", "profile_delta")


def apply_common_arguments(a):
    """Threads, the friction default for rods, the output folder."""
    if a.threads is not None:
        if not 1 <= a.threads <= MAX_THREADS:
            raise ValueError(f"--threads = {a.threads} is invalid: must be in [1, {MAX_THREADS}]")
        core.set_num_threads(a.threads)
    table.check_option(a, "seed")
    warning = shared_cpu_warning(core.get_num_threads())
    if warning and not a.quiet:
        print(warning, file=sys.stderr)
    if a.mu_p is None:
        a.mu_p = 0.0 if a.rods else 0.2
    for name in _CHECKED_OPTIONS[1:]:
        table.check_option(a, name)
    check_output_path(a.out)


MAX_THREADS = 1024
# Measured on the 2-core development machine (scripts/shear.py, phi 0.5, N 2000 and 32000):
# ~2.2 kB of memory and ~80 us of packing per sphere; denser states hold more pairs.
BYTES_PER_SPHERE = 3000
PACKING_SECONDS_PER_SPHERE = 8e-5
_SPHERE_VOLUME = 4.0 / 3.0 * 3.141592653589793
# mean volume of the bidisperse spheres (radii 1 and SIZE_RATIO in equal numbers)
_MEAN_SPHERE_VOLUME = _SPHERE_VOLUME * (1.0 + core.SIZE_RATIO ** 3) / 2.0


def memory_available():
    """Bytes of memory available to a new process (Linux /proc/meminfo), None if unknown."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return None


def check_run_size(a, box=None, stream=sys.stderr, label=None):
    """Refuses, naming the option, a run whose particles cannot fit in this machine's memory,
    and announces the memory and packing time of a large one before the packer starts (it
    prints nothing while it works). label: the option the message names (default: the box)."""
    import math
    if a.rods and not (math.isfinite(a.aspect_ratio) and 1 <= a.aspect_ratio <= 1000 and
                       abs(2 * a.aspect_ratio - round(2 * a.aspect_ratio)) < 1e-9):
        return  # the packer names the bad aspect ratio
    if getattr(a, "n", None):
        option = f"--n {a.n}"
        n = a.n * ((int(round(2 * a.aspect_ratio)) - 1) if a.rods else 1)
    elif box is not None and all(math.isfinite(e) and e > 0 for e in box) and \
            math.isfinite(a.phi) and 0 < a.phi <= 1:
        option = label or "--box " + " ".join(f"{e:g}" for e in box)
        volume = box[0] * box[1] * box[2]
        n = a.phi * volume / (_SPHERE_VOLUME if a.rods else _MEAN_SPHERE_VOLUME)
    else:
        return  # the scene's own checks name what is wrong
    need = n * BYTES_PER_SPHERE
    have = memory_available()
    if have is not None and need > 0.9 * have:
        raise ValueError(f"{option} is too large for this machine: ~{n:.3g} spheres need "
                         f"~{need / 1e9:.3g} GB of memory (~{BYTES_PER_SPHERE // 1000} kB a "
                         "sphere), more than the memory available")
    if n >= 200000 and not a.quiet:
        print(f"large run ({option}): ~{n:.3g} spheres, ~{need / 1e9:.2g} GB of memory, "
              f"packing ~{_minutes(n * PACKING_SECONDS_PER_SPHERE)} (estimates)",
              file=stream, flush=True)


def _minutes(seconds):
    return f"{seconds:.0f} s" if seconds < 120 else f"{seconds / 60:.0f} min"


def shared_cpu_warning(threads, load=None, cpus=None):
    """A warning when `threads` OpenMP threads would share busy CPUs: the threads wait for
    each other at every barrier by spinning, and a spinning thread that loses its CPU to
    another job stalls the rest (measured: a 2-thread run 10-20x slower than a 1-thread run on
    a loaded 2-core machine). None when there is room."""
    load = os.getloadavg()[0] if load is None else load
    cpus = (os.cpu_count() or 1) if cpus is None else cpus
    if threads <= 1 or load + threads <= cpus + 0.5:
        return None
    return (f"warning: {threads} threads with load average {load:.1f} on {cpus} CPUs: threads "
            "that share busy CPUs run many times slower (spinning barriers); use --threads 1, "
            "or OMP_WAIT_POLICY=passive")


def check_output_path(out):
    """Fails at once, before the packing is built, if `out` cannot be written."""
    import tempfile
    folder = os.path.dirname(out) or "."
    if os.path.isdir(out):
        raise ValueError(f"--out {out} is a directory: give a file name, e.g. {out}/run.h5")
    try:
        if os.path.exists(folder) and not os.path.isdir(folder):
            raise NotADirectoryError(20, "Not a directory")
        os.makedirs(folder, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as e:
        raise ValueError(f"--out {out}: cannot write in {folder} ({e.strerror or e})") from None


def io_error_message(out, error):
    """One line for a failed write (disk full, folder gone read-only) that says what to do."""
    import shutil
    folder = os.path.dirname(os.path.abspath(out))
    text = f"writing {out} failed: {error}"
    try:
        free = shutil.disk_usage(folder).free
        if free < 4 << 20:
            text += f" (the file system of {folder} is full: {free} bytes free)"
    except OSError:
        pass
    if os.path.exists(out + ".checkpoint.h5"):
        text += f"; the last checkpoint {out}.checkpoint.h5 is intact: free space and rerun with --resume"
    return text


def output_arguments(a):
    """The keyword arguments of densus.scenes.run for the output options."""
    return dict(compress=a.compress, profile_every=a.profile_every,
                profile_bin_width=a.profile_bin_width, profile_delta=a.profile_delta,
                precision=a.precision)


def default_snapshot_every(a, scene):
    """One snapshot per 0.01 strain (max shear rate x time) unless given."""
    steps_per_strain = 1.0 / (scene.flow.max_shear_rate * scene.dt)
    return a.snapshot_every or max(1, int(round(0.01 * steps_per_strain)))


# Whole-box averages that mean something for every flow; sigma_xy, mu and J only for
# homogeneous shear (in the sinusoidal flow the shear rate changes sign across the box, so
# the box-averaged sigma_xy is ~0 by symmetry, not a rheological result).
_ALWAYS = ["pressure", "contact_number", "max_stokes_number"]
_HOMOGENEOUS = ["pressure", "shear_stress", "mu", "viscous_number", "contact_number",
                "max_stokes_number"]


def summarize(path, stream=sys.stdout):
    """Prints the time-averaged observables of the second half of the run that are meaningful
    for its flow."""
    import h5py
    import numpy as np
    with h5py.File(path, "r") as f:
        obs = f["observables"]
        flow = f["parameters"].attrs.get("flow", "simple_shear")
        flow = flow.decode() if isinstance(flow, bytes) else str(flow)
        n = len(obs["mu/value"])
        half = slice(n // 2, n)
        print(f"{path}: {flow}, {n} observable samples, strain {obs['strain/value'][-1]:.4f}",
              file=stream)
        names = _HOMOGENEOUS if flow == "simple_shear" else _ALWAYS
        if "volume_fraction" in obs:  # pressure-imposed: phi is a result
            names = names + ["volume_fraction"]
        for name in names:
            v = obs[name + "/value"][half]
            print(f"  {name:18s} mean {np.mean(v): .5g}  (second half of the run, {len(v)} samples)",
                  file=stream)
        if "wall_stress_bottom" in obs:  # walls: the stress each wall takes (force / Lx Lz)
            par = f["parameters"].attrs
            area = float(par["Lx"]) * float(par["Lz"])
            for wall in ("bottom", "top"):
                t = obs[f"wall_stress_{wall}/value"][half]
                print(f"  wall {wall:6s} shear stress {np.mean(t[:, 0]): .5g}  normal stress "
                      f"{np.mean(t[:, 1]): .5g}  (force / Lx Lz on the wall)", file=stream)
            d = obs["drag_force/value"][half][:, 0]
            print(f"  drag on the suspension / Lx Lz {np.mean(d) / area: .5g}  (steady: the sum "
                  "of the walls' shear stresses)", file=stream)
        if flow != "simple_shear":
            print(f"  inhomogeneous flow: profiles of phi, stress, mu and J across y with\n"
                  f"    build/analysis/densus-analyze profiles {path} -o PROFILES.h5", file=stream)


def report_run_errors(prog, out, error):
    """Exit status of a scene script whose run raised `error`: prints one line and returns 2
    for bad input and blow-ups, 130 for an interrupt (Ctrl-C: the shell's status for SIGINT);
    for I/O errors (disk full, read-only folder, damaged
    checkpoint) prints the cause and exits at once, since HDF5's own exit handler would retry
    flushing the file whose write failed and can crash (everything worth keeping is closed)."""
    if isinstance(error, OSError):
        print(f"{prog}: error: {io_error_message(out, error)}", file=sys.stderr)
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(2)
    if isinstance(error, KeyboardInterrupt):
        print(f"{prog}: {error}", file=sys.stderr)
        return 130
    print(f"{prog}: error: {error}", file=sys.stderr)
    return 2
