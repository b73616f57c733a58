# A Snakemake 7 profile for SLURM (snakemake --profile workflow/profiles/slurm, or
# rvmedial cohort --profile workflow/profiles/slurm): each subject is one sbatch job of
# `threads` CPUs, mem_mb and runtime (workflow/schemas/config.schema.yaml); the gather step
# runs where Snakemake runs. Copy this folder and set your cluster's account and partition.
slurm: true
jobs: 100                 # subjects in the queue at once
latency-wait: 60          # seconds to wait for a job's files on a shared file system
rerun-incomplete: true    # a job killed midway (time limit, preemption) is run again
keep-going: true
printshellcmds: true
default-resources:
  - slurm_account=YOUR_ACCOUNT
  - slurm_partition=YOUR_PARTITION
  - mem_mb=4000
  - runtime=60
