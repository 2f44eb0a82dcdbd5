# Toward random loose packing: infinite friction at Gamma = 1e-7, N = 2000 (about 15 min).
#   snakemake --cores 2 results_physics/tables/packings.csv --configfile config/physics_check.yaml config/physics_rlp.yaml
sweep:
  mu: [.inf]
  Gamma: [1.0e-7]
  seeds: [1]
jamming:
  max_steps: 50000000
