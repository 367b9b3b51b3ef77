"""SPEC §3.1-3.2 written out independently in numpy (not via densus), and the plumbing the
yade test scripts share: sys.path for densus/densus_yade, and failing with exit status 1."""
import math
import os
import sys
import traceback

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
BUILD = os.environ.get("DENSUS_BUILD", os.path.join(ROOT, "build"))
for p in (os.path.join(BUILD, "python"), os.path.join(ROOT, "yade-pkg")):
    if p not in sys.path:
        sys.path.insert(0, p)


def lubrication(xi, xj, vi, vj, wi, wj, ai, aj, eta=1.0, h_c=1e-3, h_out=0.5, log_term=True):
    """Force on i, torque on i, torque on j of the SPEC §3.2 pair (xj: the image used)."""
    d = np.asarray(xj, float) - np.asarray(xi, float)
    r = np.linalg.norm(d)
    n = d / r
    h = r - ai - aj
    amin = min(ai, aj)
    zero = np.zeros(3)
    if h > h_out * amin:
        return zero, zero, zero
    he = max(h, h_c * amin)
    v = (np.asarray(vj, float) - np.asarray(vi, float)) - np.cross(
        ai * np.asarray(wi, float) + aj * np.asarray(wj, float), n)
    vn = np.dot(v, n) * n
    vt = v - vn
    f = 6 * math.pi * eta * (ai * aj / (ai + aj)) ** 2 / he * vn
    ti, tj = zero.copy(), zero.copy()
    if log_term:
        b = aj / ai
        ft = (6 * math.pi * eta * ai * 4 * b * (2 + b + 2 * b * b) / (15 * (1 + b) ** 3)
              * math.log(amin / he) * vt)
        f = f + ft
        ti = ai * np.cross(n, ft)
        tj = aj * np.cross(n, ft)
    return f, ti, tj


def run(main):
    """Runs main(); any failure prints the traceback and exits with status 1 (yade -x would
    otherwise drop into its shell or exit 0)."""
    try:
        main()
    except BaseException:  # noqa: BLE001  (report and fail for anything, incl. SystemExit)
        traceback.print_exc()
        sys.stdout.flush()
        os._exit(1)
    print("OK")
    sys.stdout.flush()
    os._exit(0)


def close(name, got, want, rtol, atol=0.0):
    got, want = np.asarray(got, float), np.asarray(want, float)
    err = np.max(np.abs(got - want))
    tol = atol + rtol * np.max(np.abs(want))
    print(f"{name}: got {np.array2string(got, precision=10)} want "
          f"{np.array2string(want, precision=10)} (max err {err:.3e}, tol {tol:.3e})")
    if not err <= tol:
        raise AssertionError(f"{name}: max error {err:.3e} > {tol:.3e}")
