# Second experiment (paper section 4, Table 9, Table 10, Fig. 12): one actuated joint set
# (torso, hip, knee or ankle, selected by a gene); all other joints compliant.
name: exp2_single_actuator
description: "Single-actuator biped (section 4): 100 seeds x 100 generations x 100 genomes, 6 s"
body: biped_single_actuator
duration_s: 6.0
total_mass_kg: 20.0
physics:
  timestep_s: 0.01
  gravity_m_s2: 9.8
  friction: 1.0
  contact_stiffness_n_m: 5000.0
  contact_damping_n_s_m: 3000.0
  oscillator_torque_limit_nm: 100.0
termination:
  fall_height_ratio: 0.1  # "drops 90% below the initial height" (docs/replication/sensitivity.md)
  crawl_contact: true  # ... and no crawling: a trunk link touching the ground ends the episode
  stuck_distance_m: 0.005
  stuck_window_s: 1.0
ga:
  seeds: 100
  generations: 100
  population: 100
  crossover_rate: 0.1
  mutation_rate: 0.1
