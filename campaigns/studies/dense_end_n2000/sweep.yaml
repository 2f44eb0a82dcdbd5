results_dir: results_dense_end_n2000  # was /root/studies/v4pilot/drag
sweep:
  N: 2000
  mu: [0.0, 0.3, .inf]
  Gamma: [1.0e-3, 1.0e-4, 1.0e-5]
  phi_i: [0.25]
  seeds: [1]
jamming:
  max_refinements: 200
  max_steps: 100000000
protocol:
  checkpoint_every: 100000
  timestep_by_Gamma: [{Gamma: 1.0e-3, timestep: 0.25}, {Gamma: 1.0e-4, timestep: 0.5}]
lammps:
  runtime_minutes: 600
compression: {drag_collision_times: 3}
