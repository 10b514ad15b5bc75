# First experiment (paper sections 3.1-3.2, Tables 1, 4, 5; Fig. 4): the 9-link, 8-DOF biped;
# each contralateral joint set is an oscillator or compliant, chosen by evolution.
name: exp1_biped
description: "Biped, free joint types (section 3.1): 30 seeds x 200 generations x 200 genomes, 10 s"
body: biped
duration_s: 10.0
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
  seeds: 30
  generations: 200
  population: 200
  crossover_rate: 0.1
  mutation_rate: 0.1
