#!/bin/bash
# The wall-bounded study (docs/reproduction/walls/README.md): runs, profiles, predictions,
# migration time, profile shape, segregation and the local rheology, from the repository root
# of a build.
#   bash docs/reproduction/walls/run.sh RUNS_DIR [runs|analysis|all]
# RUNS_DIR receives the run files (tens of MB each: never committed); the small results go
# to docs/reproduction/walls/results and the figures beside this script. The runs take
# 8-25 min each on one core of the shared machine; JOBS (default 2) at a time.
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

# name, then the scene options; every run: spheres mu_p 0.2 with the periodic study's model
# (squeeze-only lubrication, implicit integrator) and du window (+-0.4 a), 20 a x 20 a
# cross-section, walls 6 a thick (bins of a fit the wall planes), wall shear rate 0.01
RUN_LIST=(
  "ch30_s1 --walls channel --u-max 0.075 --box 20 42 20 --gap 30 --phi 0.5 --strain 50 --seed 1"
  "ch30_s2 --walls channel --u-max 0.075 --box 20 42 20 --gap 30 --phi 0.5 --strain 50 --seed 2"
  "co30_s1 --walls couette --wall-speed 0.15 --box 20 42 20 --gap 30 --phi 0.5 --strain 50 --seed 1"
  "co30_s2 --walls couette --wall-speed 0.15 --box 20 42 20 --gap 30 --phi 0.5 --strain 50 --seed 2"
  "ch45_s1 --walls channel --u-max 0.1125 --box 20 57 20 --gap 45 --phi 0.5 --strain 60 --seed 1"
  "ch20_s1 --walls channel --u-max 0.05 --box 20 32 20 --gap 20 --phi 0.5 --strain 40 --seed 1"
  "ch20_s2 --walls channel --u-max 0.05 --box 20 32 20 --gap 20 --phi 0.5 --strain 40 --seed 2"
  "ch45_s2 --walls channel --u-max 0.1125 --box 20 57 20 --gap 45 --phi 0.5 --strain 60 --seed 2"
  "ch30p55_s1 --walls channel --u-max 0.075 --box 20 42 20 --gap 30 --phi 0.55 --strain 50 --seed 1"
  "ch30p55_s2 --walls channel --u-max 0.075 --box 20 42 20 --gap 30 --phi 0.55 --strain 50 --seed 2"
)
# seed averages (name: its runs)
AVERAGES=("ch30_avg ch30_s1 ch30_s2" "co30_avg co30_s1 co30_s2" "ch20_avg ch20_s1 ch20_s2"
  "ch45_avg ch45_s1 ch45_s2" "ch30p55_avg ch30p55_s1 ch30p55_s2")

one_run() {
  local name=$1
  shift
  [ -f "$RUNS/$name.h5.done" ] && return 0
  PYTHONPATH=build/python OMP_NUM_THREADS=1 $PY scripts/kolmogorov.py "$@" --mu-p 0.2 \
    --wall-thickness 6 --no-log-term --integrator implicit --profile-delta 0.4 --threads 1 \
    --snapshot-every 10000 --out "$RUNS/$name.h5" >"$RUNS/$name.log" 2>&1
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

gap_of() {  # the gap of a profile file's run (the first run of a seed average)
  $PY -c "import h5py,sys; f=h5py.File(sys.argv[1],'r'); a=f.attrs; s=a['averaged_from'][0] if 'averaged_from' in a else a['source']; p=h5py.File(s,'r')['parameters'].attrs; print(round(p['y_top']-p['y_bottom']))" "$1"
}

analysis() {
  local names=()
  for line in "${RUN_LIST[@]}"; do
    name=${line%% *}
    names+=("$name")
    $A profiles "$RUNS/$name.h5" -o "$RUNS/${name}_prof.h5" --csv "$OUT/${name}_prof.csv" \
      >"$OUT/${name}_prof.txt"
  done
  for line in "${AVERAGES[@]}"; do
    read -r avg s1 s2 <<<"$line"
    names+=("$avg")
    $A profiles "$RUNS/${s1}_prof.h5" "$RUNS/${s2}_prof.h5" -o "$RUNS/${avg}_prof.h5" \
      --csv "$OUT/${avg}_prof.csv" >"$OUT/${avg}_prof.txt"
  done
  # predictions from the periodic study's relations (never fitted on a wall-bounded run),
  # bins of a and of 2a across the gap
  for name in "${names[@]}"; do
    gap=$(gap_of "$RUNS/${name}_prof.h5")
    for nb in a 2a; do
      opt=()
      half=$((gap / 2 + (gap / 2) % 2))  # bins of ~2a, an even count (predict.md §5c)
      [ $nb = 2a ] && opt=(--nbins $half)
      table=()
      [ "$name $nb" = "ch30_avg a" ] && table=(--closure-table "$OUT/closure.csv")
      rm -f "$OUT/pred_${name}_$nb".{h5,csv,txt,err}
      if $A predict --relations $REL --measured "$RUNS/${name}_prof.h5" --bands 0 "${opt[@]}" \
        "${table[@]}" -o "$OUT/pred_${name}_$nb" >/dev/null \
        2>"$OUT/pred_${name}_$nb.err"; then
        rm -f "$OUT/pred_${name}_$nb.err"
      else
        echo "predict refused $name ($nb): $(grep error "$OUT/pred_${name}_$nb.err")"
      fi
      [ -f "$OUT/pred_${name}_$nb.h5" ] &&
        $A plot prediction "$OUT/pred_${name}_$nb.h5" -o "$OUT/pred_${name}_$nb" >/dev/null
    done
  done
  # the Couette seed average with the runs' measured slip length (README, "Couette")
  $A predict --relations $REL --measured "$RUNS/co30_avg_prof.h5" --bands 0 --slip-length 0.19 \
    -o "$OUT/pred_co30_avg_a_slip" >/dev/null
  $PY $HERE/prediction_table.py "$OUT"/pred_*_a.h5 "$OUT"/pred_*_2a.h5 \
    "$OUT"/pred_co30_avg_a_slip.h5 --csv "$OUT/prediction_errors.csv" |
    tee "$OUT/prediction_errors.md"
  $PY $HERE/migration_time.py "$RUNS"/ch20_s[12].h5 "$RUNS"/ch30_s[12].h5 "$RUNS"/ch45_s[12].h5 \
    "$RUNS"/ch30p55_s[12].h5 "$RUNS"/co30_s[12].h5 --out "$OUT" --plot "$HERE/migration.png" |
    tee "$OUT/migration.txt"
  $PY $HERE/channel_shape.py "$RUNS"/ch20_avg_prof.h5 "$RUNS"/ch30_avg_prof.h5 \
    "$RUNS"/ch45_avg_prof.h5 "$RUNS"/ch30p55_avg_prof.h5 "$RUNS"/ch30_s[12]_prof.h5 \
    --plot "$HERE/channel_profiles.png" | tee "$OUT/channel_shape.md"
  $PY $HERE/segregation.py "$RUNS"/ch30_s[12].h5 "$RUNS"/ch30p55_s[12].h5 "$RUNS"/co30_s[12].h5 \
    --csv "$OUT/segregation.csv" | tee "$OUT/segregation.md"
  $PY $HERE/wall_rheology.py --closure "$OUT/closure.csv" \
    --points docs/reproduction/relations/spheres_mup0.2_points.csv --out "$HERE/wall_rheology" \
    "$RUNS"/ch30_avg_prof.h5 "$RUNS"/co30_avg_prof.h5 | tee "$OUT/wall_rheology.md"
  $PY $HERE/couette_budget.py "$RUNS"/co30_s[12]_prof.h5 --plot "$HERE/couette_stress.png" |
    tee "$OUT/couette_budget.md"
}

case $WHAT in
runs) runs ;;
analysis) analysis ;;
all) runs && analysis ;;
*) echo "run.sh: unknown step $WHAT (runs, analysis or all)" >&2 && exit 2 ;;
esac
