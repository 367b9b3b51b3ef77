#!/usr/bin/env bash
# The main job on a small default (a few minutes on 2 cores):
#   1. simulate a short homogeneous shear run and print its rheology;
#   2. simulate a short sinusoidal (Kolmogorov) run;
#   3. analyse both (densus-analyze profiles) and draw the profiles (PNG + SVG).
# Everything lands in runs/demo*. Extra arguments go to both scene scripts.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
mkdir -p runs
py=/usr/bin/python3
$py scripts/shear.py --phi 0.55 --mu-p 0.2 --shear-rate 0.005 --n 500 --strain 0.1 \
  --seed 1 --no-log-term --out runs/demo_shear.h5 "$@"
$py scripts/kolmogorov.py --phi 0.5 --mu-p 0.2 --kappa 0.05 --box 10 40 10 --strain 0.5 \
  --seed 1 --no-log-term --out runs/demo_kolmogorov.h5 "$@"
an=build/analysis/densus-analyze
$an profiles runs/demo_shear.h5 -o runs/demo_shear_profiles.h5
$an profiles runs/demo_kolmogorov.h5 -o runs/demo_kolmogorov_profiles.h5 \
  --csv runs/demo_kolmogorov_profiles.csv --bin-width 2
$an plot profiles runs/demo_kolmogorov_profiles.h5 -o runs/demo_kolmogorov
echo "demo: runs/demo_shear.h5, runs/demo_kolmogorov.h5, profiles (.h5/.csv) and figures runs/demo_kolmogorov*.png/.svg"
