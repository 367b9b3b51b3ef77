#!/bin/bash
# The same Kolmogorov run of the small config (spheres mu_p 0.2, phi_bar 0.55, box 10x40x10,
# kappa 0.06, strain 24) with the output of before (snapshots every 0.01 strain, float64, no
# in-run sums) and with the workflow's output settings (workflow/rules/common.smk OUTPUT).
cd /work/main
common="--phi 0.55 --mu-p 0.2 --kappa 0.06 --box 10 40 10 --strain 24 --seed 1 --quiet"
PYTHONPATH=build/python nice /usr/bin/python3 scripts/kolmogorov.py $common --profile-every 0 \
  --out /work/studies/size_check/before.h5 &
PYTHONPATH=build/python nice /usr/bin/python3 scripts/kolmogorov.py $common --precision float32 \
  --compress --snapshot-every 43400 --observable-every 434 --profile-every 2170 \
  --out /work/studies/size_check/after.h5 &
wait
