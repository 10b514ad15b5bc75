# Affordable replication of the first experiment (paper sections 3.1-3.3, Tables 4-8, Figs. 4-7):
# the 9-link, 8-DOF biped exactly as configs/exp1_biped.yaml (each contralateral joint set an
# oscillator or compliant, chosen by evolution; 10 s episodes; same physics and terminations),
# only at a smaller GA scale: 10 seeds x 50 generations x 60 genomes = 30,000 episodes (the paper:
# 30 x 200 x 200 = 1,200,000). Table 6 lists the paper's best 9 of 30 seeds, so 10 seeds give a
# Table 6 of the same length. `make replicate-exp1` runs it through the ROS graph (resumable).
name: replicate_exp1
description: "Replication of exp1 (free joint types): 10 seeds x 50 generations x 60 genomes, 10 s"
body: biped
duration_s: 10.0
total_mass_kg: 20.0
physics:
  mode: paper  # the paper's dt 0.01 s and 20 kg ground (section 2.1): comparable to the paper, not converged (docs/model.md)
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
  seeds: 10
  generations: 50
  population: 60
  crossover_rate: 0.1
  mutation_rate: 0.1
