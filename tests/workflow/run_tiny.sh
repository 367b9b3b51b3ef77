#!/usr/bin/env bash
# End-to-end test of the workflow on the tiny config: every rule runs, the report and its
# tables are complete, and an interrupted workflow continues where it stopped (a lost profile
# is remade alone; a lost run file is resumed from its checkpoint, not re-simulated).
#   run_tiny.sh SNAKEMAKE WORKFLOW_DIR WORK_DIR BUILD_DIR
set -euo pipefail
SM=$1 WF=$2 DIR=$3 BUILD=$4
rm -rf "$DIR"
mkdir -p "$DIR"
args=(--snakefile "$WF/Snakefile" --configfile "$WF/config/tiny.yaml" --cores 2
      --config "analyze=$BUILD/analysis/densus-analyze" "pythonpath=$BUILD/python"
      --directory "$DIR")
fail() { echo "run_tiny: FAIL: $*"; exit 1; }

# Stopped part-way: first only the homogeneous branch (runs and profiles) ...
R=$DIR/results/tiny
T=results/tiny/profiles/spheres_mup0.2  # targets are relative to --directory
"$SM" "${args[@]}" "$T/H_phi0.500_s1.h5" "$T/H_phi0.530_s1.h5" "$T/H_phi0.560_s1.h5" "$T/H_phi0.580_s1.h5" \
    > "$DIR/run1.log" 2>&1 ||
  { tail -60 "$DIR/run1.log"; fail "partial run"; }
grep -Eq "^simulate +4 " "$DIR/run1.log" || fail "partial run: expected four simulate jobs"
# ... then the whole workflow, which must not redo them.
"$SM" "${args[@]}" > "$DIR/run2.log" 2>&1 || { tail -60 "$DIR/run2.log"; fail "full run"; }
grep -Eq "^simulate +14 " "$DIR/run2.log" || fail "full run: expected the fourteen missing simulations only"
/usr/bin/python3 "$(dirname "$0")/check_report.py" "$R" || fail "report check"

# A simulation cut off after its last checkpoint: its run file and everything after it were
# never written (so remove them), the work file and checkpoint remain; the rerun resumes
# instead of starting over.
run=spheres_mup0.2/IH_phi0.550_s1
rm -r "$R/runs/$run.h5" "$R/profiles/$run.h5" "$R/profiles/$run.csv" "$R/collapse" \
  "$R/predict" "$R/report"
"$SM" "${args[@]}" > "$DIR/run3.log" 2>&1 || { tail -60 "$DIR/run3.log"; fail "rerun"; }
grep -Eq "^simulate +1 " "$DIR/run3.log" || fail "rerun: expected one simulate job"
grep -q -- "--resume" "$R/logs/simulate/$run.log" || fail "rerun did not resume"
/usr/bin/python3 "$(dirname "$0")/check_report.py" "$R" || fail "report check after the rerun"
echo "run_tiny: OK"
