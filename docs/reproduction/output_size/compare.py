"""The profiles of before.csv (snapshots every 0.01 strain) against after.csv (in-run sums
every 0.1 strain) of the same trajectory (run.sh): per quantity, the mean |difference| in
units of the combined error and the fraction of bins within two combined errors.
Usage: /usr/bin/python3 compare.py before.csv after.csv"""
import sys

import numpy as np

before, after = (np.genfromtxt(f, delimiter=",", names=True) for f in sys.argv[1:3])
print("quantity     mean|z|  |z|<2")
for q in ("phi_overlap", "ux", "P_local", "mu", "J", "Theta_s"):
    z = (after[q] - before[q]) / np.hypot(after[q + "_err"], before[q + "_err"])
    print(f"{q:12s} {np.mean(np.abs(z)):7.2f}  {np.mean(np.abs(z) < 2):5.2f}")
