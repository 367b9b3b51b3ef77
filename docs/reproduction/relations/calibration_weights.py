#!/usr/bin/env python3
"""Every calibration weighting of `predict` on the held-out runs of the reduced-scale study.

The relations are this folder's <system>.h5; the held-out profiles are the committed seed
averages (tests/analysis/data/small_seeds) where committed, else rebuilt from state_points.csv
(make_inputs.py --heldout). Paper weights, no bands, l_d given (the profile files predate it);
the two-harmonic run on bins of 2a (--nbins 20, the workflow's predict_nbins). Prints a markdown
table: P error, RMS |phi error|, RMS relative J, mu, Theta_s errors against the measured profile,
and the closure/data ratios of the per-interval check (predict's <prefix>_closure_check.csv).
    /usr/bin/python3 docs/reproduction/relations/calibration_weights.py \
        --analyze build/analysis/densus-analyze --work /tmp/calibration_weights
"""
import argparse
import csv
import math
import os
import re
import subprocess

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
SS = os.path.join(ROOT, "tests", "analysis", "data", "small_seeds")
WEIGHTS = ["bins", "phi-intervals", "errors", "with-homogeneous"]


def runs(work):
    h = os.path.join(work, "heldout")
    return [
        ("spheres_mup0.2", "KOL_phi0.540_k0.045", os.path.join(h, "spheres_mup0.2_KOL_phi0.540_k0.045.h5"),
         1.56, []),
        ("spheres_mup0.2", "TH_phi0.575_k0.044_0.008", os.path.join(SS, "TH_phi0.575_k0.044_0.008.h5"),
         1.56, ["--table", os.path.join(SS, "TH_flow.csv"), "--nbins", "20"]),
        ("spheres_mup0.5", "KOL_phi0.540_k0.060", os.path.join(h, "spheres_mup0.5_KOL_phi0.540_k0.060.h5"),
         1.56, []),
        ("rods_ar1.5", "KOL_phi0.580_k0.048", os.path.join(SS, "rods_KOL_phi0.580_k0.048.h5"), 0.844, []),
    ]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--analyze", required=True)
    ap.add_argument("--work", required=True)
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    subprocess.run(["/usr/bin/python3", os.path.join(HERE, "make_inputs.py"), "--out",
                    os.path.join(a.work, "points"), "--heldout", os.path.join(a.work, "heldout")],
                   check=True, capture_output=True)
    pat = re.compile(r"P error ([-0-9.e+]+) %\): RMS absolute error phi ([0-9.e+-]+); RMS relative "
                     r"error phi [0-9.e+-]+, J ([0-9.e+-]+), mu ([0-9.e+-]+), Theta_s ([0-9.e+-]+)")
    print("| system | run | weights | P err | phi | J | mu | Theta_s | closure/data, flowing "
          "intervals: worst J / mu / Theta_s | within 15 % (J, mu, Theta_s) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for system, run, measured, ld, extra in runs(a.work):
        for w in WEIGHTS:
            out = os.path.join(a.work, f"{system}_{run}_{w}")
            cmd = [a.analyze, "predict", "--relations", os.path.join(HERE, system + ".h5"),
                   "--measured", measured, "--weights", "paper", "--bands", "0", "--drag-length",
                   str(ld), "--calibration-weights", w, "-o", out] + extra
            p = subprocess.run(cmd, capture_output=True, text=True)
            m = pat.search(p.stdout)
            if p.returncode or not m:
                print(f"| {system} | {run} | {w} | no solution | | | | | | |")
                continue
            P, ph, J, mu, th = map(float, m.groups())
            rows = [r for r in csv.DictReader(open(out + "_closure_check.csv"))
                    if float(r["flowing"]) > 0]
            keys = ("J_ratio", "mu_ratio", "Theta_s_ratio")
            worst = [max((float(r[k]) for r in rows), key=lambda x: abs(math.log(x))) for k in keys]
            within = [sum(abs(float(r[k]) - 1) <= 0.15 for r in rows) for k in keys]
            print(f"| {system} | {run} | {w} | {P:+.0f} % | {ph:.3f} | {J:.2f} | {mu:.2f} | "
                  f"{th:.2f} | {worst[0]:.2f} / {worst[1]:.2f} / {worst[2]:.2f} | "
                  f"{within[0]}, {within[1]}, {within[2]} of {len(rows)} |")


if __name__ == "__main__":
    main()
