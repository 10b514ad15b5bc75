# Affordable replication of the second experiment (paper section 4, Tables 9-10, Fig. 12):
# the single-actuator biped exactly as configs/exp2_single_actuator.yaml (same body, 6 s episodes,
# physics, terminations, crossover/mutation rates), only at a smaller GA scale.
#
# Scale: 16 seeds x 40 generations x 50 genomes = 32,000 episodes (the paper: 100 x 100 x 100 =
# 1,000,000), ~30-40 minutes with 2 local workers on 2 cores.
# Measured on this machine: a random exp2 genome falls within ~0.3 s of simulated time and costs
# ~0.026 s of CPU; an episode that lasts the full 6 s costs ~0.1 s. Populations of fallers ran at
# ~19 episodes/s with 2 workers, populations that walk at ~10-14 episodes/s: ~15 episodes/s on
# average, so 32,000 episodes take ~35 min (longer when other jobs share the cores).
# Why this split: only ~0.7% of random genomes survive the 6 s (14 of 2,000 sampled) and every
# other one scores -1, so the GA has no gradient until a survivor appears; while all tie at -1 the
# kept half never changes and only the ~25 mutated copies per generation are new. With 50 genomes a
# seed expects its first survivor after ~5-10 generations, leaving ~30 generations to improve it;
# 16 seeds give Table 10's per-type counts a resolution of 1/16 (the paper's: 1/100). Generations
# were cut rather than population: a smaller population makes the search before the first
# survivor even slower (fewer new genomes per generation).
name: replicate_exp2
description: "Replication of exp2 (single actuator): 16 seeds x 40 generations x 50 genomes, 6 s"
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
  seeds: 16
  generations: 40
  population: 50
  crossover_rate: 0.1
  mutation_rate: 0.1
