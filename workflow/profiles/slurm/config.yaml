# SLURM profile (snakemake-executor-plugin-slurm):
#   snakemake --profile workflow/profiles/slurm --configfile config/paper.yaml
# Each packing is one SLURM job with `tasks` MPI ranks x `cpus_per_task` OpenMP threads,
# `runtime` minutes and `mem_mb` from the lammps section of the config. With more than one
# rank per packing set `lammps.mpiexec: srun` in the campaign config.
executor: slurm
jobs: 200
latency-wait: 60
retries: 1
rerun-incomplete: true
show-failed-logs: true
default-resources:
  runtime: 30
  mem_mb: 4000
  cpus_per_task: 1
set-resources:
  fluctuations:
    runtime: 30
    mem_mb: 8000
  shannon:
    runtime: 60
    mem_mb: 8000
