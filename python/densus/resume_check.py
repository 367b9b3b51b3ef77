"""--resume must continue the same run: the parameters given now are compared with those the
run file records (every /parameters attribute that defines the physics or the output)."""
import math
import os

from .parameters import MAY_DIFFER as _MAY_DIFFER
from .parameters import OPTIONS as _OPTIONS

# Which parameters --resume may change (the command line, how long to run, how often to
# checkpoint, where particles sit in memory) and the options that set the others, for the
# message, come from the parameter table (densus.parameters).


def _same(a, b):
    if isinstance(a, float) or isinstance(b, float):
        try:
            return float(a) == float(b) or (math.isnan(float(a)) and math.isnan(float(b)))
        except (TypeError, ValueError):
            return False
    return str(a) == str(b)


def check_same_run(out, parameters):
    """Raises ValueError naming the first parameter that differs from the run in `out`."""
    import h5py
    try:
        f = h5py.File(out, "r", swmr=True)
    except OSError:
        try:
            f = h5py.File(out, "r")
        except OSError as e:
            raise ValueError(f"--resume: cannot read the run file {out} ({e}); "
                             "start the run again without --resume") from None
    with f:
        if "parameters" not in f:
            raise ValueError(f"--resume: {out} is not a densus run file (no /parameters)")
        stored = dict(f["parameters"].attrs)
    # Options a user sets come first, so the message names the one that was changed (a new
    # --seed also changes the packing's derived numbers, e.g. packing_min_gap).
    keys = [k for k in _OPTIONS if k in parameters] + [k for k in parameters if k not in _OPTIONS]
    for key in keys:
        value = parameters[key]
        if key in _MAY_DIFFER or key not in stored:
            continue
        old = stored[key]
        old = old.decode() if isinstance(old, bytes) else old
        if hasattr(old, "item"):
            old = old.item()
        new = int(value) if isinstance(value, bool) else value
        if not _same(old, new):
            option = f" ({_OPTIONS[key]})" if key in _OPTIONS else ""
            raise ValueError(f"--resume: {key}{option} = {_fmt(new)} differs from the "
                             f"checkpointed run's {_fmt(old)}; resume with the original options "
                             "or start a new run (another --out)")


def _fmt(v):
    return f"{v:.10g}" if isinstance(v, float) else repr(v)


def restore_newest(scene, ckpt):
    """Restores `ckpt`, or, if it cannot be read (damaged by the disk or by hand), the
    previous checkpoint `ckpt.prev` that save_checkpoint keeps (as GROMACS keeps
    state_prev.cpt); the run then recomputes a little more, to the same result."""
    import sys

    from . import _densus as core
    prev = ckpt[:-3] + ".prev.h5"
    try:
        core.restore_checkpoint(scene, ckpt)
        return
    except OSError as e:
        if not os.path.exists(prev):
            raise ValueError(f"--resume: the checkpoint {ckpt} is damaged ({e}) and there is no "
                             "previous one: start the run again without --resume") from None
        print(f"--resume: the checkpoint {ckpt} is damaged ({e}); using the previous one, "
              f"{prev}", file=sys.stderr)
    try:
        core.restore_checkpoint(scene, prev)
    except OSError as e:
        raise ValueError(f"--resume: both checkpoints {ckpt} and {prev} are damaged ({e}): "
                         "start the run again without --resume") from None
