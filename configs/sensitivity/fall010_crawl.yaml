# Sensitivity study (issue: joint physics, section 3): exp2 at reduced scale, one model choice
# changed against fall010_crawl. See docs/replication/sensitivity.md.
name: sens_fall010_crawl
description: "fall rule 10 % plus crawling: a trunk link touching the ground ends the episode"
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
  oscillator_position_gain: 0.3
termination:
  fall_height_ratio: 0.1
  crawl_contact: true
  stuck_distance_m: 0.005
  stuck_window_s: 1.0
ga:
  seeds: 8
  generations: 15
  population: 30
  crossover_rate: 0.1
  mutation_rate: 0.1
