# Section 3.3: the first experiment again without compliance (the "actively controlled walker").
# Every joint set is an oscillator; compare with exp1_biped (Figs. 6 and 7).
name: exp1b_active_only
description: "Active-control walker (section 3.3): no compliant joints, otherwise as exp1_biped"
body: biped_active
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
