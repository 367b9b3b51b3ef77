#!/usr/bin/env python3
"""Checks a finished study folder (results/<name>): the report exists with all its sections,
every figure it links to exists, every run has its steady-state window (chosen by MSER) and
its state points, and every analysis step left a status."""
import csv
import os
import re
import sys


def main(root):
    errors = []
    report = os.path.join(root, "report", "report.md")
    with open(report) as f:
        text = f.read()
    for section in ["## Runs and steady-state windows", "## Fitted parameters next to the paper's",
                    "## Predictions from U(y) alone", "## Run times", "## System "]:
        if section not in text:
            errors.append(f"report lacks '{section}'")
    for link in re.findall(r"\]\(([^)]+\.(?:png|svg))\)", text):
        if not os.path.exists(os.path.join(root, "report", link)):
            errors.append(f"figure {link} missing")
    with open(os.path.join(root, "report", "steady_state.csv")) as f:
        windows = list(csv.DictReader(f))
    runs = {(w["system"], w["run"]) for w in windows}
    n_runs = sum(len(fs) for _, _, fs in os.walk(os.path.join(root, "runs")))
    if len(runs) != n_runs:
        errors.append(f"{len(runs)} windows for {n_runs} runs")
    for w in windows:
        if not w["t_start_method"].startswith("MSER"):
            errors.append(f"{w['run']}: window chosen by {w['t_start_method']!r}, not MSER")
        if not float(w["t_end"]) > float(w["t_start"]):
            errors.append(f"{w['run']}: empty window")
    with open(os.path.join(root, "report", "state_points.csv")) as f:
        pts = list(csv.DictReader(f))
    if {(p["system"], p["run"]) for p in pts} != runs:
        errors.append("state_points.csv does not cover every run")
    # wall-bounded runs (unseen: walls): their table, each balance recorded and its figure
    balances = [os.path.join(d, fn) for d, _, fs in os.walk(os.path.join(root, "balance"))
                for fn in fs if fn.endswith(".status")]
    if balances and "### Wall-bounded runs" not in text:
        errors.append("report lacks '### Wall-bounded runs'")
    for st in balances:
        run = os.path.basename(st)[: -len(".status")]
        if not open(st).read().strip():
            errors.append(f"balance/{run}.status empty")
        if f"| {run} |" not in text:
            errors.append(f"the wall-bounded runs' table lacks {run}")
        if open(st).read().startswith("ok") and f"balance_{run}.png" not in text:
            errors.append(f"the report does not show the balance figure of {run}")
    for step in ["fit", "collapse"]:
        for d, _, fs in os.walk(os.path.join(root, step)):
            for fn in fs:
                if fn.endswith(".status") and not open(os.path.join(d, fn)).read().strip():
                    errors.append(f"{step}/{fn} empty")
    for e in errors:
        print("check_report:", e)
    n_fig = len(re.findall(r"\.png\)", text))
    print(f"check_report: {len(windows)} runs, {len(pts)} state points, {n_fig} figures, "
          f"{len(errors)} problems")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
