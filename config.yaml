results_dir: results

# Default campaign: small enough for a 2-core laptop (about 5 minutes, BENCHMARKS.md).
# Every key is described, defaulted and bounded in workflow/schemas/config.schema.yaml.
# The paper-scale campaign is config/paper.yaml (snakemake --configfile config/paper.yaml).

material:
  diameter: 1.0e-4       # d [m], paper: 100 um
  shear_modulus: 2.9e+10  # G [Pa], paper: 29 GPa
  poisson_ratio: 0.2     # nu, paper: 0.2
  density: 2500          # rho [kg/m^3], glass
  restitution: 0.3       # normal restitution (sets contact damping)

sweep:
  N: 3000
  mu: [0.0, 0.1, 0.3, 1.0, .inf]
  Gamma: [1.0e-4, 1.0e-5]   # dimensionless: -t0 dlnV/dt, t0 = d sqrt(rho/G)
  phi_i: [0.4]
  seeds: [1]

protocol:
  gas_speed: 0.0         # rms velocity per component of the initial gas [m/s]; 0: at rest
  timestep: 0.5          # units of t0
  neighbor_skin: 0.1     # units of d
  strain_step: 5.0e-4    # first |dlnV| of the stop-and-relax refinement
  relax_steps: 20000
  relax_damping_time: 1000  # drag time (t0) while relaxing, drains rattlers' energy
  check_every: 100
  check_strain: 1.0e-4   # |dlnV| between pressure checks while compressing
  checkpoint_every: 20000

jamming:
  p_min: 1.0e-8          # relaxed p/G window that counts as jammed
  p_max: 2.0e-6
  ke_tol: 1.0e-6         # at rest: E_kin/(N V_g G) < ke_tol p/G
  max_refinements: 60
  max_steps: 5000000
  rattler_min_contacts_frictionless: 4
  rattler_min_contacts_frictional: 2
  force_tol: 1.0e-6
  gap_tol: 1.0e-3

lammps:
  executable: lmp
  mpiexec: mpiexec
  mpi_ranks: 1
  omp_threads: 1
  runtime_minutes: 60
  mem_mb: 2000

fluctuations:
  n_max_fraction: 0.1       # largest cluster n_max = floor(0.1 N) (paper ~N/10)
  n_seeds: 0                # 0: every particle of the contact network seeds clusters
  seed: 1                   # seed of the seed choice and of the random tie-break
  blocks_per_side: 3        # 3^3 spatial blocks of seeds for jackknife errors
  n_min_floor: 8            # linear window starts at n >= 8 ...
  min_window_ratio: 3.0     # ... and spans n_max / n_min >= 3
  exponent_tol: 0.1         # linear: |alpha - 1| <= 0.1 for var(W_n) ~ n^alpha ...
  exponent_err_max: 0.05    # ... with jackknife error of alpha <= 0.05 ...
  exponent_z: 2.0           # ... and |alpha - 1| <= 2 err(alpha)
  tie_break: random         # order within a BFS level: random (seeded) | distance
  finite_size_correction: true  # fit var(W_n) = sigma2 n (1 - n/N)
  grid_points: 40           # log-spaced n used in the window search and fit
  gap_tol: 1.0e-3           # geometric contacts [d] for packings without contacts
  color_by: Z               # figure 1b colour: Z | mu
  max_curves: 4             # packings in the figure 1b inset

# Packings made elsewhere: each entry {name, path, format (csv | xyz | lammps-data |
# lammps-dump), gap_tol [d], optional overlap_tol [d], mu, label} becomes the state point
# ext_{name} (formats: analysis/external.py).
external_packings: []

equation_of_state:
  sigma2_model: collapse   # collapse (one ln sigma2(phi) fit to all Z) | per_line
  degree: 1                # degree of the ln sigma2(phi) polynomial (1 = exponential)
  phi_rlp: lowest          # X -> infinity at: lowest phi of each line | theory Z/(Z + 2 sqrt 3)
  phi_rcp_source: value    # value (phi_rcp below) | mu0 (mean phi of the mu = 0 packings)
  phi_rcp: 0.634
  s_rcp_source: shannon    # shannon (mean s at mu = 0, Shannon table is an input) | value
  s_rcp: 1.1               # s(phi_RCP) [lambda] if not from the Shannon table (paper 1.1)
  s_rcp_err: 0.0
  n_grid: 201              # phi nodes per Z line
  n_boot: 200              # bootstrap replicas for X_err, s_err
  seed: 1

shannon:
  n_min: 1                  # smallest cluster size n
  n_max: 12                 # largest cluster size n
  m: 1000000                # clusters per n (seeds; with replacement when m > N, m_eff <= N)
  min_face_area: [0.0, 0.02, 0.1]  # face-area cuts / mean face area; first is primary
  mark_seed: false          # seed in its own vertex colour (rooted classes)
  bias_correction: miller_madow  # none | miller_madow | grassberger
  window_n_min: 4           # first n of the window for s
  ceiling_margin: 2.0       # resolved: H_plugin(n) <= ln m_eff - margin [nats]
  max_class_fraction: 0.1   # resolved: classes(n) <= fraction * m_eff
  s_estimator: last         # last: H(n_hi) - H(n_hi - 1) | fit: slope over the window
  bootstrap: 200            # replicas over distinct seeds for H_err, s_err
  seed: 20100               # generator seed (combined with the packing folder name)

meso:
  Z: [4.0, 4.5, 5.0, 5.5, 6.0]  # mechanical coordinations, one theory curve each (6: one state)
  h_z: 0.01                 # spacing of states in g(z) = C h_z^z (paper 0.01)
  normalisation: states     # C = h_z^-7 (derived) | unit_at_rcp | paper (C = 1) | normalised
  X_min: 1.0e-6             # log grid of compactivities [V_g / lambda]
  X_max: 1.0e+6
  n_X: 481                  # 40 points per decade
