# Snakemake profile for a Slurm cluster:  .venv/bin/snakemake --profile profiles/slurm
# It needs snakemake-executor-plugin-slurm (pinned in requirements.txt, installed by `make setup`)
# and a file system shared by the submit host and the nodes (the workflow folder and results/).
#
# SITE SETTINGS: the two values under default-resources are the only lines to edit for your
# cluster (or copy this folder to profiles/<site>/ and edit the copy).
#   slurm_partition: a partition from `sinfo -s`
#   slurm_account:   an account from `sacctmgr -n show assoc user=$USER format=account`
#                    (on a cluster without accounts: delete the line, set slurm-no-account: true)
# Per-job runtime, mem_mb and cpus_per_task (and MPI tasks for liggghts.mpi_ranks > 1) are
# declared by the rules in workflow/rules/*.smk, sized from the config: nothing to set here.
executor: slurm
default-resources:
  slurm_partition: "your-partition"
  slurm_account: "your-account"

# Jobs queued or running at once: one settle, then one job per drop.
jobs: 100
# On a shared file system a job's outputs can reach the submit host late.
latency-wait: 60
rerun-incomplete: true
printshellcmds: true
# Slurm's own job logs (.snakemake/slurm_logs/) are kept for failed jobs only, as by default.
