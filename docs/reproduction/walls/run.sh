#!/bin/bash
# The wall-bounded study (docs/reproduction/walls/README.md): runs, profiles, predictions,
# migration time and the local rheology, from the repository root of a build.
#   bash docs/reproduction/walls/run.sh RUNS_DIR [runs|analysis|all]
# RUNS_DIR receives the run files (tens of MB each: never committed); the small results go
# to docs/reproduction/walls/results. The runs take ~8-15 min each on one core; two at a
# time (one per core) by default (JOBS=2).
set -euo pipefail
RUNS=${1:?usage: run.sh RUNS_DIR [runs|analysis|all]}
WHAT=${2:-all}
HERE=docs/reproduction/walls
OUT=$HERE/results
A=build/analysis/densus-analyze
REL=docs/reproduction/relations/spheres_mup0.2.h5
PY=/usr/bin/python3
JOBS=${JOBS:-2}
mkdir -p "$RUNS" "$OUT"

# name, then the scene options; every run: spheres mu_p 0.2, the periodic study's model
# (squeeze-only lubrication, implicit integrator) and its du window (+-0.4 a)
RUN_LIST=(
  "ch30_s1 --walls channel --u-max 0.075 --box 20 42 20 --gap 30 --strain 50 --seed 1"
  "ch30_s2 --walls channel --u-max 0.075 --box 20 42 20 --gap 30 --strain 50 --seed 2"
  "co30_s1 --walls couette --wall-speed 0.15 --box 20 42 20 --gap 30 --strain 50 --seed 1"
  "co30_s2 --walls couette --wall-speed 0.15 --box 20 42 20 --gap 30 --strain 50 --seed 2"
  "ch45_s1 --walls channel --u-max 0.1125 --box 20 57 20 --gap 45 --strain 60 --seed 1"
  "ch20_s1 --walls channel --u-max 0.05 --box 20 32 20 --gap 20 --strain 40 --seed 1"
)

one_run() {
  local name=$1
  shift
  [ -f "$RUNS/$name.h5.done" ] && return 0
  PYTHONPATH=build/python OMP_NUM_THREADS=1 $PY scripts/kolmogorov.py "$@" --phi 0.5 \
    --mu-p 0.2 --wall-thickness 6 --no-log-term --integrator implicit --profile-delta 0.4 \
    --threads 1 --snapshot-every 10000 --out "$RUNS/$name.h5" >"$RUNS/$name.log" 2>&1
  touch "$RUNS/$name.h5.done"
}

runs() {
  local k=0
  for line in "${RUN_LIST[@]}"; do
    # shellcheck disable=SC2086
    one_run $line &
    k=$((k + 1))
    if [ $((k % JOBS)) -eq 0 ]; then wait; fi
  done
  wait
}

analysis() {
  for line in "${RUN_LIST[@]}"; do
    name=${line%% *}
    $A profiles "$RUNS/$name.h5" -o "$RUNS/${name}_prof.h5" --csv "$OUT/${name}_prof.csv" \
      | tee "$OUT/${name}_prof.txt"
  done
  # seed averages of the gap-30 channel and Couette runs
  for s in ch30 co30; do
    $A profiles "$RUNS/${s}_s1_prof.h5" "$RUNS/${s}_s2_prof.h5" -o "$RUNS/${s}_avg_prof.h5" \
      --csv "$OUT/${s}_avg_prof.csv" | tee "$OUT/${s}_avg_prof.txt"
  done
  # predictions from the periodic study's relations (never fitted on a wall-bounded run),
  # bins of a and of 2a across the gap, per seed and for the seed averages
  for name in ch30_s1 ch30_s2 ch30_avg co30_s1 co30_s2 co30_avg ch45_s1 ch20_s1; do
    gap=$($PY -c "import h5py; f=h5py.File('$RUNS/${name}_prof.h5','r'); s=f.attrs['averaged_from'][0] if 'averaged_from' in f.attrs else f.attrs['source']; p=h5py.File(s,'r')['parameters'].attrs; print(round(p['y_top']-p['y_bottom']))")
    for nb in a 2a; do
      opt=()
      [ $nb = 2a ] && opt=(--nbins $((gap / 2)))
      $A predict --relations $REL --measured "$RUNS/${name}_prof.h5" --bands 0 "${opt[@]}" \
        --closure-table "$OUT/closure.csv" -o "$OUT/pred_${name}_$nb" >/dev/null
      $A plot prediction "$OUT/pred_${name}_$nb.h5" -o "$OUT/pred_${name}_$nb" >/dev/null
    done
  done
  $PY $HERE/prediction_table.py "$OUT"/pred_*_a.h5 "$OUT"/pred_*_2a.h5 \
    --csv "$OUT/prediction_errors.csv" | tee "$OUT/prediction_errors.md"
  $PY $HERE/channel_shape.py "$RUNS"/ch30_s1_prof.h5 "$RUNS"/ch30_s2_prof.h5 \
    "$RUNS"/ch30_avg_prof.h5 "$RUNS"/ch20_s1_prof.h5 "$RUNS"/ch45_s1_prof.h5 \
    --plot "$HERE/channel_profiles.png" | tee "$OUT/channel_shape.md"
  $PY $HERE/migration_time.py "$RUNS"/ch30_s1.h5 "$RUNS"/ch30_s2.h5 "$RUNS"/ch45_s1.h5 \
    "$RUNS"/ch20_s1.h5 "$RUNS"/co30_s1.h5 "$RUNS"/co30_s2.h5 --out "$OUT" \
    --plot "$HERE/migration.png" | tee "$OUT/migration.txt"
  $PY $HERE/wall_rheology.py --closure "$OUT/closure.csv" \
    --points docs/reproduction/relations/spheres_mup0.2_points.csv --out "$HERE/wall_rheology" \
    "$RUNS"/ch30_s1_prof.h5 "$RUNS"/ch30_s2_prof.h5 "$RUNS"/co30_s1_prof.h5 \
    "$RUNS"/co30_s2_prof.h5 | tee "$OUT/wall_rheology.txt"
}

case $WHAT in
runs) runs ;;
analysis) analysis ;;
all) runs && analysis ;;
*) echo "run.sh: unknown step $WHAT (runs, analysis or all)" >&2 && exit 2 ;;
esac
