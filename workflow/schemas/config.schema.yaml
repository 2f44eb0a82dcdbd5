$schema: "https://json-schema.org/draft/2020-12/schema"
title: jammed-matter entropy campaign
description: >
  The contract of a campaign. Every key is described, defaulted and bounded here; unknown
  keys are errors. Lengths in metres, stresses in pascals, times in the elastic time
  t0 = d sqrt(rho / G) unless stated.
type: object
additionalProperties: false
properties:
  results_dir:
    type: string
    default: results
    minLength: 1
    pattern: "^[^{}]+$"
    description: >
      Folder (relative to the working directory) that receives every table, figure and
      packing; logs go to logs/.
  material:
    type: object
    additionalProperties: false
    default: {}
    description: Grains. Defaults are the paper's glass beads.
    properties:
      diameter:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0
        default: 1.0e-4
        description: Grain diameter d in metres (paper 100 um).
      shear_modulus:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e+13
        default: 2.9e+10
        description: Shear modulus G in Pa (paper 29 GPa).
      poisson_ratio:
        type: number
        minimum: 0
        exclusiveMaximum: 0.5
        default: 0.2
        description: Poisson ratio nu (paper 0.2).
      density:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e+5
        default: 2500
        description: Grain mass density rho in kg/m^3 (glass 2500).
      restitution:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.3
        description: >
          Normal coefficient of restitution e used to set the contact damping gamma_n
          (and gamma_t = gamma_n / 2). A dissipative value drains kinetic energy so that
          the packing reaches mechanical equilibrium; it does not enter the static forces.

  sweep:
    type: object
    additionalProperties: false
    default: {}
    description: >
      The state points: the cartesian product mu x Gamma x phi_i x seeds, each with N grains.
    properties:
      N:
        type: integer
        minimum: 32
        maximum: 10000000
        default: 3000
        description: Number of grains per packing (paper 10,000).
      mu: &sweep_mu
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, minimum: 0}
        default: [0.0, 0.1, 0.3, 1.0, .inf]
        description: >
          Coulomb friction coefficients. `.inf` is infinite friction, run with the largest
          xmu LAMMPS accepts (1e+4); both values are recorded.
      Gamma: &sweep_Gamma
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, maximum: 1.0}
        default: [1.0e-4, 1.0e-5]
        description: >
          Compression rates, dimensionless: Gamma = -t0 dlnV/dt, the volumetric strain rate
          in units of the elastic time t0 = d sqrt(rho/G).
      phi_i: &sweep_phi_i
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, minimum: 0.05, maximum: 0.62}
        default: [0.4]
        description: >
          Initial (gas) volume fractions. At most 0.62 (the fluid gas, whose overlaps left
          at rest are removed at 0.62 and not at 0.63, N = 3000) and at most 0.6 for
          protocol.gas = rest (the gas of random points freed of overlaps by a soft
          repulsion is built at phi_i = 0.6 and fails at 0.62, measured at N = 150 and
          1000, tests/workflow/test_reliability.py).
      seeds: &sweep_seeds
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: integer, minimum: 1, maximum: 900000000}
        default: [1]
        description: Replica seeds; each seed gives an independent initial gas.
      extra:
        type: array
        default: []
        description: >
          Further sweeps at the same N, added to the product above (a state point in both
          is run once): e.g. replicas at one protocol per mu,
          `[{mu: [0.0, .inf], Gamma: [1.0e-5], phi_i: [0.4], seeds: [2, 3]}]`.
        items:
          type: object
          additionalProperties: false
          required: [mu, Gamma, phi_i, seeds]
          properties:
            mu: *sweep_mu
            Gamma: *sweep_Gamma
            phi_i: *sweep_phi_i
            seeds: *sweep_seeds
      max_state_points:
        type: integer
        minimum: 1
        maximum: 10000000
        default: 10000
        description: >
          Largest sweep the workflow accepts (state points of the product and of every
          extra sweep, counted before anything is written). A typo such as 1000 seeds for
          10 would otherwise plan and stamp thousands of packings; raise it on purpose for
          a larger campaign.

  compression:
    type: object
    additionalProperties: false
    default: {}
    description: >
      Knobs of the compression (jam.in section 3) for the loose end of the phase diagram
      (docs/loose_end/README.md). All off by default: with every knob off the deck runs as
      without them and the packings are the same to the last bit.
    properties:
      drag_collision_times:
        type: number
        minimum: 0
        maximum: 1.0e+6
        default: 0
        description: >
          A background drag (fix viscous, force -m v / tau, and viscous/sphere, torque
          -I omega / tau, I = m d^2 / 10) while the box deforms, given as tau / t_c; t_c =
          pi sqrt(m_eff / k) is the Hertz collision time at the reference overlap,
          k = (3/2) K_n sqrt(R_eff delta_ref), delta_ref = d (2 p_max G / K_n)^(2/3), about
          12 t0 for the default material and jamming.p_max. 0: no drag.
      ke_cap:
        type: number
        minimum: 0
        maximum: 1.0e+6
        default: 0
        description: >
          Kinetic-energy cap: the deformation is held (the grains move on at fixed volume)
          while the kinetic energy per grain exceeds ke_cap p d^3, p the larger of the
          virial pressure and jamming.p_max G (in a gas the virial pressure is itself
          collisional, ~ the kinetic energy, so a cap relative to it alone is never met),
          checked at every pressure check; it resumes once the energy is below. At mu = inf,
          Gamma = 1e-6 the uncapped ratio E_kin/(N p_max d^3) is ~1e-8 at phi < 0.4,
          ~1.6e-6 at 0.50-0.55 and ~1e-5 near jamming. 0: no cap.
      friction_phi:
        type: number
        minimum: 0
        maximum: 0.7
        default: 0
        description: >
          Friction switched on late: the contacts are frictionless in the first compression
          until phi reaches friction_phi (at the latest when that compression ends at
          p* > p_max), then have the state point's mu. 0: friction from the start of the
          compression, i.e. at phi_i. (The gas is frictionless and at rest when the
          compression starts, without contacts, so friction from the start of the gas and
          from phi_i make the same packing.)

  jamming_point:
    type: object
    additionalProperties: false
    default: {}
    description: >
      The jamming point phi_J, Z_J of every packing as p -> 0 (rule jamming_point,
      lammps_inputs/jamming_point.in; docs/loose_end/jamming_point.md): a ladder of
      pressures from the packing's restart file, fitted with the Hertz forms
      phi = phi_J + c p*^(2/3), Z = Z_J + c' p*^(1/3) on the unloading branch.
    properties:
      enabled:
        type: boolean
        default: true
        description: Run the ladder for every sweep packing (false - phi_J, Z_J are NaN).
      p_top:
        type: number
        minimum: 0
        maximum: 1.0e-2
        default: 0
        description: >
          Loading branch up to this p* before the unloading ladder; 0 (the default): none,
          the ladder decompresses the packing as it was made (Silbert, Soft Matter 6, 2918,
          2010). A loading branch compacts a loose frictional packing instead of
          compressing it: version 4's mu = 0.1, Gamma = 1e-5 packing (N = 10^4) went from
          phi = 0.6032 to 0.6114 at a nearly constant p* ~ 5e-6 when loaded to 1e-5, and
          the phi_J = 0.6106 of its unloading was that of the compacted packing. Raised
          (1e-4 - 1e-3) it is the decompression of a densified packing (the loose-end
          study's knob e).
      p_stop:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e-3
        default: 1.0e-7
        description: The unloading ladder ends at the first rung relaxed at p* <= p_stop.
      p_floor:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e-4
        default: 1.0e-9
        description: A rung relaxed below this p* is unjammed; the ladder ends there.
      rungs_per_decade:
        type: number
        minimum: 0.5
        maximum: 10
        default: 4
        description: >
          Rungs per decade of pressure (the target p* changes by 10^(1/this)). 4: a packing
          made at p* ~ 1e-6 has about four unloading rungs down to p_stop = 1e-7.
      relax_steps:
        type: integer
        minimum: 100
        maximum: 100000000
        default: 20000
        description: MD steps of one relaxation run of a rung.
      max_relax:
        type: integer
        minimum: 1
        maximum: 1000
        default: 10
        description: Most relaxation runs of a rung; a rung still not at rest is kept out of the fit.
      max_relax_load:
        type: integer
        minimum: 1
        maximum: 1000
        default: 2
        description: >
          Most relaxation runs of a loading rung. The loading branch only brings the packing
          to p_top and is not fitted; a frictionless packing near p -> 0 creeps under
          compression (its pressure fell from 5e-7 to 1e-7 over three loading rungs of
          200,000 steps at N = 10^4), so full relaxations there cost hours.
      max_load_rungs:
        type: integer
        minimum: 1
        maximum: 100
        default: 6
        description: >
          The loading branch ends after this many rungs, at whatever pressure it reached
          (p_top is reached in 3-4 rungs from a packing at p* ~ 1e-6 whose pressure rises).
      timestep:
        type: number
        minimum: 0
        maximum: 2.0
        default: 0
        description: >
          MD timestep of the ladder in units of t0; 0 - the packing's own (protocol.timestep).
          Above p* ~ 5e-5 a mu = inf packing (N = 2000) lost its atoms within 100 steps at
          0.5 t0 and ran at 0.25 t0: set it when p_top is raised.
      min_rungs:
        type: integer
        minimum: 3
        maximum: 20
        default: 3
        description: >
          Least number of settled unloading rungs for the Hertz fits (else the bracket, or
          NaN). The ladder ends at p_stop only once it has them: a packing made below
          p_stop goes on dilating until it has them or unjams.

  packings_table:
    type: object
    additionalProperties: false
    default: {}
    description: The table of packings (results/tables/packings.csv).
    properties:
      homogeneity_sigma:
        type: number
        exclusiveMinimum: 0
        maximum: 10
        default: 2.0
        description: >
          The homogeneity rule of the column `homogeneous` (analysis.fluctuations.homogeneous):
          a packing is heterogeneous when its plateau var(W_n)/n at n = N/10 over n = N/100
          exceeds that of an exactly extensive packing in the same box
          (analysis.fluctuations.plateau_reference: 0.909 at N = 10^4) by more than this
          many of its errors (plateau_err, spatial jackknife). The column is recorded; the
          equation of state does not read it yet.

  protocol:
    type: object
    additionalProperties: false
    default: {}
    description: Numerical protocol of the compression.
    properties:
      gas_speed:
        type: number
        minimum: 0
        maximum: 100
        default: 0.0
        description: >
          Root-mean-square velocity per component of the initial gas, m/s (Gaussian, zero
          total momentum). 0 (default) starts the compression from a gas at rest. Inelastic
          collisions cool the gas within a few collision times, but a hot start changes the
          large-scale structure of slowly compressed frictional packings (see the note in
          docs/physics_check.md).
      gas:
        type: string
        enum: [rest, fluid, agitated]
        default: fluid
        description: >
          The initial gas (lammps_inputs/gas_<gas>.in). The default is fluid: it is the
          paper's "gas at phi_i" (S(k_min) 0.046-0.052 at phi_i = 0.4, near the hard-sphere
          fluid's 0.043), it makes phi_i a working protocol axis up to 0.62 (mu = inf,
          Gamma = 1e-4, N = 3000: from phi_i = 0.55 a fluid jams at phi = 0.620, a gas at
          rest at 0.607; from 0.62, which only the fluid reaches, at 0.6365), and it gives slightly
          more homogeneous loose packings (docs/protocol_study.md). rest: random points with their
          overlaps removed (S(k_min) ~ 1, far from a fluid). fluid: an equilibrated
          elastic, frictionless Hertz fluid at phi_i (fluid_* keys; above fluid_phi_start
          made by a fast frictionless compression from there), whose velocities are then
          scaled to gas_speed; friction and dissipation come on when the compression
          starts. agitated: the fluid, then a Langevin thermostat (agitate_* keys) during
          the first compression, until the pressure first exceeds jamming.p_max; then the
          usual stop-and-relax refinement. Its S(k_min) and Q6 (gas_snapshots
          configurations) go into summary.json and packings.csv.
      fluid_speed:
        type: number
        exclusiveMinimum: 0
        maximum: 30
        default: 3.0
        description: >
          gas fluid/agitated: rms velocity per component of the elastic fluid while it is
          equilibrated, m/s (its overlaps stay below 1 % of d up to ~10 m/s; the
          equilibration times are in units of d / fluid_speed).
      fluid_time:
        type: number
        minimum: 0
        maximum: 100000
        default: 50
        description: >
          gas fluid/agitated: NVE equilibration of the fluid at min(phi_i, fluid_phi_start),
          in units of d / fluid_speed (50 = 114,000 steps at 3 m/s and dt = 0.5 t0). It
          relaxes the long-wave density fluctuations of the random points (S(k_min) = 0.45
          at N = 3000) to the fluid's: at phi = 0.4, N = 3000, S(k_min) = 0.05 from
          10 d / v on (Percus-Yevick: 0.04 at k -> 0, 0.043 at these wave vectors).
      fluid_phi_start:
        type: number
        exclusiveMinimum: 0
        maximum: 0.494
        default: 0.45
        description: >
          gas fluid/agitated: above this phi_i the fluid is made here and compressed to
          phi_i without friction or dissipation over fluid_compress_time (at most the
          freezing density 0.494: above it the equilibrium state is a crystal).
      fluid_compress_time:
        type: number
        exclusiveMinimum: 0
        maximum: 100000
        default: 0.2
        description: >
          gas fluid/agitated, phi_i > fluid_phi_start: duration of the frictionless
          compression of the fluid to phi_i (thermostatted at fluid_speed), units of
          d / fluid_speed. Short, so that the metastable fluid above the freezing density
          neither crystallises nor ages: the longer it spends there, the denser it jams
          (mu = 0, phi_i = 0.6, N = 3000: phi = 0.637 after 0.2 + 0.2 d / v of compression
          and stretch, 0.6425 after 1 + 1, 0.6468 after 10 + 10; docs/protocol_study.md).
      fluid_sample_time:
        type: number
        exclusiveMinimum: 0
        maximum: 100000
        default: 10
        description: >
          gas fluid/agitated, phi_i <= fluid_phi_start (the stable fluid): the
          gas_snapshots configurations are dumped evenly over this final NVE stretch at
          phi_i, units of d / fluid_speed.
      fluid_dense_sample_time:
        type: number
        exclusiveMinimum: 0
        maximum: 100000
        default: 0.2
        description: >
          gas fluid/agitated, phi_i > fluid_phi_start: fluid_sample_time's stretch for the
          metastable fluid, short for the reason given under fluid_compress_time; units of
          d / fluid_speed. The deck receives it as fluid_sample_time.
      agitate_speed:
        type: number
        exclusiveMinimum: 0
        maximum: 10
        default: 0.03
        description: >
          gas agitated: rms velocity per component that the Langevin thermostat (fix
          langevin ... omega yes, on translations and spins) drives the grains to during
          the first compression, m/s.
      agitate_damping_time:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e+9
        default: 1000
        description: gas agitated - damping time of the Langevin thermostat, units of t0.
      gas_snapshots:
        type: integer
        minimum: 2
        maximum: 1000
        default: 10
        description: >
          gas fluid/agitated: number of gas configurations dumped for S(k_min) and Q6 (the
          gas at rest has one configuration).
      timestep:
        type: number
        exclusiveMinimum: 0
        maximum: 2.0
        default: 0.5
        description: MD timestep in units of t0 (at every Gamma not in timestep_by_Gamma).
      timestep_by_Gamma:
        type: array
        default: []
        description: >
          Timesteps for particular rates, overriding `timestep` for the state points at that
          Gamma, e.g. `[{Gamma: 1.0e-4, timestep: 0.5}]`: the fastest compression has the
          hardest impacts, and at N = 10^4, mu = inf, Gamma = 1e-4 LAMMPS loses atoms at
          1.0 t0, which is stable at 1e-5 (docs/paper_scale/README.md). An entry with
          `mu_min` applies only to the packings at that Gamma with mu >= mu_min, e.g.
          `{Gamma: 1.0e-5, mu_min: 1.0, timestep: 0.5}`: with mu >= 1 the sliding limit
          no longer bounds the tangential force, whose damping mode (gamma_t = gamma_n/2,
          times 7/2 for the rolling inertia) is the stiffest of the contact, and at N = 10^4,
          drag 3, LAMMPS lost atoms at mu = 1 and inf, Gamma = 3e-5 and 1e-5, at 1.0 t0
          (config/paper_scale_v4.yaml). Where several entries match, the one with the
          largest mu_min wins. Each (Gamma, mu_min) at most once; a Gamma not in the sweep
          is ignored.
        items:
          type: object
          additionalProperties: false
          required: [Gamma, timestep]
          properties:
            Gamma:
              type: number
              exclusiveMinimum: 0
              maximum: 1.0
              description: A compression rate of the sweep.
            mu_min:
              type: number
              minimum: 0
              maximum: 1.0e+12
              default: 0.0
              description: >
                The entry applies to the packings at its Gamma with mu >= mu_min (0: every
                mu; finite, so mu = inf alone is reached by a large mu_min).
            timestep:
              type: number
              exclusiveMinimum: 0
              maximum: 2.0
              description: MD timestep in units of t0 for the packings at that Gamma.
      neighbor_skin:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0
        default: 0.1
        description: Neighbour-list skin in units of d (LAMMPS' SI default of 1 mm is 10 d).
      gas_timestep:
        type: number
        exclusiveMinimum: 0
        maximum: 2.0
        default: 0.5
        description: >
          MD timestep of the initial gas (rule gas, lammps_inputs/gas.in), units of t0. The
          gas has its own timestep so that one gas serves every Gamma, whatever
          timestep_by_Gamma gives the packings. The fluid is elastic and frictionless: at
          2.0 t0 its energy grows by 56 % over the equilibration, at 1.0 t0 its S(k_min)
          lies within the seed scatter of 0.5 t0 (docs/protocol_study.md, "Timestep").
      gas_neighbor_skin:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0
        default: 0.1
        description: >
          Neighbour-list skin of the initial gas (rule gas), units of d. In the fluid a skin
          of 0.1 d rebuilds the list every ~13-40 steps; a wider skin rebuilds it less often
          but checks more pairs every step: 0.25 d measured 0.92 times the cost at
          N = 10^4 and 1.09 times at N = 2000 (BENCHMARKS.md, "Shared gases and shorter
          relaxations"). The default 0.1 d is the skin the gas had before rule gas (the same
          gases to the last bit); the gas's configuration is the same physics at any skin,
          not the same bits.
      strain_step:
        type: number
        exclusiveMinimum: 0
        maximum: 0.1
        default: 5.0e-4
        description: >
          First volumetric strain step (|dlnV|) of the stop-and-relax refinement; halved at
          every reversal between compression and decompression, grown by 1.5 while the
          direction is kept.
      relax_steps:
        type: integer
        minimum: 100
        maximum: 100000000
        default: 20000
        description: Most MD steps of one relaxation at fixed volume.
      relax_damping_time:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e+9
        default: 1000
        description: >
          Drag time tau (units of t0) of a background drag (force -m v / tau, torque
          -I omega / tau) applied only in the relaxations of the stop-and-relax refinement
          (once a load-bearing state was seen), so that rattlers out of contact lose their
          kinetic energy. It does not act during compression.
      check_every:
        type: integer
        minimum: 1
        maximum: 1000000
        default: 100
        description: Steps between checks of the stopping criteria and progress lines.
      check_strain:
        type: number
        exclusiveMinimum: 0
        maximum: 0.01
        default: 1.0e-4
        description: >
          Volumetric strain |dlnV| between pressure checks while compressing (at most
          check_every steps apart). Smaller values stop closer to p_max at the cost of a
          virial evaluation more often (BENCHMARKS.md).
      checkpoint_every:
        type: integer
        minimum: 100
        maximum: 100000000
        default: 20000
        description: Steps between LAMMPS restart checkpoints during compression.

  jamming:
    type: object
    additionalProperties: false
    default: {}
    description: >
      When a packing counts as jammed: after relaxation at fixed volume the reduced pressure
      p* = p / G lies in [p_min, p_max], the reduced kinetic energy
      e* = E_kin / (N V_g G) is below ke_tol p*, and the grains are in force balance,
      <|F_i|> < f_tol p d^2.
    properties:
      p_min:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e-2
        default: 1.0e-8
        description: Smallest relaxed p* that counts as a jammed (load-bearing) packing.
      p_max:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e-2
        default: 2.0e-6
        description: >
          Largest relaxed p*; compression stops and relaxes once p* exceeds it.
          For Hertz contacts p* ~ (delta/d)^(3/2), so 2e-6 keeps the mean overlap
          well below 1e-3 d.
      p_dynamic:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e-2
        default: 1.0e-8
        description: >
          Before the first jammed state, a relaxation (at fixed volume, after the
          compression's p* exceeded p_max) ends as soon as p* < p_dynamic while the grains
          still move (e* >= ke_tol p*): the pressure was dynamic, and compression resumes.
          A granular gas cools only by its collisions (Haff's law, p ~ t^-2), so waiting
          for p* < p_min instead takes about 13 cooling times from p_max, 3.7 times as long
          as to p_max/20. At or below p_min (the default, equal to p_min's) it has no
          effect: the relaxation waits for p_min, the protocol before this key, the same
          packings to the last bit. Above p_min it shortens these relaxations, which at
          Gamma = 1e-4 are part of the protocol: the collisions while the gas cools at
          fixed volume compact it (measured in BENCHMARKS.md, "Shared gases and shorter
          relaxations").
      ke_tol:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e-2
        default: 1.0e-6
        description: >
          At rest when e* < ke_tol p*, i.e. the kinetic stress is a fraction ~ke_tol of
          the contact stress.
      f_tol:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 5.0e-3
        description: >
          In force balance when the mean net force on a grain, <|F_i|> (contact and
          friction forces, all grains), is below f_tol p d^2; a contact force is ~0.8 p d^2
          at phi ~ 0.64. The kinetic criterion alone accepts slowly creeping packings: at
          N = 10^4, mu = 0, p* ~ 3e-8 it stopped at <|F_i|> = 0.022 p d^2 with Z = 5.83
          after rattler removal; relaxing at fixed volume to 0.0023 p d^2 gave Z = 5.96
          (docs/paper_scale/force_balance.md). Recorded per packing as net_force_star,
          <|F_i|> / (G d^2).
      max_refinements:
        type: integer
        minimum: 1
        maximum: 1000
        default: 60
        description: Most stop-and-relax cycles before the run is declared not jammed.
      max_steps:
        type: integer
        minimum: 1000
        maximum: 10000000000
        default: 5000000
        description: MD step budget of one packing; exceeding it fails the state point.
      rattler_min_contacts_frictionless:
        type: integer
        minimum: 1
        maximum: 12
        default: 4
        description: >
          At mu = 0, particles with fewer force-carrying contacts than this (d + 1 = 4 in
          3D: normal forces alone need four non-coplanar contacts) are rattlers, removed
          iteratively before Z is counted.
      rattler_min_contacts_frictional:
        type: integer
        minimum: 1
        maximum: 12
        default: 2
        description: >
          At mu > 0, the same threshold. Two contacts whose forces lie along the chord
          between the contact points balance force and torque when friction is large
          enough, so the default is 2.
      force_tol:
        type: number
        minimum: 0
        maximum: 1.0
        default: 1.0e-6
        description: >
          A contact carries force when its normal force exceeds force_tol times the mean
          normal force.
      gap_tol:
        type: number
        minimum: 0
        maximum: 0.1
        default: 1.0e-3
        description: Geometric contact when the surface gap is at most gap_tol d (for z).

  lammps:
    type: object
    additionalProperties: false
    default: {}
    description: How LAMMPS is launched.
    properties:
      executable:
        type: string
        minLength: 1
        default: lmp
        description: LAMMPS executable (the `lmp` of the lammps wheel by default).
      mpiexec:
        type: string
        default: mpiexec
        description: MPI launcher used when mpi_ranks > 1.
      mpi_ranks:
        type: integer
        minimum: 1
        maximum: 100000
        default: 1
        description: MPI ranks per LAMMPS run (also the rule's `threads` and SLURM tasks).
      omp_threads:
        type: integer
        minimum: 1
        maximum: 256
        default: 1
        description: OpenMP threads per rank (OPENMP package, `-sf omp`) when above 1.
      runtime_minutes:
        type: integer
        minimum: 1
        maximum: 100000
        default: 60
        description: Wall-time request of one packing on a cluster (SLURM `runtime`).
      mem_mb:
        type: integer
        minimum: 100
        maximum: 10000000
        default: 2000
        description: Memory request of one packing on a cluster (SLURM `mem_mb`).

  cluster:
    type: object
    additionalProperties: false
    default: {}
    description: >
      Scheduler requests (SLURM `runtime` and `mem_mb`, profiles/slurm, docs/cluster.md) of
      the per-packing analysis rules that run as cluster jobs; a packing's own are in
      `lammps`. The cheap per-packing and table rules run in the head job
      (workflow/rules/cluster.smk). Not part of any result: changing them reruns nothing.
    properties:
      fluctuations:
        type: object
        additionalProperties: false
        default: {}
        description: The Voronoi fluctuation job of one packing (rule fluctuations).
        properties:
          runtime_minutes:
            type: integer
            minimum: 1
            maximum: 100000
            default: 30
            description: Wall-time request in minutes (SLURM `runtime`).
          mem_mb:
            type: integer
            minimum: 100
            maximum: 10000000
            default: 8000
            description: Memory request in MB (SLURM `mem_mb`).
      shannon:
        type: object
        additionalProperties: false
        default: {}
        description: The Shannon entropy job of one packing (rule shannon).
        properties:
          runtime_minutes:
            type: integer
            minimum: 1
            maximum: 100000
            default: 60
            description: Wall-time request in minutes (SLURM `runtime`).
          mem_mb:
            type: integer
            minimum: 100
            maximum: 10000000
            default: 8000
            description: Memory request in MB (SLURM `mem_mb`).

  fluctuations:
    type: object
    additionalProperties: false
    default: {}
    description: >
      Voronoi volume fluctuations of clusters of n contacting particles (rule fluctuations;
      analysis/fluctuations.py). Clusters grow on the largest connected component of the
      contact network (BFS level, then the tie-break, then index); the cross-check uses the
      n nearest centres. sigma2 comes from the weighted least-squares fit
      var(W_n) = sigma2 n (1 - n/N) + b n^(2/3) over [n_lo, n_max]; the fit is judged
      extensive when its residuals agree with their errors (chi2_max) and sigma2 is stable
      when n_lo doubles (shift_z). Errors: delete-one-block jackknife over spatial blocks
      of seeds (calibration against replicas: docs/fluctuation_calibration.md).
    properties:
      n_max_fraction:
        type: number
        exclusiveMinimum: 0
        maximum: 0.5
        default: 0.1
        description: Largest cluster size n_max = floor(n_max_fraction N) (paper ~N/10).
      n_seeds:
        type: integer
        minimum: 0
        maximum: 100000000
        default: 0
        description: >
          Number of cluster seeds, drawn at random (seed below) from the connected
          component; 0 means every particle of the component.
      euclid_seeds:
        type: integer
        minimum: 0
        maximum: 100000000
        default: 2000
        description: >
          Seeds of the cross-check clusters of the n nearest centres, drawn at random (seed
          below) from all particles; 0 means every particle. Its k-d tree query costs
          ~1 us per (seed, n), as much as the contact clusters at N = 10^4 with all seeds.
      seed:
        type: integer
        minimum: 0
        maximum: 4294967295
        default: 1
        description: >
          Seed of the random choice of cluster seeds, of the random tie-break and of the
          surrogate fields.
      blocks_per_side:
        type: integer
        minimum: 2
        maximum: 10
        default: 2
        description: >
          Seeds are grouped in b^3 spatial blocks for the jackknife errors. Blocks of L/2
          (b = 2) are nearly as large as the largest cluster (0.58 L across at N/10); the
          jackknife is still too small and is scaled by the surrogate factor (surrogates).
      surrogates:
        type: integer
        minimum: 2
        maximum: 1000
        default: 32
        description: >
          Independent-volume fields grown on the packing's own clusters and blocks. Their
          exact sigma2 is known, so the scatter of their fitted sigma2 against its jackknife
          error gives the factor (error_scale, ~1.5) applied to every jackknife error
          (analysis.fluctuations.surrogate_error_scale); the error of that factor is
          error_scale / sqrt(2 surrogates).
      n_lo:
        type: integer
        minimum: 1
        maximum: 100000
        default: 10
        description: >
          Lower end of the fit window [n_lo, n_max] (and 2 n_lo for the window-shift test).
          Below ~10 a contact cluster is the seed and part of its first shell, not a compact
          cluster with a surface (docs/fluctuation_calibration.md).
      chi2_max:
        type: number
        exclusiveMinimum: 0
        maximum: 100
        default: 3.0
        description: >
          Extensive only if the mean squared residual of the fit, in units of the
          jackknife error of each residual, is at most chi2_max.
      shift_z:
        type: number
        exclusiveMinimum: 0
        maximum: 10
        default: 2.0
        description: >
          Extensive only if sigma2 over [2 n_lo, n_max] differs from sigma2 over
          [n_lo, n_max] by at most shift_z times the error of sigma2.
      tie_break:
        type: string
        enum: [random, distance]
        default: random
        description: >
          Order within a BFS level: a fixed random rank per particle (seed above) or the
          distance to the seed. `distance` gives compact clusters but biases <W_n> low
          (nearest neighbours have the smallest cells).
      grid_points:
        type: integer
        minimum: 8
        maximum: 1000
        default: 40
        description: Log-spaced cluster sizes in [1, n_max]; the fit uses those >= n_lo.
      gap_tol:
        type: number
        minimum: 0
        maximum: 0.1
        default: 1.0e-3
        description: >
          Geometric contact (surface gap <= gap_tol d) for a packing that comes without
          contacts.
      histogram_sizes:
        type: array
        minItems: 1
        maxItems: 20
        uniqueItems: true
        items:
          type: integer
          minimum: 1
          maximum: 100000
        default: [1, 8, 27, 64, 216]
        description: >
          Cluster sizes n whose volumes W_n (every seed's n-cluster, with its block) are kept
          in cluster_volumes.csv for the overlapping histograms of W_n (rule
          overlapping_histograms); sizes above n_max are skipped. From one cell to ~200
          grains, the subsystem of McNamara et al. (PRE 80, 031301, 2009).
      color_by:
        type: string
        enum: [Z, mu]
        default: Z
        description: Colour of the points of figure 1b.
      max_curves:
        type: integer
        minimum: 1
        maximum: 20
        default: 4
        description: Packings shown in the inset of figure 1b.

  kgamma:
    type: object
    additionalProperties: false
    default: {}
    description: >
      k-Gamma fits of the single-cell Voronoi volumes (rule kgamma; analysis/kgamma.py,
      Aste et al., Europhys. Lett. 79, 24003, 2007), with V_min free and fixed.
    properties:
      v_min_fixed:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.694
        description: >
          Fixed V_min in d^3 for the column k_fixed (the regular dodecahedron circumscribing
          a sphere of diameter d, 0.694 d^3).
      blocks_per_side:
        type: integer
        minimum: 2
        maximum: 10
        default: 2
        description: Cells are grouped in b^3 spatial blocks for the jackknife errors of k.
      bins:
        type: integer
        minimum: 10
        maximum: 1000
        default: 60
        description: Bins of the collapsed histogram of (V - V_min)/(<V> - V_min) on [0, x_max].
      x_max:
        type: number
        exclusiveMinimum: 1
        maximum: 20
        default: 3.0
        description: >
          Upper end of the collapsed histogram (x = 3 is ~8 standard deviations above the
          mean for k ~ 12).

  overlapping_histograms:
    type: object
    additionalProperties: false
    default: {}
    description: >
      A second estimator of the compactivity (rule overlapping_histograms;
      analysis/histograms.py, McNamara et al., PRE 80, 031301, 2009): for neighbouring
      packings of one Z(mu) line, the slope of ln[P(W_n|X1)/P(W_n|X2)] against the volume
      W_n of an n-cluster (n in fluctuations.histogram_sizes) is -(1/X1 - 1/X2)/lambda,
      compared with Eq. (1)'s difference.
    properties:
      bins:
        type: integer
        minimum: 5
        maximum: 1000
        default: 40
        description: >
          Equal bins of W_n over the range both packings of a pair reach (the fit uses those
          where both counts reach min_count).
      min_count:
        type: number
        minimum: 1
        maximum: 10000
        default: 10
        description: >
          Smallest count of either packing for a common bin of W to enter the straight-line
          fit of ln(c1/c2) (Poisson errors 1/c1 + 1/c2 are Gaussian only for counts of ~10
          and more).
      z_max:
        type: number
        exclusiveMinimum: 0
        maximum: 10
        default: 2.0
        description: >
          A pair agrees with Eq. (1) when its two differences lie within z_max of their
          combined error (2: the agreement rule of paper_comparison.csv).

  external_packings:
    type: array
    default: []
    description: >
      Packings made elsewhere ("bring your own packing"). Each becomes a packing folder
      results/packing/ext_{name}/ (rule import_packing) and state point ext_{name} of every
      analysis stage. Formats are documented in analysis/external.py.
    items:
      type: object
      additionalProperties: false
      required: [name, path, format, gap_tol]
      properties:
        name:
          type: string
          pattern: "^[A-Za-z0-9][A-Za-z0-9_.-]*$"
          description: Short unique name; the state point id is ext_{name}.
        path:
          type: string
          minLength: 1
          description: Path of the file (relative to the working directory).
        format:
          type: string
          enum: [csv, xyz, lammps-data, lammps-dump]
          description: File format (see analysis/external.py).
        gap_tol:
          type: number
          minimum: 0
          maximum: 0.5
          description: Geometric contact when the surface gap is <= gap_tol mean diameters.
        overlap_tol:
          type: number
          minimum: 0
          maximum: 0.5
          default: 0.05
          description: The file is refused if a pair overlaps by more than this many d.
        mu:
          type: [number, "null"]
          minimum: 0
          default: null
          description: >
            Friction coefficient if known (.inf allowed); null (the default) records NaN
            and uses the frictional rattler threshold.
        label:
          type: [string, "null"]
          default: null
          description: Free-text label; null (the default) uses the file name.

  equation_of_state:
    type: object
    additionalProperties: false
    default: {}
    description: >
      Compactivity X(phi), Eq. (1), and entropy s(phi), Eq. (2), per Z(mu) line, from the
      fluctuation densities. X in V_g/lambda, s in lambda.
    properties:
      sigma2_model:
        type: string
        enum: [collapse, per_line]
        default: collapse
        description: >
          Smooth model of the fluctuation density sigma2(phi) that is integrated.
          `collapse`: one weighted fit ln sigma2 = poly(phi) to the packings of all Z (the
          paper finds they collapse onto one curve). `per_line`: the same fit on each Z line
          separately.
      degree:
        type: integer
        minimum: 0
        maximum: 4
        default: 1
        description: >
          Polynomial degree of the ln sigma2(phi) fit (1 = exponential form), capped at the
          number of distinct phi values minus 1 of the fitted set.
      phi_rlp:
        type: string
        enum: [lowest, theory, extrapolated]
        default: lowest
        description: >
          Lower limit phi_RLP of Eq. (1), where X is infinite, per Z line, never moved by a
          fit: the lowest phi of ALL the line's packings whatever their fit status
          (`lowest`), the theory value Z/(Z + 2 sqrt 3) (`theory`), or phi_RLP(Gamma -> 0)
          of results/tables/rlp.csv (`extrapolated`; a line without a fit there falls back to
          `lowest`, recorded in the column phi_rlp_source).
      phi_rcp_source:
        type: string
        enum: [value, mu0]
        default: mu0
        description: >
          Upper limit phi_RCP of Eq. (2): the value `phi_rcp` (`value`) or the mean phi of
          the mu = 0 packings (`mu0`, falling back to `phi_rcp` when there are none). The
          mu = 0 packings are the RCP state (one row, their sigma2 recorded as the test of
          X -> 0), not a line; a frictional line whose phi_RLP is not below phi_RCP takes
          its densest packing as its own phi_RCP; see analysis/equation_of_state.py.
      phi_rcp:
        type: number
        exclusiveMinimum: 0.3
        exclusiveMaximum: 0.75
        default: 0.634
        description: phi_RCP used when phi_rcp_source is `value` (6/(6 + 2 sqrt 3) = 0.634).
      s_rcp_source:
        type: string
        enum: [shannon, value]
        default: shannon
        description: >
          Integration constant s(phi_RCP) of Eq. (2), written once by rule `s_rcp` to
          results/tables/s_rcp.json (value, statistical and systematic error, source,
          packings) and read by equation_of_state, fig1e, fig1 and paper_comparison.
          `shannon`: the mean Shannon entropy s of the mu = 0 packings of
          results/tables/shannon_entropy.csv (then the rule's input), statistical error
          max(propagated, replica scatter), systematic error the mean s_sys; falling back to
          `s_rcp` (warning, recorded) if it has no finite value. `value`: `s_rcp` +- `s_rcp_err`,
          and the Shannon table is not an input.
      s_rcp:
        type: number
        minimum: -100
        maximum: 100
        default: 1.1
        description: s(phi_RCP) in units of lambda when not taken from the Shannon table (paper 1.1).
      s_rcp_err:
        type: number
        minimum: 0
        maximum: 100
        default: 0.0
        description: Uncertainty of the configured s_rcp, propagated into s_err.
      n_grid:
        type: integer
        minimum: 5
        maximum: 100000
        default: 201
        description: Nodes of the phi grid of each line (phi_RLP to max(line's phi, phi_RCP)).
      n_boot:
        type: integer
        minimum: 0
        maximum: 100000
        default: 200
        description: >
          Bootstrap replicas for X_err and s_err (packings resampled within each line,
          sigma2 perturbed by sigma2_err); 0 leaves the errors NaN.
      seed:
        type: integer
        minimum: 0
        maximum: 4294967295
        default: 1
        description: Seed of the bootstrap random generator.
      plateau_max:
        type: number
        minimum: 1
        maximum: 100
        default: 1.15
        description: >
          A packing whose plateau (var(W_n)/n at N/10 over that at N/100) exceeds this, or
          whose fit_status is not `extensive`, enters Eq. (1) with var(W_n)/n at n ~ N/10
          (sigma2_nmax), the paper's reading (1.15: the paper-scale campaign's homogeneity target). The threshold
          does not set the systematic X_sys, s_sys: that is the larger change with those
          packings at their window fit or with every packing at sigma2_nmax, the whole
          range of plateau_max.
      heterogeneous:
        type: string
        enum: [exclude, keep]
        default: exclude
        description: >
          The packings that packings.csv judges heterogeneous (homogeneous = 0: plateau
          above that of an exactly extensive packing in the same box by more than
          packings_table.homogeneity_sigma of its error, analysis.fluctuations.homogeneous)
          are left out of the equation of state, from its fits and from its lines' phi
          ranges (`exclude`), or kept (`keep`). The EOS is computed the other way too, and
          the change is reported as X_hom, s_hom: the cut is a chosen one.
      collapse_alpha:
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
        default: 0.05
        description: >
          Significance level of the Fig. 1b collapse test (analysis.eos.collapse_test,
          recorded as sigma2_collapse in equation_of_state.csv.provenance.json and written on
          fig1b and panel b of fig1): the fluctuation densities of all Z lines are said to
          collapse onto one curve, as the paper finds, when the nested chi2 test of one
          ln sigma2 fit against one per line gives p >= collapse_alpha; not to collapse when
          p is below it even with the errors scaled by the per-line fits' chi2/dof (where
          above 1); undecided otherwise.
      rlp_plateau_points:
        type: integer
        minimum: 3
        maximum: 100
        default: 3
        description: >
          The `rlp` plateau rule: phi_RLP is the weighted mean of the slowest compression
          rates when at least this many of them (one value per rate: the mean over seeds,
          with its standard error) agree within rlp_sigma errors (analysis/rlp.py).
      rlp_sigma:
        type: number
        exclusiveMinimum: 0
        maximum: 10
        default: 2.0
        description: >
          Agreement of the plateau rule (|phi_k - mean| <= rlp_sigma combined errors) and
          the refusal of the `rlp` step: a limit is refused when a packing of the same mu is
          looser than phi_RLP - rlp_sigma phi_rlp_err.
      rlp_n_free:
        type: integer
        minimum: 4
        maximum: 1000
        default: 4
        description: >
          Least number of distinct Gamma for the `rlp` rule beta_free, phi = phi_RLP +
          a Gamma^beta with all three free (used when no plateau is found); no exponent is
          ever fixed.

  shannon:
    type: object
    additionalProperties: false
    default: {}
    description: >
      Shannon entropy of cluster classes (analysis/shannon.py, docs/shannon.md). Clusters
      of n particles (the n nearest to a uniform random point: Vink & Barkema's sampling;
      connected clusters grown on the network from a random grain; or the deterministic
      growth from a seed particle), classed exactly (colour refinement, else nauty);
      H(n) = -sum p ln p in nats (lambda = 1); s from the increments H(n) - H(n-1) where
      H(n) stays well below ln m_eff (m_eff: distinct clusters drawn). Errors: jackknife
      over spatial blocks (s_err), the spread over face cuts (s_sys) and over windows of n
      (s_sys_lo, s_sys_hi). Rules shannon, shannon_tables, shannon_figure.
    properties:
      n_min:
        type: integer
        minimum: 1
        maximum: 39
        default: 1
        description: Smallest cluster size n for which H(n) is computed.
      n_max:
        type: integer
        minimum: 2
        maximum: 40
        default: 12
        description: Largest cluster size n (must exceed n_min and not exceed N).
      m:
        type: integer
        minimum: 1
        maximum: 100000000
        default: 300000
        description: >
          Draws of the primary reading per packing: uniform random points (random_point;
          every draw is an independent cluster, m >> N adds information), seed grains of
          independent growths (grown), or seed particles drawn with replacement
          (deterministic; a repeated seed is the same cluster, m_eff <= N). 3e5: the
          increments dH(n <= 10) and s_err are the same as at 10^6 within 0.005
          (docs/shannon_convergence.md: the block jackknife dominates the error), at 0.3 of
          the cost.
      m_systematics:
        type: integer
        minimum: 1
        maximum: 100000000
        default: 100000
        description: >
          Draws of each alternative reading (systematics); s at n = 10 is converged in m
          from ~10^5 draws on (docs/shannon_convergence.md).
      rule:
        type: string
        enum: [random_point, grown, deterministic]
        default: random_point
        description: >
          Primary cluster rule. random_point: the n particles nearest to a uniform random
          point of the box (Vink & Barkema; a cluster is drawn with probability proportional
          to the volume of its order-n Voronoi region). grown: a connected cluster grown on
          the network from a uniform random grain, each step adding a grain drawn uniformly
          among the cluster's boundary grains (key boundary). deterministic: a seed particle
          and the n - 1 particles nearest to it in hop distance, then Euclidean distance (at
          most N distinct clusters).
      alternative_rules:
        type: array
        items:
          type: string
          enum: [random_point, grown, deterministic]
        uniqueItems: true
        default: [grown, deterministic]
        description: >
          With systematics, the other cluster rules computed on the primary network (factor
          rule) and, except deterministic, on the other network (factor rule_network); each
          is a row of its own in shannon_entropy.csv (column primary false).
      boundary:
        type: string
        enum: [grains, edges]
        default: grains
        description: >
          Growth measure of the grown rule: grains = the grain added is uniform over the
          grains outside the cluster that share a network edge with it; edges = uniform over
          the boundary edges (a grain with c links into the cluster is c times as likely).
      network:
        type: string
        enum: [voronoi, contact]
        default: voronoi
        description: >
          Primary network whose induced subgraphs are classed: voronoi (particles sharing a
          Voronoi face, the paper's network) or contact (the packing's contact list).
      min_face_area:
        type: array
        minItems: 1
        maxItems: 8
        uniqueItems: true
        items: {type: number, minimum: 0, maximum: 10}
        default: [0.0, 0.02]
        description: >
          Face-area cuts of the Voronoi network, relative to the mean face area: faces below
          are dropped (near-degenerate Voronoi vertices give tiny, fragile faces). The first
          entry is the primary one; the others are alternative readings for s_sys.
      systematics:
        type: boolean
        default: true
        description: >
          Also compute the alternative readings (each other face cut, the other network, the
          other rule; one factor at a time) and report s_sys = max |s(reading) - s(primary)|
          in shannon_entropy.csv; all readings go to shannon_thresholds.csv.
      sys_factors:
        type: array
        items:
          type: string
          enum: [face_cut, network, rule, rule_network]
        uniqueItems: true
        default: [face_cut]
        description: >
          The factors whose alternative readings enter s_sys (the others are computed and
          reported in shannon_thresholds.csv, with in_s_sys false). Default: the face cut
          only. The other network and the other cluster rules are readings of their own
          (rows of shannon_entropy.csv), not a systematic of the primary: the contact
          network is another graph, and the deterministic rule's s is capped by N.
      mark_seed:
        type: boolean
        default: false
        description: >
          Give the seed (the particle nearest to the point, or the seed particle) its own
          vertex colour, so classes are rooted graphs.
      bias_correction:
        type: string
        enum: [none, miller_madow, grassberger, chao_shen]
        default: chao_shen
        description: >
          Finite-sample correction of H: none (plug-in), miller_madow (+ (K-1)/(2 M)),
          grassberger (Grassberger 2003, digamma form), chao_shen (Chao & Shen 2003,
          coverage-adjusted Horvitz-Thompson; for the undersampled largest n).
      window_n_min:
        type: integer
        minimum: 1
        maximum: 39
        default: 4
        description: >
          First n of the window for s (smaller clusters are not yet in the n -> infinity
          regime). Must lie in [n_min, n_max).
      ceiling_margin:
        type: number
        minimum: 0
        maximum: 20
        default: 2.0
        description: >
          Window criterion, part 1: n is resolved when the plug-in H(n) <= ln m_eff -
          ceiling_margin (nats), m_eff the number of distinct clusters drawn.
      max_class_fraction:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.1
        description: >
          Window criterion, part 2: n is resolved when the number of classes is at most
          this fraction of m_eff. The window is the run of resolved n from window_n_min;
          with fewer than two sizes, s is NaN and the reason is recorded.
      s_estimator:
        type: string
        enum: [plateau, fixed, last, fit, extrapolate]
        default: plateau
        description: >
          s from the window: plateau = mean of dH(n) over s_window (the plateau of the
          increments; the last as many resolved increments when s_window is not resolved);
          fixed = H(s_n) - H(s_n - 1) at one size (NaN unless s_n is resolved); last =
          H(n_hi) - H(n_hi - 1) (n_hi depends on N and m); fit = least-squares slope of H(n)
          over the window; extrapolate = intercept of a fit H(n) - H(n-1) = s + a/n over the
          window. Whatever the estimator, s_lo and s_hi (the smallest and largest plateau
          over every reasonable window) and the trend of dH are reported.
      s_window:
        type: array
        minItems: 2
        maxItems: 2
        items: {type: integer, minimum: 2, maximum: 40}
        default: [8, 10]
        description: >
          [a, b]: the increments dH(a..b) averaged by the plateau estimator, inside
          (window_n_min, n_max]. 8-10: the three largest sizes resolved at N >= 2000 with
          m = 3e5 on every mu (docs/shannon.md).
      limit_n_min:
        type: integer
        minimum: 2
        maximum: 40
        default: 7
        description: >
          Smallest n of a reasonable window: the plateaus of every run of at least
          limit_increments consecutive increments in [max(limit_n_min, n_lo + 1), n_hi]
          give s_lo and s_hi, the two-sided window systematic (s_sys_lo = s - s_lo,
          s_sys_hi = s_hi - s). 7: below, the clusters are the seed's first shell.
      limit_increments:
        type: integer
        minimum: 2
        maximum: 20
        default: 2
        description: >
          Shortest run of increments of a reasonable window; also the number of last
          resolved increments whose least-squares slope in n is the trend dH_slope. 2: the
          increments oscillate with the shell structure (dH(8) < dH(7) at mu = 0), so a
          window of two already averages one oscillation, and longer minimum windows would
          average away the rise of dH at the largest resolved n.
      trend_sigma:
        type: number
        exclusiveMinimum: 0
        maximum: 10
        default: 2.0
        description: >
          Convergence criterion: dH(n) has converged (column converged) when its slope over
          the last limit_increments resolved increments is within trend_sigma jackknife
          errors of zero. When it has not, s(phi_RCP) is reported as the range [s_lo, s_hi]
          (s_rcp.json) and not as a limit.
      s_n:
        type: integer
        minimum: 2
        maximum: 40
        default: 10
        description: >
          Cluster size of the fixed estimator, in (window_n_min, n_max]: the largest size
          resolved at N >= 2000 with m = 10^6 (random_point, Voronoi network).
      blocks_per_side:
        type: integer
        minimum: 1
        maximum: 10
        default: 2
        description: >
          Jackknife errors (H_err, dH_err, s_err): the box is cut into b^3 blocks and each
          is left out in turn (clusters assigned by their point or seed). 1: no errors.
          Default 2, the largest blocks (L/2, 6.8 d at N = 3000): neighbouring blocks share
          structure across their faces, so smaller blocks give smaller errors: on 12
          replicas (mu = 0, N = 3000) the replica scatter of s is 1.37, 1.49, 1.54, 1.64
          times the rms s_err at b = 2, 3, 4, 6 (docs/shannon_convergence.md). With 8
          blocks one packing's error is itself known to about +-27 %.
      seed:
        type: integer
        minimum: 0
        maximum: 4294967295
        default: 20100
        description: >
          Seed of the generators (points, seed draws), combined with the packing's folder
          name and the reading, so packings and readings get independent streams.

  meso:
    type: object
    additionalProperties: false
    default: {}
    description: >
      Mesoscopic Z-ensemble theory (paper Eq. 5; docs/theory.md): w(z) = 2 sqrt(3) V_g / z,
      g(z) = C h_z^z on z in [Z, 6]; phi(X) and s_meso(X) in units V_g = lambda = 1.
      The constant s(phi_RCP) added in Fig. 1e is that of results/tables/s_rcp.json
      (rule s_rcp, keys equation_of_state.s_rcp_*).
    properties:
      Z:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, minimum: 4, maximum: 6}
        default: [4.0, 4.5, 5.0, 5.5, 6.0]
        description: >
          Mechanical coordinations Z (lower limit of the z integral), one theory curve each.
          Z = 6 is the frictionless limit: a single state at z = 6 (phi = phi_RCP).
      h_z:
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
        default: 0.01
        description: Spacing of states h_z in g(z) = C h_z^z (paper 0.01; theory needs h_z < 1).
      normalisation:
        type: string
        enum: [states, unit_at_rcp, paper, normalised]
        default: states
        description: >
          Constant C of g(z) = C h_z^z. states: C = h_z^-7 (1/h_z states per unit z, weight
          h_z^(z-6)), derived so that s_meso vanishes at phi_RCP - phi = 0.0142 h_z
          (proportional to h_z, 1.4e-4 for h_z = 0.01) and is 0 for the frictionless state;
          unit_at_rcp: C = h_z^-6; paper: C = 1; normalised: integral of g over [Z, 6] is 1.
      X_min:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e+6
        default: 1.0e-6
        description: Smallest compactivity of the log grid, in V_g / lambda (must be < X_max).
      X_max:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e+6
        default: 1.0e+6
        description: Largest compactivity of the log grid, in V_g / lambda.
      n_X:
        type: integer
        minimum: 2
        maximum: 100000
        default: 481
        description: Number of log-spaced compactivities from X_min to X_max (40 per decade).
  studies:
    type: object
    additionalProperties: false
    default: {}
    description: >
      The studies of a finished campaign (target `studies`, workflow/rules/studies.smk,
      docs/studies.md): the pages and figures of docs/ made from results_dir and from the
      committed campaign folders under campaigns/.
    properties:
      docs_dir:
        type: string
        default: ""
        pattern: "^[^{}]*$"
        description: >
          Folder of the campaign's study pages and figures (config/paper_scale.yaml:
          docs/paper_scale); empty: results_dir/studies.
      record_dir:
        type: string
        default: ""
        pattern: "^[^{}]*$"
        description: >
          Campaign folder that receives the campaign's tables and manifest.yaml (rule
          campaign_record; config/paper_scale.yaml: campaigns/paper_scale); empty:
          results_dir/record.
      tables_dir:
        type: string
        default: ""
        pattern: "^[^{}]*$"
        description: >
          Tables folder the table-based studies read (physics, history, sigma2_form,
          n_stability, eos_systematics); empty: results_dir/tables. A committed campaign
          folder's tables (campaigns/paper_scale/tables) rebuild its pages without its dumps.
      previous_versions:
        type: array
        default: []
        items: {type: string, minLength: 1}
        description: >
          Earlier versions of the campaign, each cited by the commit where git still has it;
          copied into manifest.yaml.
      n_stability_reference:
        type: string
        default: ""
        pattern: "^[^{}]*$"
        description: >
          Tables folder of the same campaign at another N (rule study_n_stability); empty:
          no n_stability page.
      seeds_tables:
        type: string
        default: ""
        pattern: "^[^{}]*$"
        description: >
          Tables folder of a campaign with several seeds at every phi_i = 0.4 state point
          (rules study_seeds and study_seeds_physics); empty: no seeds pages.
      seeds_reference_rlp:
        type: string
        default: ""
        pattern: "^[^{}]*$"
        description: rlp.csv of the one-seed campaign the seeds extend (rule study_seeds).
      history_extras:
        type: array
        default: []
        items: {type: string, minLength: 1, pattern: "^[^{}]+$"}
        description: >
          Tables folders of further seeds of the campaign's state points, added to sections 1
          and 3 of the history page (rule study_history).
      n5e4_pages:
        type: array
        default: []
        description: >
          Pages of one state point at several N (rule study_n5e4), each a page name and its
          tables folders (the first one's state points are printed).
        items:
          type: object
          additionalProperties: false
          required: [page, tables]
          properties:
            page:
              type: string
              pattern: "^[A-Za-z0-9_]+$"
              description: Page name (docs_dir/<page>.md).
            tables:
              type: array
              minItems: 1
              items: {type: string, minLength: 1, pattern: "^[^{}]+$"}
              description: Tables folders, one campaign (one N) each.
      protocol_runs:
        type: array
        default: []
        description: >
          Runs whose packings become rows of the protocol study (rule study_protocol_study,
          docs/protocol_study.md).
        items:
          type: object
          additionalProperties: false
          required: [label, results_dir]
          properties:
            label:
              type: string
              pattern: "^[A-Za-z0-9_.]+$"
              description: Protocol label of the run's rows.
            results_dir:
              type: string
              minLength: 1
              pattern: "^[^{}]+$"
              description: The run's results_dir.
      protocol_mu:
        type: array
        default: []
        items: {type: number, minimum: 0}
        description: >
          Frictions kept in the protocol study's rows (empty: every packing).
      calibration_packings:
        type: array
        default: []
        items: {type: string, minLength: 1, pattern: "^[^{}]+$"}
        description: >
          Packing folders (results_dir/packing/<sp>) of the replicas of the Shannon error
          calibration (rule study_shannon_calibration, docs/shannon_convergence.md).
      intensivity_packings:
        type: array
        default: []
        items: {type: string, minLength: 1, pattern: "^[^{}]+$"}
        description: >
          Packing folders (results_dir/packing/<sp>) of the intensivity of H(n), dH(n) and
          s against N (rule study_shannon_intensivity,
          analysis/studies/shannon_intensivity.py, docs/shannon.md).
      intensivity_fcc_sizes:
        type: array
        default: [2048, 10976, 50000]
        items: {type: integer, minimum: 32, maximum: 10000000}
        description: >
          Target sizes N of the jittered-FCC stand-in of rule study_shannon_intensivity
          (N = 4 c^3 nearest each; empty: real packings only).
      intensivity_m:
        type: integer
        minimum: 1000
        maximum: 100000000
        default: 100000
        description: Draws per cluster rule and case of rule study_shannon_intensivity.
      convergence_packings:
        type: array
        default: []
        description: >
          The packings of the convergence of H(n) with m and n (rule
          study_shannon_convergence, analysis/studies/shannon_convergence.py,
          docs/shannon_convergence.md), each with its own sample sizes.
        items:
          type: object
          additionalProperties: false
          required: [folder, m_max, n_max]
          properties:
            folder:
              type: string
              minLength: 1
              pattern: "^[^{}]+$"
              description: A packing folder, results_dir/packing/<sp>.
            m_max:
              type: integer
              minimum: 1
              maximum: 100000000
              description: The primary reading at m = 1e4 .. m_max random points.
            n_max:
              type: integer
              minimum: 1
              maximum: 16
              description: Cluster sizes 1..n_max.
            m_readings:
              type: integer
              minimum: 0
              maximum: 100000000
              default: 0
              description: The three alternative readings at this m (0 skips them).
            m_big:
              type: integer
              minimum: 0
              maximum: 1000000000
              default: 0
              description: This many points at n = 9, 10 only (0 skips them).
