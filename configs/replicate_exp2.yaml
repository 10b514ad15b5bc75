# Affordable replication of the second experiment (paper section 4, Tables 9-10, Fig. 12):
# the single-actuator biped exactly as configs/exp2_single_actuator.yaml (same body, 6 s episodes,
# physics, terminations, crossover/mutation rates), only at a smaller GA scale.
#
# Scale: 30 seeds x 40 generations x 50 genomes = 60,000 episodes (the paper: 100 x 100 x 100 =
# 1,000,000). Seeds are what Table 10 and Fig. 12 count, so they get the budget (a per-type count
# resolution of 1/30, the paper's 1/100); generations were cut rather than population, since a
# smaller population slows the search before the first survivor. Terminations as the sensitivity
# study chose (docs/replication/sensitivity.md): the COG dropping by 90 % or a trunk link on the
# ground. Measured with this model: ~14 episodes/s with 2 local workers (the 8-seed study runs),
# so ~70-80 min on 2 cores through the ROS graph (`make replicate-exp2`, resumable).
name: replicate_exp2
description: "Replication of exp2 (single actuator): 30 seeds x 40 generations x 50 genomes, 6 s"
body: biped_single_actuator
duration_s: 6.0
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
  seeds: 30
  generations: 40
  population: 50
  crossover_rate: 0.1
  mutation_rate: 0.1
