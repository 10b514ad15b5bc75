# Section 3.3's comparison walker for the exp1 replication: every joint set an oscillator (the
# "actively controlled walker", body biped_active), otherwise exactly configs/replicate_exp1.yaml
# (10 s episodes, same physics and terminations) at a smaller GA scale: 3 seeds x 20 generations
# x 40 genomes = 2,400 episodes. Its best walker is Figs. 6-7's "active" walker in the exp1 report
# (`report --active-db`). `make replicate-exp1` runs it after exp1 (resumable).
name: replicate_exp1b_active
description: "Replication of exp1's active-only walker (section 3.3): 3 seeds x 20 generations x 40 genomes, 10 s"
body: biped_active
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
  seeds: 3
  generations: 20
  population: 40
  crossover_rate: 0.1
  mutation_rate: 0.1
