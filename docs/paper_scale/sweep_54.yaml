# Overlay on config/paper_scale.yaml: the campaign's 55 state points less the one whose
# packing fails (mu = inf, Gamma = 1e-4, phi_i = 0.4, seed 1: LAMMPS loses atoms at step
# 9600 with dt = 1.0 t0, deterministically, in both attempts; docs/paper_scale/README.md).
# The same state-point ids, so the finished packings are reused:
#   python3 -m snakemake --cores 2 --configfile config/paper_scale.yaml \
#       docs/paper_scale/sweep_54.yaml --config results_dir=$HOME/results/paper_scale
sweep:
  mu: [0.0, 0.1, 0.3, 1.0]
  extra:
    - {mu: [0.0, 0.1, 0.3, 1.0, .inf], Gamma: [1.0e-5], phi_i: [0.4], seeds: [2, 3]}
    - {mu: [.inf], Gamma: [1.0e-5, 1.0e-6], phi_i: [0.4, 0.55, 0.6], seeds: [1]}
    - {mu: [.inf], Gamma: [1.0e-4], phi_i: [0.55, 0.6], seeds: [1]}
