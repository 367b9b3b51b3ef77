#!/usr/bin/env bash
# Seed spread of Kolmogorov profiles against cross-section (10 x 10 vs 20 x 20, Ly = 40) and
# averaging window (the MSER steady window vs its second half). Spheres mu_p 0.2, phi_bar 0.55,
# kappa 0.06, strain 24, two seeds each: the 10 x 10 runs are study 2's
# (results/small/runs/spheres_mup0.2/IH_phi0.550_s{1,2}.h5); the 20 x 20 ones are run here:
#   scripts/kolmogorov.py --phi 0.55 --mu-p 0.2 --seed S --no-log-term --integrator implicit \
#       --kappa 0.06 --box 20 40 20 --strain 24 --threads 1 --out runs/box_size/IH_phi0.550_box20_sS.h5
# Usage (repository root): bash docs/reproduction/box_size/run.sh RUNS10 RUNS20 OUT
set -euo pipefail
A=build/analysis/densus-analyze
runs10=$1 runs20=$2 out=$3
mkdir -p "$out"
for s in 1 2; do
  for box in 10 20; do
    if [ $box = 10 ]; then run=$runs10/IH_phi0.550_s$s.h5; else run=$runs20/IH_phi0.550_box20_s$s.h5; fi
    $A profiles "$run" -o "$out/box${box}_full_s$s.h5" --csv "$out/box${box}_full_s$s.csv" \
      --bin-width 1 --delta 0.4 > /dev/null
    # the second half of the steady window the analysis chose
    mid=$(/usr/bin/python3 -c "import h5py; f = h5py.File('$out/box${box}_full_s$s.h5', 'r'); print(0.5 * (f.attrs['t_start'] + f.attrs['t_end']))")
    $A profiles "$run" -o "$out/box${box}_half_s$s.h5" --csv "$out/box${box}_half_s$s.csv" \
      --bin-width 1 --delta 0.4 --t-start "$mid" > /dev/null
  done
done
rm -f "$out"/*.h5
/usr/bin/python3 docs/reproduction/box_size/seed_spread.py "$out"
