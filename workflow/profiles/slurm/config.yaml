# SLURM through Snakemake's own executor (Snakemake >= 7.19, `--slurm`):
#   snakemake --profile workflow/profiles/slurm --configfile workflow/config/paper.yaml \
#       --default-resources slurm_account=ACCOUNT slurm_partition=PARTITION
# Per-rule resources: `simulate` asks for engine.threads_per_run CPUs, memory from the particle
# number and a run time estimated from N x steps x cost per particle-step (rules/common.smk);
# the analysis rules ask for one CPU and the defaults below.
slurm: true
jobs: 200
latency-wait: 60
rerun-incomplete: true
keep-going: true
printshellcmds: true
default-resources:
  - mem_mb=2000
  - runtime=60
