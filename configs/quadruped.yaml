# Section 5.1: the evolutionary design of quadrupeds "as the one of biped robots".
# Joint sets torso, shoulder, hip, elbow, knee; the paper gives no GA sizes, so exp1 sizes.
name: quadruped
description: "Quadruped family (section 5.1): front/rear torso, 4 two-link legs; scale of exp1"
body: quadruped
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
