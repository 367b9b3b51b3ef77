"""Progress display for long runs: step, strain, steps/s, time left, current P (and mu, J in
homogeneous shear), contact number."""
import sys
import time

from . import _densus as core


class Progress:
    """Prints one status line per update (rewritten in place on a terminal)."""

    def __init__(self, total_steps, first_step=0, stream=None, every_seconds=2.0):
        self.total = total_steps
        self.first = first_step
        self.stream = stream or sys.stderr
        self.every = every_seconds
        self.t0 = time.monotonic()
        self.last = -1e9
        self.tty = self.stream.isatty()

    def update(self, scene, force=False):
        now = time.monotonic()
        if not force and now - self.last < self.every:
            return
        self.last = now
        obs = scene.observables()
        done = scene.step - self.first
        rate = done / max(now - self.t0, 1e-9)
        left = (self.total - scene.step) / rate if rate > 0 else float("inf")
        # Box-averaged mu and J mean something only in homogeneous shear (in the sinusoidal
        # flow the shear rate changes sign across the box).
        homogeneous = scene.flow.name == "simple_shear"
        rheology = (f"mu {obs.mu:.4f}  P {obs.pressure:.4g}  J {obs.viscous_number:.3g}"
                    if homogeneous else f"P {obs.pressure:.4g}")
        # Under pressure control phi is a result: show it.
        if scene.updaters:  # (they change the box)
            rheology += f"  phi {obs.phi:.4f}"
        line = (f"step {scene.step}/{self.total}  strain {obs.strain:.4f}  "
                f"{rate:,.0f} steps/s  left {_fmt(left)}  {rheology}  "
                f"Z {obs.contact_number:.2f}")
        if self.tty:
            self.stream.write("\r" + line + "\033[K")
        else:
            self.stream.write(line + "\n")
        self.stream.flush()

    def close(self, scene):
        self.update(scene, force=True)
        if self.tty:
            self.stream.write("\n")


class ProgressOperation(core.Engine):
    """The progress display as an after-step operation of the scene (Scene.add_after_step):
    it shows `progress` (a Progress; None: nothing shown) when its trigger fires. Being Python,
    it is also where Ctrl-C reaches a run: the interrupt is raised from it, between two
    complete steps."""

    def __init__(self, progress=None):
        core.Engine.__init__(self, core.Stage.after_step)
        self.progress = progress

    def apply(self, scene):
        if self.progress is not None:
            self.progress.update(scene)


def _fmt(seconds):
    if seconds == float("inf"):
        return "?"
    seconds = int(seconds)
    h, rem = divmod(seconds, 3600)
    m, s = divmod(rem, 60)
    return f"{h}h{m:02d}m{s:02d}s" if h else f"{m}m{s:02d}s"
