#!/usr/bin/env python3
"""Local against nonlocal Theta_s closure on the paper_xs runs (docs/reproduction/paper_xs/nonlocal.md).

Runs `densus-analyze predict` on every held-out and in-sample run of the study for each
variant (phi_J^IH: the collapse's or fixed with --phi-JIH; Theta_s closure: local, or nonlocal
with xi fitted on the in-sample IH runs only, --xi-fit), prints a markdown table of the errors
predict reports (P relative, phi RMS absolute, J, mu, Theta_s RMS relative) and the held-out
score S = mean over held-out runs of |P err|/15 % + phi/0.012 + (J + mu + Theta_s)/0.25 (each
error over its target; lower is better). Usage:
  nonlocal.py BUILD/analysis/densus-analyze STUDY_RESULTS_DIR OUT_DIR [phi_J^IH values...]
(a value `collapse` means the collapse's phi_J^IH; default: collapse 0.64)
"""
import re
import subprocess
import sys
from pathlib import Path

A, RES, OUT = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3])
JAMS = sys.argv[4:] or ["collapse", "0.64"]
SYS = "spheres_mup0.2"
HELD_OUT = ["KOL_phi0.595_k0.045", "KOL_phi0.540_k0.045"]
IN_SAMPLE = ["IH_phi0.500", "IH_phi0.550", "IH_phi0.590", "IH_phi0.600"]
TRAIN = [str(RES / "average" / SYS / f"{r}.h5") for r in IN_SAMPLE]
TARGETS = (15.0, 0.012, 0.25, 0.25, 0.25)
OUT.mkdir(parents=True, exist_ok=True)

pat = re.compile(r"P error (\S+) %\): RMS absolute error phi (\S+); RMS relative error J (\S+), "
                 r"mu (\S+), Theta_s (\S+)")
xi_pat = re.compile(r"Theta_s closure: nonlocal.*xi = (\S+) a \(fitted on.*xi = \S+ \+- (\S+), "
                    r"per run ([^;]+);")
rows, xis, scores = [], {}, {}
for jam in JAMS:
    jopt = [] if jam == "collapse" else ["--phi-JIH", jam]
    for closure, copt in (("local", []), ("nonlocal", ["--xi-fit", *TRAIN])):
        key = (jam, closure)
        scores[key] = 0.0
        for run in HELD_OUT + IN_SAMPLE:
            out = OUT / f"{run}_{jam}_{closure}"
            cmd = [A, "predict", "--relations", str(RES / "collapse" / f"{SYS}.h5"), "--measured",
                   str(RES / "average" / SYS / f"{run}.h5"), "--bands", "0", *jopt, *copt,
                   "-o", str(out)]
            p = subprocess.run(cmd, capture_output=True, text=True)
            m = pat.search(p.stdout)
            if not m:
                err = (p.stderr.strip().splitlines() or ["?"])[-1][:120]
                rows.append((run, jam, closure, f"failed: {err} | | | |"))
                scores[key] = float("nan")
                continue
            x = xi_pat.search(p.stdout)
            if x:
                xis[jam] = (float(x.group(1)), float(x.group(2)), x.group(3))
            e = [abs(float(v)) for v in m.groups()]
            if run in HELD_OUT:
                scores[key] += sum(v / t for v, t in zip(e, TARGETS)) / len(HELD_OUT)
            P = float(m.group(1))
            rows.append((run, jam, closure,
                         f"{P:+.1f} | {e[1]:.4f} | {e[2]:.2f} | {e[3]:.3f} | {e[4]:.2f}"))
for jam, (xi, err, per) in xis.items():
    print(f"xi fitted on the in-sample runs (phi_J^IH {jam}): {xi:.3g} +- {err:.2g} a "
          f"(per run {per})")
print()
print("| run | set | phi_J^IH | Theta_s closure | P error % | phi RMS abs | J | mu | Theta_s |")
print("|---|---|---|---|---|---|---|---|---|")
for run, jam, closure, v in sorted(rows, key=lambda r: (r[0] not in HELD_OUT, r[0], r[1], r[2])):
    print(f"| {run} | {'held-out' if run in HELD_OUT else 'in-sample'} | {jam} | {closure} | {v} |")
print()
print("| phi_J^IH | Theta_s closure | held-out score S |")
print("|---|---|---|")
for (jam, closure), s in scores.items():
    print(f"| {jam} | {closure} | {s:.2f} |")
