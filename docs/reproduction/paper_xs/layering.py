"""Densest bins of the paper_xs inhomogeneous runs: single seeds, their average, bins of 2a.

Usage: layering.py STUDY_RESULTS_DIR [RUN]   (docs/reproduction/paper_xs/nonlocal.md)
"""
import h5py, numpy as np, sys
from pathlib import Path
R = Path(sys.argv[1]); S = "spheres_mup0.2"
runs = ["IH_phi0.500", "IH_phi0.550", "IH_phi0.590", "IH_phi0.600", "KOL_phi0.540_k0.045", "KOL_phi0.595_k0.045"]
def get(f):
    h = h5py.File(f, "r")["profiles"]
    return np.array(h["phi_overlap"]), np.array(h["phi"]), np.array(h["phi_overlap_err"])
print("| run | max phi_overlap s1 | s2 | mean of the two maxima | max of the seed average | seed average on bins of 2a | max centre phi s1 (layers) |")
print("|---|---|---|---|---|---|---|")
for r in runs:
    o1, c1, _ = get(R / "profiles" / S / f"{r}_s1.h5")
    o2, c2, _ = get(R / "profiles" / S / f"{r}_s2.h5")
    oa, ca, ea = get(R / "average" / S / f"{r}.h5")
    pair = lambda v: 0.5 * (v[0::2] + v[1::2])
    print(f"| {r} | {o1.max():.4f} | {o2.max():.4f} | {0.5*(o1.max()+o2.max()):.4f} | {oa.max():.4f} | {max(pair(oa).max(), pair(np.roll(oa, 1)).max()):.4f} | {c1.max():.4f} |")
r = sys.argv[2] if len(sys.argv) > 2 else "IH_phi0.600"
o1, c1, e1 = get(R / "profiles" / S / f"{r}_s1.h5"); o2, c2, e2 = get(R / "profiles" / S / f"{r}_s2.h5"); oa, ca, ea = get(R / "average" / S / f"{r}.h5")
i = int(np.argmax(oa))
print(f"\n{r}: bins around the densest of the seed average (y, overlap s1 +- err, s2, average, centre s1)")
for l in range(i - 5, i + 6):
    l %= len(oa)
    print(f"{l+0.5:5.1f} {o1[l]:.4f}+-{e1[l]:.4f} {o2[l]:.4f} {oa[l]:.4f} {c1[l]:.4f}")
