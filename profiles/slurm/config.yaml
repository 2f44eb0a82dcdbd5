# SLURM profile (snakemake-executor-plugin-slurm, versions pinned in pyproject.toml;
# docs/cluster.md, run by tests/workflow/test_slurm.py on a real cluster):
#   snakemake --profile profiles/slurm --configfile config/paper.yaml
# The workflow profile profiles/default (rerun-incomplete, rerun-triggers) applies as well.
# Cluster jobs are the packings (lammps.mpi_ranks tasks x lammps.omp_threads CPUs,
# lammps.runtime_minutes, lammps.mem_mb), and rules fluctuations and shannon (resources in the
# config's cluster section); every other rule runs in the head job
# (workflow/rules/cluster.smk). With several ranks per packing set
# `lammps.mpiexec: srun --mpi=pmi2` in the campaign config.
executor: slurm
jobs: 200
latency-wait: 60
# a packing cancelled, preempted or over its time limit is submitted once more and resumes
# from its newest checkpoint
retries: 1
rerun-incomplete: true
show-failed-logs: true
# Job states from squeue, not sacct: it works with and without SLURM accounting (sacct
# exits 1 where accounting is off, and reports a cancelled job as "CANCELLED by <uid>",
# which the plugin does not recognise: the head job would wait forever). squeue keeps a
# finished job for MinJobAge seconds (SLURM's default 300); the plugin needs it to be at
# least 3 x the first check interval below, 60 s, and otherwise falls back to sacct.
slurm-status-command: squeue
slurm-init-seconds-before-status-checks: 20
default-resources:
  runtime: 30
  mem_mb: 4000
  cpus_per_task: 1
