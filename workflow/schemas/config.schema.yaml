$schema: "https://json-schema.org/draft/2020-12/schema"
title: granular-temperature study configuration
description: >
  Independent inputs of a study. Units: LAMMPS lj units with mean flow-disk
  diameter d_m = 1, mass of a mean disk m_d = 1, time unit tau. Every derived
  number (gamma_n, t_c, dt, H, steps, sampling) is computed by simulation.params.
type: object
additionalProperties: false
required: [study]
properties:
  study:
    type: string
    pattern: "^[A-Za-z0-9_.-]+$"
    description: Name of the study; results go to results/<study>/.
  seeds:
    type: array
    items: {type: integer, minimum: 0, maximum: 900000000}
    minItems: 1
    default: [1]
    description: Random seeds; every packing and run is repeated for each seed.
  geometry:
    enum: [walls, lees_edwards]
    default: walls
    description: >
      walls: the disks sit between two walls of frozen disks, periodic in x, sheared by
      moving the top wall at v_wall. lees_edwards: bulk shear in a box periodic in x and
      y (no walls), deformed by fix deform at gamma_dot = v_wall / L_y, with L_y the
      height the gap H would have; v_wall is then the wall-equivalent speed (in the
      ramp the box height shrinks as the gap would).
  dimension:
    enum: [2, 3]
    default: 2
    description: >
      2: disks in the x-y plane (the paper's system). 3: spheres, the box periodic in z as
      well (depth system.box_depth; the walls are square sheets of frozen spheres in x-z),
      shear along x, gradient along y; nu is then a volume fraction (jamming near 0.64 for
      linear springs, whose viscous friction holds no static load, near 0.58 for Hertz-Mindlin
      at mu = 0.5). Every column keeps its name. The Einstein
      response (response.enabled) is 2D only.

  lammps:
    type: object
    additionalProperties: false
    default: {}
    properties:
      executable:
        type: string
        default: lmp
        description: LAMMPS binary (the PyPI wheel's `lmp`, or a cluster module's binary).
      launcher:
        type: string
        default: ""
        description: >
          MPI launcher prefix for runs with more than one rank, with {ranks} for the
          number of ranks, e.g. "mpirun -np {ranks}" or "srun -n {ranks}". Empty: run serial.
      ranks:
        type: integer
        minimum: 1
        default: 1
        description: MPI ranks per shear/ramp run (needs a launcher when > 1).
      progress_interval:
        type: number
        minimum: 0
        default: 30
        description: >
          Wall time between two progress lines of a LAMMPS run (step, percent, ETA) in
          its rule log and on the console [s]; 0 = at every thermo output.
      templates:
        type: string
        default: lammps_inputs
        description: >
          Directory holding in.prepare.lmp, in.shear.lmp, in.ramp.lmp (walls) and
          in.le_prepare.lmp, in.le_shear.lmp, in.le_ramp.lmp (lees_edwards).

  system:
    type: object
    additionalProperties: false
    default: {}
    properties:
      n_flow:
        type: integer
        minimum: 1
        maximum: 10000000
        default: 300
        description: >
          Number of flow disks (at most 1e7: far beyond what a 2D granular study runs; the
          cost model, python -m simulation.cost, gives the price of a size first).
      wall_length:
        type: number
        minimum: 4
        maximum: 100000
        default: 20.0
        description: Length of each wall = periodic length L_x [d_m]; the paper uses 50.
      box_depth:
        type: number
        minimum: 2
        maximum: 100000
        default: 8.0
        description: >
          3D only: periodic depth L_z of the box in z [d_m], a whole number of wall-sphere
          diameters (L_x / round(L_x)); a 2D box is 1 thick whatever this says.
      size_distribution:
        enum: [uniform, bidisperse]
        default: uniform
        description: Flow-disk diameters uniform in d_m (1 +/- polydispersity), or two sizes.
      polydispersity:
        type: number
        minimum: 0
        maximum: 0.5
        default: 0.1
        description: Half-width of the uniform diameter distribution [d_m]; the paper uses 0.1.
      bidisperse_ratio:
        type: number
        minimum: 1
        maximum: 3
        default: 1.4
        description: Large/small diameter ratio for the bidisperse option (mean diameter d_m).
      lattice_spacing:
        type: number
        minimum: 1.0
        maximum: 3.0
        default: 1.2
        description: Initial square-lattice spacing in units of the largest diameter.
      initial_temperature:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e+6
        default: 1.0
        description: Temperature of the random initial velocities [m_d (d_m/tau)^2].

  contact:
    type: object
    additionalProperties: false
    default: {}
    properties:
      model:
        enum: [hooke, hertz]
        default: hooke
        description: >
          Contact law. hooke: linear spring-dashpot (gran/hooke, the paper's; k_n, e_n, mu).
          hertz: Hertz normal force with a Mindlin tangential spring (pair_style granular
          hertz/material, mindlin, coeff_restitution damping; youngs_modulus, poisson, e_n,
          mu), its
          time step from the contact time at the study's largest impact speed.
      k_n:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e+12
        default: 2.0e+5
        description: >
          hooke: normal spring constant [m_d/tau^2] (at most 1e12; the time step shrinks as
          1/sqrt(k_n), so each factor 100 costs 10x the steps).
      tangential:
        enum: [viscous, spring]
        default: viscous
        description: >
          hooke: the tangential force. viscous (the paper's): gamma_t m_eff v_t capped at
          mu F_n, no static friction (gran/hooke). spring: a history spring k_t = 2/7 k_n
          with the same damping gamma_t = gamma_n/2, capped at mu F_n (gran/hooke/history):
          a contact loaded below mu F_n holds.
      youngs_modulus:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e+14
        default: 1.0e+7
        description: >
          hertz: Young's modulus of the disks [m_d/(tau^2 d_m)]; the contact modulus is
          E* = E / (2 (1 - poisson^2)).
      poisson:
        type: number
        exclusiveMinimum: -1
        exclusiveMaximum: 0.5
        default: 0.3
        description: "hertz: Poisson's ratio of the disks (sets the Mindlin stiffness too)."
      e_n:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.5
        description: Normal restitution of the mean pair (the paper uses 0.5).
      mu:
        type: number
        minimum: 0
        maximum: 10
        default: 0.5
        description: >
          Coulomb friction coefficient (the paper does not give it); at most 10, which already
          behaves as no sliding at all (measured grains have 0.1-1).
      dt_per_tc:
        type: number
        exclusiveMinimum: 0
        maximum: 0.1
        default: 0.02
        description: >
          Time step as a fraction of the binary contact time t_c (hertz: the elastic contact
          time of the mean pair at the study's largest impact speed).
      damping_correction:
        enum: [discrete, none]
        default: discrete
        description: >
          hooke: discrete: gamma_n chosen so that LAMMPS's velocity-Verlet restitution,
          averaged over contact phases, equals e_n at the chosen dt;
          none: the continuous-time formula. hertz: not used (LAMMPS sets the damping for e_n).
      skin:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.2
        description: Neighbour-list skin [d_m].

  prepare:
    type: object
    additionalProperties: false
    default: {}
    properties:
      compression_speed:
        type: number
        exclusiveMinimum: 0
        default: 1.0
        description: Top-wall speed during the slow compression [d_m/tau].
      relax_time:
        type: number
        minimum: 0
        default: 5.0
        description: Quench after compression with both walls at rest [tau].
      quench_drag:
        type: number
        minimum: 0
        default: 10.0
        description: >
          Viscous drag coefficient during the quench [m_d/tau] (fix viscous); the flow
          disks are then set to rest, so the shear starts from a packing at rest.

  output:
    type: object
    additionalProperties: false
    default: {}
    properties:
      frames:
        type: integer
        minimum: 2
        default: 100
        description: Frames dumped per shear or ramp run.
      min_sample_tc:
        type: number
        minimum: 0
        default: 5.0
        description: Smallest dump interval in contact times (closer samples are not independent).
      checkpoints:
        type: integer
        minimum: 0
        default: 4
        description: Restart checkpoints written per run (0 = none).

  steady:
    type: object
    additionalProperties: false
    default: {}
    description: Long shearing at fixed nu (paper Fig. 2).
    properties:
      geometry:
        enum: [walls, lees_edwards]
        description: >
          The geometry of the steady runs (default: the study's geometry). Runs in a geometry
          other than the study's have it in their directory (<protocol>-<geometry>).
      nu:
        type: array
        items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.92}
        default: [0.76, 0.80, 0.83, 0.86]
      v_wall:
        type: number
        exclusiveMinimum: 0
        default: 1.0
        description: Top-wall speed [d_m/tau].
      strain:
        type: number
        exclusiveMinimum: 0
        default: 4.0
        description: Shear strain per run (v t / H).
      max_time:
        type: number
        exclusiveMinimum: 0
        default: 100.0
        description: Cap on the simulated time per run [tau].
      min_time:
        type: number
        minimum: 0
        default: 0.0
        description: Floor on the simulated time per run [tau] (<= max_time).
      power:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        description: >
          Power target: the run is sheared in chunks of `strain`, each continuing from the
          last, until the stationarity test on everything run so far would find a relative
          drift of this size in U and T_g with 80 % probability (detectable_drift <= power),
          or until the next chunk would pass max_strain. Not set: one run of `strain`.
      max_strain:
        type: number
        exclusiveMinimum: 0
        description: Cap on the strain of a run with a power target (needed with power).

  sweeps:
    type: array
    default: []
    description: Shear-speed sweeps at fixed nu (paper Figs. 3, 4).
    items:
      type: object
      additionalProperties: false
      required: [nu, v_wall]
      properties:
        nu: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.92}
        v_wall:
          type: array
          minItems: 2
          items: {type: number, exclusiveMinimum: 0}
          description: Top-wall speeds [d_m/tau].
        strain:
          type: number
          exclusiveMinimum: 0
          default: 2.0
        max_time:
          type: number
          exclusiveMinimum: 0
          default: 50.0
          description: Cap on the simulated time per run [tau]; slow runs cover less strain.
        min_time:
          type: number
          minimum: 0
          default: 0.0
          description: >
            Floor on the simulated time per run [tau] (<= max_time), so fast runs span
            enough windows; they then cover more strain than requested.
        power:
          type: number
          exclusiveMinimum: 0
          maximum: 1
          description: >
            Power target: the run is sheared in chunks of `strain`, each continuing from the
            last, until the stationarity test on everything run so far would find a relative
            drift of this size in U and T_g with 80 % probability (detectable_drift <= power),
            or until the next chunk would pass max_strain. Not set: one run of `strain`.
        max_strain:
          type: number
          exclusiveMinimum: 0
          description: Cap on the strain of a run with a power target (needed with power).
        seeds:
          type: array
          items: {type: integer, minimum: 0, maximum: 900000000}
          minItems: 1
          description: >
            Seeds of this sweep (default: the study's seeds), e.g. more seeds for the
            sweeps than for the steady runs.
        geometry:
          enum: [walls, lees_edwards]
          description: >
            The geometry of this sweep's runs (default: the study's geometry). Runs in a geometry
            other than the study's have it in their directory (<protocol>-<geometry>).
        start:
          enum: [rest, ladder]
          default: rest
          description: >
            rest: every speed starts from the packing at rest. ladder: the fastest
            speed starts from rest and each slower speed continues from the final
            state of the next faster one (same nu and seed), as a rheometer steps
            its speed down; the runs then form a chain.

  ramp:
    type: object
    additionalProperties: false
    default: {}
    description: Shear while compressing slowly from nu_start to nu_end (paper Fig. 1).
    properties:
      geometry:
        enum: [walls, lees_edwards]
        description: >
          The geometry of the ramp (default: the study's geometry). Runs in a geometry
          other than the study's have it in their directory (<protocol>-<geometry>).
      enabled: {type: boolean, default: true}
      nu_start: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.92, default: 0.65}
      nu_end: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.92, default: 0.88}
      v_wall:
        # a number or a list of numbers (each keyword applies to its own type, so that an
        # error names what is wrong rather than "valid under none of the schemas")
        type: [number, array]
        exclusiveMinimum: 0
        items: {type: number, exclusiveMinimum: 0}
        minItems: 1
        uniqueItems: true
        default: 1.0
        description: >
          Shear speed of the ramp [d_m/tau], or a list of them: one ramp per speed and seed,
          for the crossover at several rates, a slower ramp lasting longer in proportion
          (ramp.time is the first speed's: every ramp shears the same strain while nu rises).
          The profiles (Fig. 1) and the figures take the first speed.
      time:
        type: number
        exclusiveMinimum: 0
        default: 100.0
        description: Duration of the ramp [tau].
      nu_bins:
        type: array
        items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.92}
        minItems: 1
        default: [0.70, 0.75, 0.80, 0.85]
        description: Volume fractions at which profiles are drawn (each +/- nu_halfwidth).
      nu_halfwidth: {type: number, exclusiveMinimum: 0, default: 0.01}

  response:
    type: object
    additionalProperties: false
    default: {}
    description: >
      The Einstein-relation temperature T_ER = D_y / mu_y (Lees-Edwards geometry only): each
      chosen run is continued at its own speed with a colour field along the gradient
      direction y (odd ids pulled by +f, even ids by -f, net force zero) and a heavy tracer
      species, once per force amplitude; the mobility of the two colours and the spread of
      the disks give mu_y and D_y.
    properties:
      enabled: {type: boolean, default: false}
      source:
        enum: [steady, sweep]
        default: sweep
        description: Which runs are continued with the colour field (every run of that protocol).
      force:
        type: array
        minItems: 2
        items: {type: number, minimum: 0, maximum: 0.5}
        default: [0.02, 0.04]
        description: >
          Force amplitudes f / (P d_m), P the pressure measured in the continued run, at
          least two of them positive. The smallest resolved one gives the reported T_ER;
          the others check linear response (their mobilities must agree with its within
          errors). An amplitude 0 adds a field-free continuation: the unperturbed D_y,
          which then replaces the zero-field extrapolation of D.
      strain:
        type: number
        exclusiveMinimum: 0
        default: 30.0
        description: >
          Strain per response run: D_y grows with the shear rate (D_y ~ 0.1-0.3 gamma_dot
          d_m^2), so the strain for a given number of independent origins of max_lag_strain
          is fixed whatever the rate, and the run's time grows as 1/gamma_dot.
      max_time:
        type: number
        exclusiveMinimum: 0
        default: 1000.0
        description: Cap on the simulated time per response run [tau].
      frames:
        type: integer
        minimum: 20
        maximum: 100000
        default: 400
        description: Frames per response run (the displacements need dense sampling).
      max_lag_strain:
        type: number
        exclusiveMinimum: 0
        default: 2.0
        description: >
          Longest lag of the displacement statistics, in strain; time origins are this far
          apart, so the analysed span holds (analysed strain) / max_lag_strain independent
          origins.
      fit_from_strain:
        type: number
        exclusiveMinimum: 0
        default: 1.0
        description: >
          D_y and mu_y are the slopes of the mean-square displacement and of the response
          over the lags from this strain to max_lag_strain (the long-time part: in a
          sheared dense packing the displacement is ballistic, then caged or
          superdiffusive, below a strain of order 1); the MSD's log-log slope over that
          range is reported beside them (1 where the motion is diffusive).
      stress_every_tc:
        type: number
        exclusiveMinimum: 0
        maximum: 100
        default: 1.0
        description: >
          Interval between the rows of the stress series every response run writes
          (stress.txt.gz: the mean system stress over each interval, sampled 10 times per
          row), in binary contact times t_c. The Green-Kubo temperature
          integrates its autocorrelation (analysis.stats.green_kubo); a mean over the interval
          leaves that integral unchanged, so the interval only needs to be short compared
          with the decay of the correlation (a few t_c to a few inverse shear rates).
      heavy_fraction:
        type: number
        minimum: 0
        maximum: 0.5
        default: 0.1
        description: Fraction of the flow disks made heavy (the second thermometer).
      heavy_mass_ratio:
        type: number
        minimum: 1
        maximum: 100
        default: 4.0
        description: Mass of a heavy disk over that of a disk of its size (same size).

  analysis:
    type: object
    additionalProperties: false
    default: {}
    properties:
      cell_width:
        type: number
        exclusiveMinimum: 0
        default: 2.0
        description: Width of the y-strips [d_m].
      x_bins:
        type: integer
        minimum: 1
        default: 1
        description: Number of x-bins per strip.
      window_frames:
        type: integer
        minimum: 1
        default: 10
        description: Frames per time window (N_t).
      transient_fraction:
        type: number
        minimum: 0
        exclusiveMaximum: 1
        default: 0.25
        description: Leading fraction of each steady/sweep run discarded as transient.
      beta:
        type: number
        minimum: 0
        default: 0.5
        description: >
          Rotational weight in T_k; 1/2 makes (beta/4) m d^2 omega^2 the rotational
          energy of a uniform disk (the paper prints 1/4).
      du2:
        enum: [comoving, lab, system]
        default: comoving
        description: >
          Definition of the energy fluctuation dU^2 (and its matching U):
          comoving: per-particle variance with the kinetic energy taken about the
          cell-window mean flow, as in T_k; lab: per-particle variance in the lab
          frame (mean flow included); system: variance over frames of the total
          energy of the flow disks, divided by their number.
      steady_only:
        type: boolean
        default: true
        description: Fit only the sweep points that pass the stationarity test.
      steady_sigma:
        type: number
        exclusiveMinimum: 0
        default: 3.0
        description: >
          Stationarity test at the false-positive rate of a two-sided Gaussian test at
          steady_sigma standard errors (0.27 % at 3): a run is steady when the drift of
          each of U, T_g, E_e and T_k across its analysed windows is not significant
          or, if significant, at most steady_tolerance (relative).
      steady_tolerance:
        type: number
        minimum: 0
        default: 0.1
        description: >
          Relative drift over the analysed span accepted as steady even when it is
          significant (long precise runs); 0 gives the pure significance test.
      steady_max_correlation:
        type: number
        minimum: 0
        maximum: 0.99
        default: 0.5
        description: >
          Largest lag-1 correlation of successive windows for which the drift test keeps
          its false-positive rate (the critical value is computed for AR(1) windows with
          this correlation, Gaussian or skewed); above it the test is not calibrated.
      steady_power:
        type: number
        minimum: 0.5
        exclusiveMaximum: 1
        default: 0.8
        description: >
          Probability with which the reported detectable drift (drift_Q_detectable,
          detectable_drift) is found by the drift test.
      tm_form:
        enum: [sqrt_ratio, printed]
        default: sqrt_ratio
        description: >
          sqrt_ratio: T_m = sqrt(dU^2 / c_v) (solves dU/dT = dU^2/T^2);
          printed: T_m = sqrt(dU^2) / c_v as printed in the paper.
      fit_min_U:
        type: number
        minimum: 0
        default: 0.0
        description: Smallest U (per particle, scaled) included in the power-law fit.
      slow_fraction:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.5
        description: Fraction of the slowest speeds used for the ln(v) fits.
