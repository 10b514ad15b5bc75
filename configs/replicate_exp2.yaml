# Affordable replication of the second experiment (paper section 4, Tables 9-10, Fig. 12):
# the single-actuator biped exactly as configs/exp2_single_actuator.yaml (same body, 6 s episodes,
# physics, terminations, crossover/mutation rates), only at a smaller GA scale.
#
# Scale: 30 seeds x 40 generations x 50 genomes = 60,000 episodes (the paper: 100 x 100 x 100 =
# 1,000,000), ~30 minutes with 2 local workers on 2 otherwise idle cores.
# Measured on this machine: a random exp2 genome falls within ~0.3 s of simulated time and costs
# ~0.026 s of CPU; an episode that lasts the full 6 s ~0.1 s. With 2 local workers a run goes at
# ~35-40 episodes/s on idle cores (a 16-seed trial: 32,000 episodes in 904 s); this config's
# 60,000 episodes took 1,961 s (32.7 min) through the ROS backend (`make replicate`, 2 sim nodes).
# Why this split: only ~0.7% of random genomes survive the 6 s (14 of 2,000 sampled) and every
# other one scores -1, so the GA has no gradient until a survivor appears; while all tie at -1 the
# kept half never changes and only the ~25 mutated copies per generation are new. With 50 genomes a
# seed expects its first survivor after ~5-10 generations, leaving ~30 generations to improve it
# (in the 16-seed run 14 seeds found a walker). Seeds are what Table 10 and Fig. 12 count, so they
# get the budget: 30 seeds (the paper's first experiment's number) give per-type counts a
# resolution of 1/30 (the paper's: 1/100). Generations were cut rather than population: a smaller
# population makes the search before the first survivor slower (fewer new genomes a generation).
name: replicate_exp2
description: "Replication of exp2 (single actuator): 30 seeds x 40 generations x 50 genomes, 6 s"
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
  seeds: 30
  generations: 40
  population: 50
  crossover_rate: 0.1
  mutation_rate: 0.1
