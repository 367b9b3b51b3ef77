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

"$SM" "${args[@]}" > "$DIR/run1.log" 2>&1 || { tail -60 "$DIR/run1.log"; fail "first run"; }
R=$DIR/results/tiny
/usr/bin/python3 "$(dirname "$0")/check_report.py" "$R" || fail "report check"

# Interrupted after the analysis of one run: only that profile and what depends on it rerun.
rm "$R/profiles/spheres_mup0.2/IH_phi0.550.h5"
"$SM" "${args[@]}" > "$DIR/run2.log" 2>&1 || { tail -60 "$DIR/run2.log"; fail "second run"; }
grep -Eq "^profiles +1 " "$DIR/run2.log" || fail "second run: expected exactly one profiles job"
! grep -Eq "^simulate " "$DIR/run2.log" || fail "second run re-simulated"

# Interrupted simulation: the run file is gone but its work file and checkpoint remain, so the
# rerun resumes from the checkpoint (the scene script says so) instead of starting over.
run=spheres_mup0.2/H_phi0.500
rm "$R/runs/$run.h5"
"$SM" "${args[@]}" > "$DIR/run3.log" 2>&1 || { tail -60 "$DIR/run3.log"; fail "third run"; }
grep -Eq "^simulate +1 " "$DIR/run3.log" || fail "third run: expected one simulate job"
grep -q -- "--resume" "$R/logs/simulate/$run.log" || fail "third run did not resume"
echo "run_tiny: OK"
