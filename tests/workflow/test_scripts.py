"""Helper scripts of the workflow: exact outputs and failure recording."""
import math
import os
import subprocess
import sys

WF = os.environ.get("DENSUS_WORKFLOW", os.path.join(os.path.dirname(__file__), "..", "..", "workflow"))
SCRIPTS = os.path.join(WF, "scripts")


def run(*args):
    return subprocess.run([sys.executable, *args], capture_output=True, text=True)


def test_two_harmonic_exact(tmp_path):
    eng, tab = tmp_path / "u.txt", tmp_path / "u.csv"
    p = run(os.path.join(SCRIPTS, "two_harmonic.py"), "--kappa1", "0.03", "--kappa2", "-0.01",
            "--Ly", "40", "--samples", "16", "--engine", str(eng), "--table", str(tab))
    assert p.returncode == 0, p.stderr
    us = [float(x) for x in eng.read_text().splitlines() if not x.startswith("#")]
    rows = [r.split(",") for r in tab.read_text().splitlines()[1:]]
    assert len(us) == len(rows) == 16
    for k, (u, (y, ut)) in enumerate(zip(us, rows)):
        yk = k * 40 / 16
        exact = 0.03 * math.sin(2 * math.pi * yk / 40) - 0.01 * math.sin(4 * math.pi * yk / 40)
        assert float(y) == yk and abs(u - exact) < 1e-15 and float(ut) == u


def test_two_harmonic_bad_input(tmp_path):
    p = run(os.path.join(SCRIPTS, "two_harmonic.py"), "--kappa1", "1", "--kappa2", "1", "--Ly",
            "-1", "--engine", str(tmp_path / "a"), "--table", str(tmp_path / "b"))
    assert p.returncode == 2 and "--Ly = -1.0 is invalid: must be > 0" in p.stderr
    assert "Traceback" not in p.stderr


def test_try_step_records_failure(tmp_path):
    st, log = tmp_path / "x.status", tmp_path / "x.log"
    p = run(os.path.join(SCRIPTS, "try_step.py"), str(st), str(log), "--", sys.executable, "-c",
            "import sys; print('some output'); sys.exit('densus-analyze: error: no root')")
    assert p.returncode == 0
    assert st.read_text() == "failed (exit 1): densus-analyze: error: no root\n"
    assert "some output" in log.read_text()


def test_try_step_records_success(tmp_path):
    st, log = tmp_path / "x.status", tmp_path / "x.log"
    p = run(os.path.join(SCRIPTS, "try_step.py"), str(st), str(log), "--", sys.executable, "-c", "pass")
    assert p.returncode == 0 and st.read_text() == "ok\n"


def test_try_step_missing_program(tmp_path):
    st = tmp_path / "x.status"
    run(os.path.join(SCRIPTS, "try_step.py"), str(st), str(tmp_path / "l"), "--", "/nonexistent/x")
    assert st.read_text().startswith("failed (exit 127)")
