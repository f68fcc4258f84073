# Snakemake profile for a SLURM cluster (Snakemake 7's built-in executor):
#   snakemake -s workflows/stability/Snakefile --profile workflows/profiles/slurm
# Set the account and partition of your site below (or with
# --default-resources slurm_account=... slurm_partition=...). Each run is one
# job; the rules set runtime (minutes), mem_mb and threads (MPI ranks of the
# phase-field level, config `ranks`). A job that SLURM kills at its time
# limit leaves a checkpoint; the next invocation resumes it.
slurm: true
jobs: 200
latency-wait: 60
rerun-incomplete: true
keep-going: true
default-resources:
  - slurm_account=CHANGE_ME
  - slurm_partition=CHANGE_ME
  - runtime=60
  - mem_mb=2000
