#!/usr/bin/env python3
"""RMS relative J error of predictions split at a measured J: the quiet bins beside the
stagnation planes (J_meas < J_CUT) and the rest (docs/reproduction/paper_xs/nonlocal.md).

Usage: j_split.py J_CUT PREDICTION.h5...   (files written by nonlocal.py)
"""
import sys

import h5py
import numpy as np

cut = float(sys.argv[1])
print(f"| prediction | bins with J_meas < {cut:g} | J RMS there | J RMS elsewhere | largest single-bin J error |")
print("|---|---|---|---|---|")
for f in sys.argv[2:]:
    h = h5py.File(f, "r")
    pj = np.array(h["prediction/J"])
    mj = np.array(h["measured/J"])
    r = (pj - mj) / mj
    q = mj < cut
    rms = lambda v: float(np.sqrt(np.mean(v ** 2))) if v.size else float("nan")
    name = f.split("/")[-1].removesuffix(".h5")
    print(f"| {name} | {int(q.sum())} | {rms(r[q]):.2f} | {rms(r[~q]):.2f} | {np.max(np.abs(r)):.1f} |")
