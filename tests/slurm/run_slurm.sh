#!/usr/bin/env bash
# The tiny workflow on a real (one-node) SLURM cluster through workflow/profiles/slurm:
# run inside tests/slurm/one_node_cluster.sh, which exports SLURM_CONF.
#   1. the whole workflow; one simulation (KOL_phi0.570_k0.020_s1, made longer by
#      long_kol.yaml) is cancelled with scancel once it has written a checkpoint; the rest
#      goes on (the profile's keep-going) and Snakemake exits with an error;
#   2. the same command again: only the cancelled run and what follows from it are redone,
#      the simulation continues from its checkpoint (--resume), the report is complete.
# Both times every job must have been a SLURM job (slurm_jobs.py check).
#   run_slurm.sh SNAKEMAKE WORKFLOW_DIR WORK_DIR BUILD_DIR
set -euo pipefail
SM=$1 WF=$2 DIR=$3 BUILD=$4
HERE=$(cd "$(dirname "$0")" && pwd)
fail() { echo "run_slurm: FAIL: $*"; exit 1; }
sm=
# Stops the first run (in the background) before failing; its exit status does not matter.
stop_sm() { [ -z "$sm" ] || { kill -TERM "$sm" 2>/dev/null; wait "$sm" 2>/dev/null || true; sm=; }; }
trap stop_sm EXIT  # never leave it running behind us
[ -n "${SLURM_CONF:-}" ] || fail "SLURM_CONF not set: run me through one_node_cluster.sh"
# The executor asks sacct for the user's jobs with $USER, which a CI job without a login
# session does not have.
export USER=${USER:-$(id -un)}
export OMP_NUM_THREADS=1
rm -rf "$DIR"
mkdir -p "$DIR"
DIR=$(cd "$DIR" && pwd)
W=$DIR/work
jobcomp=$(scontrol show config | sed -n 's/^JobCompLoc *= *//p')
# The profile as a user runs it; the tiny config plus longer sinusoidal runs; no account
# and no partition given: the executor finds none needed here (no accounting) and takes
# the cluster's default partition from sinfo. --jobs 4 (the profile: 200) keeps two jobs
# queued behind the node's two CPUs: the executor checks the jobs one by one, at most one a
# second, so every queued job delays the news of a finished one by a second.
args=(--profile "$WF/profiles/slurm" --snakefile "$WF/Snakefile"
      --configfile "$WF/config/tiny.yaml" "$HERE/long_kol.yaml"
      --config "analyze=$BUILD/analysis/densus-analyze" "pythonpath=$BUILD/python"
      --directory "$W" --jobs 4)
R=$W/results/tiny
run=spheres_mup0.2/KOL_phi0.570_k0.020_s1
out=results/tiny/runs/$run.h5  # as Snakemake names it (relative to --directory)
ckpt=$R/work/$run.h5.checkpoint.h5

# How many simulations the config makes (a dry run submits nothing), so that the counts below
# follow the config.
n_simulate=$("$SM" "${args[@]}" --dry-run 2>/dev/null | awk '$1 == "simulate" && $2 ~ /^[0-9]+$/ && !n {n = $2} END {print n}')
[ -n "$n_simulate" ] || fail "the dry run lists no simulate jobs"
echo "run_slurm: $("$SM" --version) (snakemake), $(sinfo -V); first run ($n_simulate simulations)"
t0=$SECONDS
"$SM" "${args[@]}" > "$DIR/run1.log" 2>&1 &
sm=$!
# Wait for the simulation's first checkpoint, then cancel its SLURM job while it runs.
for _ in $(seq 1 600); do
  [ -f "$ckpt" ] && break
  kill -0 "$sm" 2>/dev/null || { tail -40 "$DIR/run1.log"; fail "snakemake ended before $run checkpointed"; }
  sleep 0.5
done
[ -f "$ckpt" ] || { stop_sm; tail -40 "$DIR/run1.log"; fail "no checkpoint of $run after 300 s"; }
job=$(/usr/bin/python3 "$HERE/slurm_jobs.py" id "$DIR/run1.log" "$out") ||
  { stop_sm; fail "no SLURM job id for $out"; }
state=$(squeue -h -j "$job" -o %T 2>/dev/null || true)
[ "$state" = RUNNING ] && [ ! -f "$R/runs/$run.h5" ] ||
  { stop_sm; fail "SLURM job $job of $run is '$state', not running: nothing to cancel (lengthen its strain in long_kol.yaml)"; }
scancel "$job"
echo "run_slurm: cancelled SLURM job $job ($run) after $((SECONDS - t0)) s, with its checkpoint written"
rc=0
wait "$sm" || rc=$?
sm=
echo "run_slurm: first run ended (exit $rc) after $((SECONDS - t0)) s"
[ $rc != 0 ] || fail "the first run succeeded although one of its jobs was cancelled"
grep -q "SLURM-job '$job' failed, SLURM status is: 'CANCELLED'" "$DIR/run1.log" ||
  { tail -40 "$DIR/run1.log"; fail "Snakemake did not see job $job cancelled"; }
# Without slurmdbd sacct has nothing (slurm.conf: accounting_storage/none): the states
# Snakemake acted on (the CANCELLED above, every COMPLETED) came from its scontrol fallback.
if acct=$(sacct -n -j "$job" 2>&1); then
  echo "run_slurm: sacct works here: $acct"
else
  echo "run_slurm: sacct fails here ($acct): Snakemake read the job states with scontrol"
fi
[ ! -e "$R/runs/$run.h5" ] || fail "the cancelled run has its run file"
[ ! -e "$R/report/report.md" ] || fail "a report despite the missing run"
[ -f "$R/work/$run.h5" ] && [ -f "$ckpt" ] || fail "the cancelled run left no work file and checkpoint"
# keep-going: every other simulation finished
n_runs=$(find "$R/runs" -name '*.h5' | wc -l)
[ "$n_runs" = $((n_simulate - 1)) ] ||
  fail "expected the $((n_simulate - 1)) other runs after the first run, found $n_runs"

echo "run_slurm: second run"
t1=$SECONDS
"$SM" "${args[@]}" > "$DIR/run2.log" 2>&1 || { tail -60 "$DIR/run2.log"; fail "rerun"; }
echo "run_slurm: second run done after $((SECONDS - t1)) s"
grep -Eq "^simulate +1 " "$DIR/run2.log" || fail "rerun: expected one simulate job"
grep -q -- "--resume" "$R/logs/simulate/$run.log" || fail "rerun did not resume $run"
# ... and continued from a checkpoint: its first progress line is past the first checkpoint
# (a run started over prints step 200 first).
slog=$R/logs/simulate/$run.log
every=$(sed -n 's/.*checkpoints every \([0-9]*\) steps.*/\1/p' "$slog" | head -1)
first=$(sed -n 's#^step \([0-9]*\)/.*#\1#p' "$slog" | head -1)
[ -n "$every" ] && [ -n "$first" ] && [ "$first" -gt "$every" ] ||
  fail "rerun of $run started over (first step ${first:-?}, checkpoints every ${every:-?} steps)"
echo "run_slurm: $run resumed: first step $first, checkpoints every $every steps"
/usr/bin/python3 "$WF/../tests/workflow/check_report.py" "$R" || fail "report check"
/usr/bin/python3 "$HERE/slurm_jobs.py" check --jobcomp "$jobcomp" --workdir "$W" \
  --cancelled "$job" "$DIR/run1.log" "$DIR/run2.log" || fail "not every job was a SLURM job"
echo "run_slurm: OK ($((SECONDS - t0)) s)"
