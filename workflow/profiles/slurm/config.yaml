# SLURM through Snakemake's own executor (Snakemake >= 7.19, `--slurm`):
#   snakemake --profile workflow/profiles/slurm --configfile workflow/config/paper.yaml \
#       --default-resources mem_mb=2000 runtime=60 slurm_account=ACCOUNT slurm_partition=PARTITION
# A --default-resources on the command line replaces the list below instead of adding to it,
# so it repeats mem_mb and runtime (without them the analysis jobs get no time limit and
# Snakemake's generic memory guess). slurm_account is checked with sacctmgr (a cluster with
# accounting, slurmdbd); leave it out where there is none: the executor then asks sacct and
# goes on without. Without slurm_partition it takes the cluster's default partition (sinfo).
# Per-rule resources: `simulate` asks for engine.threads_per_run CPUs, memory from the particle
# number and a run time estimated from N x steps x cost per particle-step (rules/common.smk);
# the analysis rules ask for one CPU and the defaults below.
# Tested on a one-node SLURM 22.05.8 cluster with Snakemake 7.21.0 (ctest -L slurm,
# tests/slurm/): every job a SLURM job, a cancelled simulation resumed on the rerun.
slurm: true
jobs: 200
# Snakemake 7.x's slurm executor checks one job per status call and replaces any rate above
# 1 per second (the default is 10) by 0.03, one call every 33 s: with tens of jobs queued a
# finished job is then seen only minutes later (measured: the tiny study did not finish in
# 9 min on one node). 1 is the highest rate it keeps; each call is one sacct (or scontrol).
max-status-checks-per-second: 1
latency-wait: 60
rerun-incomplete: true
keep-going: true
printshellcmds: true
default-resources:
  - mem_mb=2000
  - runtime=60
