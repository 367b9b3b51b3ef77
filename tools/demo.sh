#!/usr/bin/env bash
# The main job on a small default: simulate a short homogeneous shear run, print its
# rheology, analyse it and draw its figures (when densus-analyze is built).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
mkdir -p runs
/usr/bin/python3 scripts/shear.py --phi 0.55 --mu-p 0.2 --shear-rate 0.005 --n 500 \
  --strain 0.1 --seed 1 --out runs/demo.h5 "$@"
if [ -x build/analysis/densus-analyze ]; then
  build/analysis/densus-analyze profiles runs/demo.h5 -o runs/demo_profiles.h5 --csv
  build/analysis/densus-analyze plot runs/demo_profiles.h5 -o runs/demo_figures || true
fi
echo "demo: wrote runs/demo.h5"
