#!/usr/bin/env bash
# The main job on a small default (about 3 minutes on an idle 2-core machine once built):
#   1. set up (tools/setup.sh: apt packages, build);
#   2. simulate at the same time, one thread each on its own core,
#      - homogeneous simple shear (N 1000, phi 0.55, strain 8): mu, J, P against strain;
#      - the sinusoidal (Kolmogorov) flow U_x = kappa sin(2 pi y / Ly) in a 16 x 24 x 16 box
#        (N 431) at mean phi 0.55 to strain 40 (strain of the largest shear rate; St 0.0094):
#        shear-induced migration, the particles leave the planes of largest shear
#        (y = 0, Ly/2) for the stagnation planes (y = Ly/4, 3 Ly/4), within ~5 strain units;
#   3. analyse (densus-analyze profiles: the Kolmogorov profiles averaged over strain 6-40)
#      and draw both (PNG + SVG); print the migration amplitude.
# Everything lands in runs/demo*. Extra arguments go to both scene scripts (e.g. --seed 2).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
mkdir -p runs
py=/usr/bin/python3
an=build/analysis/densus-analyze
start=$(date +%s)

# Kolmogorov: max shear rate 2 pi kappa / Ly = 0.0094 (St < 0.01); migration settles after
# ~5 strain units at Ly = 24 (~8 at Ly = 32, ~12 at Ly = 40: the time grows as Ly^2).
LY=24 KAPPA=0.036 KSTRAIN=40 KSTEADY=6
SSTRAIN=8  # the shear run
rate=$($py -c "import math; print(2 * math.pi * $KAPPA / $LY)")
t_steady=$($py -c "print($KSTEADY / $rate)")

# One thread per run, both runs at once: two single-thread runs use the 2 cores better than
# one 2-thread run after the other (and threads that share busy CPUs stall each other).
# A snapshot every 1000 steps (~0.05 strain; the default 0.01 gives the same profiles from
# five times the file: 250 MB for the Kolmogorov run).
$py scripts/shear.py --phi 0.55 --mu-p 0.2 --shear-rate 0.01 --n 1000 --strain $SSTRAIN \
  --seed 1 --no-log-term --threads 1 --snapshot-every 1000 --out runs/demo_shear.h5 "$@" \
  > runs/demo_shear.log 2>&1 &
shear_pid=$!
$py scripts/kolmogorov.py --phi 0.55 --mu-p 0.2 --kappa $KAPPA --box 16 $LY 16 \
  --strain $KSTRAIN --seed 1 --no-log-term --threads 1 --snapshot-every 1000 \
  --out runs/demo_kolmogorov.h5 "$@" \
  > runs/demo_kolmogorov.log 2>&1 &
kol_pid=$!
trap 'kill $shear_pid $kol_pid 2>/dev/null; echo; echo "demo: interrupted"; exit 130' INT TERM
echo "demo: simulating homogeneous shear (runs/demo_shear.log) and Kolmogorov flow" \
  "(runs/demo_kolmogorov.log) at the same time, one thread each"

# The newest progress line of a run, shortened to "strain S, left T".
progress() {
  local line
  line=$(grep -a '^step ' "$1" 2>/dev/null | tail -n 1 || true)
  if [ -z "$line" ]; then echo "starting"; return; fi
  echo "$line" | sed -E 's/.*strain ([0-9.]+).* left ([0-9hms?]+).*/strain \1, left \2/'
}
alive() { kill -0 "$1" 2>/dev/null; }
if [ -t 1 ]; then every=2; else every=20; fi
while alive $shear_pid || alive $kol_pid; do
  line="demo $(( $(date +%s) - start ))s: shear $(progress runs/demo_shear.log) of $SSTRAIN |"
  line+=" Kolmogorov $(progress runs/demo_kolmogorov.log) of $KSTRAIN"
  if [ -t 1 ]; then printf '\r%s\033[K' "$line"; else echo "$line"; fi
  for _ in $(seq $every); do
    if ! alive $shear_pid && ! alive $kol_pid; then break; fi
    sleep 1
  done
done
if [ -t 1 ]; then echo; fi
status=0
wait $shear_pid || { echo "demo: the shear run failed:"; tail -n 20 runs/demo_shear.log; status=1; }
wait $kol_pid || { echo "demo: the Kolmogorov run failed:"; tail -n 20 runs/demo_kolmogorov.log; status=1; }
[ $status -eq 0 ] || exit $status
trap - INT TERM

echo "== homogeneous shear (runs/demo_shear.log)"
grep -a -v '^step ' runs/demo_shear.log
$an profiles runs/demo_shear.h5 -o runs/demo_shear_profiles.h5
$an plot rheology runs/demo_shear.h5 -o runs/demo_shear

echo "== Kolmogorov flow (runs/demo_kolmogorov.log)"
grep -a -v '^step ' runs/demo_kolmogorov.log | grep -v 'PROFILES.h5' | grep -v 'profiles of phi'
$an profiles runs/demo_kolmogorov.h5 -o runs/demo_kolmogorov_profiles.h5 \
  --csv runs/demo_kolmogorov_profiles.csv --bin-width 2 --delta 0.3 --t-start "$t_steady"
# the same over the first strain unit, before the particles have moved: the reference
$an profiles runs/demo_kolmogorov.h5 -o runs/demo_kolmogorov_start.h5 \
  --csv runs/demo_kolmogorov_start.csv --bin-width 2 --delta 0.3 --t-start 0 \
  --t-end "$($py -c "print(1 / $rate)")" > /dev/null
$an plot profiles runs/demo_kolmogorov_profiles.h5 -o runs/demo_kolmogorov
$py - "$LY" "$KSTEADY" "$KSTRAIN" <<'EOF'
import csv, sys
ly, s0, s1 = float(sys.argv[1]), sys.argv[2], sys.argv[3]
def contrast(path, planes_a, planes_b):
    """Mean phi (slab overlap) of the bins within Ly/8 of planes_a, and of planes_b."""
    rows = [(float(r["y"]), float(r["phi_overlap"])) for r in csv.DictReader(open(path))]
    d = lambda y, c: min(abs(y - c) % ly, ly - abs(y - c) % ly)
    near = lambda planes: [p for y, p in rows if min(d(y, c) for c in planes) < ly / 8]
    a, b = near(planes_a), near(planes_b)
    return sum(a) / len(a), sum(b) / len(b)
stag, shear = [ly / 4, 3 * ly / 4], [0, ly / 2]
a, b = contrast("runs/demo_kolmogorov_profiles.csv", stag, shear)
a0, b0 = contrast("runs/demo_kolmogorov_start.csv", stag, shear)
# the same contrast between planes that the flow's symmetry makes equal: the noise
n1, n2 = contrast("runs/demo_kolmogorov_profiles.csv", [ly / 8, 5 * ly / 8], [3 * ly / 8, 7 * ly / 8])
print(f"migration over strain {s0}-{s1}: phi {a:.3f} near the stagnation planes "
      f"(y = {ly / 4:g}, {3 * ly / 4:g}), {b:.3f} near the planes of largest shear "
      f"(y = 0, {ly / 2:g}): amplitude {a - b:+.3f} (over strain 0-1: {a0 - b0:+.3f}; "
      f"noise, the same contrast between planes that symmetry makes equal: {n1 - n2:+.3f})")
EOF
echo "demo: done in $(( $(date +%s) - start ))s after set-up: runs/demo_shear.h5 and" \
  "runs/demo_kolmogorov.h5 (runs, logs), profiles (.h5/.csv), figures" \
  "runs/demo_shear.png (mu, J, P against strain) and runs/demo_kolmogorov.png (profiles)"
