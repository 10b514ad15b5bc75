# Affordable replication of the second experiment (paper section 4, Tables 9-10, Fig. 12):
# the single-actuator biped exactly as configs/exp2_single_actuator.yaml (same body, 6 s episodes,
# physics, terminations, crossover/mutation rates), only at a smaller GA scale.
#
# Scale: 12 seeds x 50 generations x 50 genomes = 30,000 episodes (the paper: 100 x 100 x 100 =
# 1,000,000). Measured on this machine (2 cores, 2 local workers): a random exp2 genome falls
# within ~0.3 s of simulated time and costs ~0.018 s of CPU, so a population of fallers runs at
# ~19 episodes/s; an episode that lasts the full 6 s costs ~0.1-0.15 s, so a seed whose population
# walks runs at ~12 episodes/s. Half of each kind gives 15,000/12 + 15,000/19 s = ~34 min.
# Why this split: only ~0.2% of random genomes survive 6 s (7 of 4,000 sampled) and every other one
# scores -1, so the GA has no gradient until a survivor appears; while all tie at -1 the kept half
# never changes and only the ~25 mutated copies per generation are new. A seed therefore needs
# ~1,000+ new genomes (~2,000 episodes) to expect its first survivor: 12 seeds x 2,500 episodes
# leave ~90% of seeds with a walker and ~30 generations to improve it. A first attempt with 20
# seeds x 40 x 40 found no survivor in its first two seeds (3,000 episodes) and was stopped.
# Table 10's per-type counts then have a resolution of 1/12 (the paper's: 1/100).
name: replicate_exp2
description: "Replication of exp2 (single actuator): 12 seeds x 50 generations x 50 genomes, 6 s"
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
  fall_height_ratio: 0.9
  stuck_distance_m: 0.005
  stuck_window_s: 1.0
ga:
  seeds: 12
  generations: 50
  population: 50
  crossover_rate: 0.1
  mutation_rate: 0.1
