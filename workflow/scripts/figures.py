#!/usr/bin/env python3
"""Figures of one system: `densus-analyze report` on the results whose step succeeded.

Each result is named by its status file (`X.status` from try_step.py, result `X.h5`); failed
steps are left out of the figures and listed at the top of the report instead, so a collapse
or prediction that did not work never stops the workflow.
"""
import argparse
import os
import subprocess
import sys


def status(path):
    with open(path) as f:
        return f.read().strip()


def spanning_first(paths):
    """`densus-analyze report` draws the first three profile files only: put first the
    sinusoidal (IH_) runs of lowest, middle and highest phi_bar, so the three span the series."""
    ih = sorted((p for p in paths if os.path.basename(p).startswith("IH_")),
                key=lambda p: os.path.basename(p))  # IH_phi0.550.h5: name order is phi order
    pick = [ih[0], ih[len(ih) // 2], ih[-1]] if len(ih) >= 3 else ih
    pick = list(dict.fromkeys(pick))
    return pick + [p for p in paths if p not in pick]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--analyze", required=True)
    ap.add_argument("--title", default="")
    ap.add_argument("--fit", required=True, help="status file of fit")
    ap.add_argument("--collapse", required=True, help="status file of collapse")
    ap.add_argument("--predictions", nargs="*", default=[], help="status files of predict")
    ap.add_argument("--profiles", nargs="*", default=[], help="profile files to draw")
    ap.add_argument("-o", "--output", required=True)
    a = ap.parse_args(argv)
    os.makedirs(a.output, exist_ok=True)
    failed = []
    cmd = [a.analyze, "report", "-o", a.output, "--title", a.title]
    for opt, st in (("--fit", a.fit), ("--collapse", a.collapse)):
        s = status(st)
        if s == "ok":
            cmd += [opt, st[: -len(".status")] + ".h5"]
        else:
            failed.append((st, s))
    ok_pred = []
    for st in a.predictions:
        s = status(st)
        if s == "ok":
            ok_pred.append(st[: -len(".status")] + ".h5")
        else:
            failed.append((st, s))
    if ok_pred:
        cmd += ["--prediction"] + ok_pred
    if a.profiles:
        cmd += ["--profiles"] + spanning_first(a.profiles)
    print("$ " + " ".join(cmd), flush=True)
    rc = subprocess.call(cmd)
    report = os.path.join(a.output, "report.md")
    if rc != 0:
        failed.append(("densus-analyze report", f"failed (exit {rc})"))
        with open(report, "w") as f:
            f.write(f"# {a.title}\n\nThe figures could not be drawn (see the workflow log).\n")
    if failed:
        with open(report) as f:
            body = f.read()
        head, _, rest = body.partition("\n")
        note = "\n**Steps that did not succeed** (left out of the figures):\n\n" + "".join(
            f"- `{os.path.basename(p)}`: {s}\n" for p, s in failed) + "\n"
        with open(report, "w") as f:
            f.write(head + "\n" + note + rest)
    return 0


if __name__ == "__main__":
    sys.exit(main())
