# Ablation of the stuck rule (issue 24: why torso genomes lose exp2's early generations):
# configs/replicate_exp2_converged.yaml exactly, seeds 0-9 and generations 0-14 only, with the stuck
# termination off. In exp2_converged 16-18 % of the torso genomes' episodes end "stuck" (the torso
# sways, no foot moves 5 mm in a 1 s window) against at most 1 % of the other types', and a stuck
# episode scores -1 like a fall. The rule is the paper's (section 2.2 (ii)(2): "If the position of
# the foot does not move more than 0.005 [m], the individual is terminated and acquires -1.0 [m]"),
# but the paper gives no window: the 1 s window was our reading (the paper-mode configs and the first
# exp2_converged run, kept as results/converged/exp2_converged_1s_window). This run takes the rule
# away to measure what it does; after it, the converged configs read the rule over the whole episode.
# Same seeds and GA, so generation 0 is the same population as those runs' seeds 0-9, and every
# difference after it is the rule's.
# Scale: 10 seeds x 15 generations x 100 genomes = 15,000 genomes, 3 episodes each (~40 min on 2
# cores). Resumable (make replicate-exp2_no_stuck).
name: replicate_exp2_no_stuck
description: "Ablation: exp2_converged without the stuck termination, seeds 0-9, generations 0-14, 6 s"
body: biped_single_actuator
duration_s: 6.0
total_mass_kg: 20.0
physics:
  mode: converged                # per-family numbers, each with its source (docs/model.md, Converged physics)
  engine: mujoco                 # the default for compliant joints: its dampers deliver c v exactly (docs/model.md)
  timestep_s: 0.005              # study: with the axes below 12 of 12 keep 70-143 % at dt/2; a finer step alone: 2 of 6 (issue 22)
  gravity_m_s2: 9.8              # paper section 2.1
  friction: 1.0                  # paper section 2.1
  contact_stiffness_n_m: 5000.0  # paper section 2.1 (its 20 kg ground): a flat box settles m g / (2 K) = 2.0 cm
  contact_damping_n_s_m: 450.0   # 0.71 of critical 2 sqrt(K m) = 632 N s/m for 20 kg (the kit's 0.7); the paper's 3000 is 4.7x (study: 1 of 6 at dt/2)
  oscillator_torque_limit_nm: 100.0  # as configs/replicate_exp2.yaml (docs/model.md)
  pybullet_contact: every_link   # the other-engine condition: every link gets the ground contact above, as in
  # MuJoCo (pybullet's default gave only the root link it: docs/model.md). The study above ran before this
  # was found (root_link); re-measured on its 6 best walkers: 3 of 6 keep 70-143 % with every_link, 4 of 6 with root_link.
termination:
  fall_height_ratio: 0.1  # "drops 90% below the initial height" (docs/replication/sensitivity.md)
  crawl_contact: true  # ... and no crawling: a trunk link touching the ground ends the episode
  stuck_distance_m: 0.0   # the ablation (exp2_converged: 0.005); 0 leaves only a walker that does not move at all "stuck"
  stuck_window_s: 1.0
ga:
  seeds: 10         # seeds 0-9 of exp2_converged
  generations: 15   # its early generations, where the torso type is lost (gone from 21 of 30 seeds by ~10)
  population: 100
  crossover_rate: 0.1
  mutation_rate: 0.1
  fitness: worst_case  # study (seeds 0-5): worst case 4 of 6 converged, the mean 2 of 6
perturbations:  # robust fitness that sees the integrator only (no floor, build or servo ranges)
  conditions: 2                # 3 episodes per genome
  timestep_scale: [0.5, 1.0]   # each condition at a step between dt/2 and dt (drawn per generation)
  engine: [same, other]        # condition 0 in MuJoCo, condition 1 in pybullet (study, seeds 0-5: without it 1 of 6 transfer, with it 4 of 6)
