# The default campaign: N = 3000 grains, 5 frictions x 2 compression rates, one seed
# (about 5 minutes on a 2-core laptop, BENCHMARKS.md). Run it with
#   python3 -m snakemake --cores 2
#
# This file holds only what a user changes: where the results go and the sweep. Every other
# key (lammps launch, material, protocol, jamming, fluctuations, equation_of_state, shannon,
# meso, external_packings, ...) is described, bounded and defaulted in
# workflow/schemas/config.schema.yaml, the one home of every default; add a section here,
# or in a campaign file passed with --configfile (e.g. config/paper.yaml), to override one.
# Packings made elsewhere: external_packings (README "Bring your own packing").

results_dir: results

sweep:
  N: 3000
  mu: [0.0, 0.1, 0.3, 1.0, .inf]   # Coulomb friction; .inf runs as xmu = 1e4
  Gamma: [1.0e-4, 1.0e-5]         # dimensionless: -t0 dlnV/dt, t0 = d sqrt(rho/G)
  phi_i: [0.4]                    # initial (gas) volume fraction
  seeds: [1]
