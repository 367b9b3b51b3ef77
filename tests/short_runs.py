"""Short sphere and rod runs made by scripts/shear.py, and a failure list, for the standalone
checks that open run files in outside programs (tests/h5md, tests/paraview)."""
import os
import subprocess
import sys

SHEAR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts", "shear.py")
RUNS = {
    "spheres": ["--phi", "0.5", "--mu-p", "0.2", "--shear-rate", "0.01", "--n", "100",
                "--strain", "0.02", "--no-log-term", "--snapshot-every", "20"],
    "rods": ["--rods", "--aspect-ratio", "2", "--phi", "0.5", "--shear-rate", "0.01",
             "--n", "60", "--strain", "0.02", "--snapshot-every", "20"],
}
failures = []


def check(ok, what):
    """Records (and prints) a failed check; returns ok, so that callers can skip what follows."""
    if not ok:
        failures.append(what)
        print("FAIL:", what)
    return ok


def make_run(work, label):
    """RUNS[label] on one thread into WORK/LABEL.h5 (with its .xdmf); returns the path."""
    h5 = os.path.join(work, label + ".h5")
    subprocess.run([sys.executable, SHEAR, *RUNS[label], "--threads", "1", "--quiet",
                    "--out", h5], check=True, timeout=120, capture_output=True,
                   env=dict(os.environ, OMP_NUM_THREADS="1"))
    return h5
