# config/paper_scale.yaml restricted to its finished mu lines in /root/results/paper_scale_v3
# (docs/paper_scale/v3/finished_lines.py)
sweep:
  N: 10000
  mu:
  - 0.3
  - .inf
  Gamma:
  - 0.0001
  - 1.0e-05
  - 1.0e-06
  phi_i:
  - 0.4
  - 0.55
  - 0.6
  - 0.62
  seeds:
  - 1
  extra:
  - mu:
    - 0.0
    Gamma:
    - 0.0001
    phi_i:
    - 0.4
    seeds:
    - 1
  - mu:
    - 0.0
    Gamma:
    - 0.0001
    phi_i:
    - 0.62
    seeds:
    - 1
  - mu:
    - 0.0
    Gamma:
    - 1.0e-05
    phi_i:
    - 0.4
    seeds:
    - 1
  - mu:
    - 0.0
    Gamma:
    - 1.0e-06
    phi_i:
    - 0.4
    seeds:
    - 1
  - mu:
    - 0.1
    Gamma:
    - 0.0001
    phi_i:
    - 0.6
    seeds:
    - 1
  - mu:
    - 0.1
    Gamma:
    - 1.0e-05
    phi_i:
    - 0.4
    seeds:
    - 1
  - mu:
    - 0.1
    Gamma:
    - 1.0e-05
    phi_i:
    - 0.55
    seeds:
    - 1
  - mu:
    - 0.1
    Gamma:
    - 1.0e-05
    phi_i:
    - 0.6
    seeds:
    - 1
  - mu:
    - .inf
    Gamma:
    - 1.0e-05
    phi_i:
    - 0.4
    seeds:
    - 2
  - mu:
    - .inf
    Gamma:
    - 1.0e-05
    phi_i:
    - 0.4
    seeds:
    - 3
jamming:
  max_refinements: 200
  max_steps: 100000000
protocol:
  checkpoint_every: 100000
  timestep: 1.0
  timestep_by_Gamma:
  - Gamma: 0.0001
    timestep: 0.5
lammps:
  runtime_minutes: 600
  mem_mb: 4000
