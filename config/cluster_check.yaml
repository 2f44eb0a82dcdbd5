# A check of the cluster set-up in a few minutes (docs/cluster.md; tests/workflow/test_slurm.py runs
# it on a real SLURM cluster and compares it with a local run):
#   snakemake --profile profiles/slurm --configfile config/cluster_check.yaml
# Two packings of N = 200 (mu = 0 and infinity), every table and figure, in
# results_cluster_check/: six SLURM jobs (two packings, two fluctuations, two shannon).
results_dir: results_cluster_check
sweep:
  N: 200
  mu: [0.0, .inf]
  Gamma: [1.0e-4]
  phi_i: [0.4]
  seeds: [1]
protocol:
  # a checkpoint every 2000 MD steps: a cancelled packing resumes within seconds
  checkpoint_every: 2000
lammps:
  runtime_minutes: 10
  mem_mb: 1000
cluster:
  fluctuations: {runtime_minutes: 10, mem_mb: 1000}
  shannon: {runtime_minutes: 10, mem_mb: 1000}
# light analysis: the check is of the cluster, not of the physics
shannon:
  m: 20000
  systematics: false
fluctuations:
  surrogates: 4
  euclid_seeds: 200
