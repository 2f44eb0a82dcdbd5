# Replicas of the slowest rate of config/physics_check.yaml (same results_dir, so seed 1 is
# reused): mean phi and Z over three seeds at Gamma = 1e-6 for six mu.
#   snakemake --cores 2 results_physics/tables/packings.csv --configfile config/physics_check.yaml config/physics_replicas.yaml
sweep:
  mu: [0.0, 0.1, 0.3, 1.0, 10.0, .inf]
  Gamma: [1.0e-6]
  seeds: [1, 2, 3]
