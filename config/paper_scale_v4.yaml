# The paper-scale campaign, version 4 (N = 10,000), on the loose-end protocol:
#   python3 -m snakemake --cores 2 --keep-going --rerun-incomplete \
#       --configfile config/paper_scale_v4.yaml --config results_dir=$HOME/results/paper_scale_v4
# 5 mu x 3 Gamma x 3 seeds = 45 packings, each from its own dilute gas (phi_i = 0.25, one
# gas per seed shared by every mu and Gamma), so that every Z line's structure forms at its
# own mu: no packing is compressed from a gas already near RCP (version 3's phi_i = 0.62
# gas gave one shared configuration to every frictional line).
# The protocol is the loose-end study's (docs/loose_end/README.md): a background drag of
# 3 collision times while the box deforms (compression.drag_collision_times), the knob that
# loosens mu = inf by 0.012 at Gamma = 1e-5 and still lets mu = 0 jam at RCP. At N = 2000
# (mu = inf, drag 3) phi = 0.570 at Gamma = 1e-5 and 0.605 at 1e-4 and 1e-3 alike: faster
# compression from a dilute gas does not bring a frictional line nearer RCP than ~0.61, so
# 1e-3 is not run and 3e-5 fills the gap (pilot: docs/loose_end/README.md, "Dense end").
# dt = 1.0 t0, 0.5 t0 at the fastest rate (version 2 lost atoms there at 1.0 t0).
# mu >= 1 at Gamma = 3e-5 and 1e-5 runs at dt = 0.5 t0 too: at 1.0 t0, 7 of those 12
# packings lost atoms in the gas (phi ~ 0.48), deterministically: p* jumped from 1.7e-6 to
# 1.3e-3 within 10 steps, and the neighbour list was rebuilt on consecutive steps
# ("Dangerous builds"), so grains were already moving 0.05 d per step. mu = 0.1 and 0.3
# never did: below mu ~ 1 the sliding limit bounds the tangential force, whose damping
# mode is the contact's stiffest. The same failing segment at dt = 0.5 t0 ran clean.
# Cost estimate (BENCHMARKS.md): about 8 core-hours. Put results_dir outside the work tree
# so that a later session resumes it.
sweep:
  N: 10000
  mu: [0.0, 0.1, 0.3, 1.0, .inf]
  Gamma: [1.0e-4, 3.0e-5, 1.0e-5]
  phi_i: [0.25]
  seeds: [1, 2, 3]
compression:
  drag_collision_times: 3
jamming:
  max_refinements: 200
  max_steps: 100000000
protocol:
  checkpoint_every: 100000
  timestep: 1.0
  timestep_by_Gamma:
    - {Gamma: 1.0e-4, timestep: 0.5}
    - {Gamma: 3.0e-5, mu_min: 1.0, timestep: 0.5}
    - {Gamma: 1.0e-5, mu_min: 1.0, timestep: 0.5}
lammps:
  runtime_minutes: 600
  mem_mb: 4000
studies:
  docs_dir: docs/paper_scale
  record_dir: campaigns/paper_scale
  n_stability_reference: campaigns/paper_scale_v4_n2000/tables
  previous_versions:
    - "version 3 (70 packings, phi_i up to 0.62, no drag): git show 93bf6d0:campaigns/paper_scale/README.md"
    - "version 2 (55 packings; dense fluid prepared in 10 + 10 d/v): git show 69cc661:docs/paper_scale/v2/README.md"
