# Torso-pinned exp2 (issue 24, run 2): configs/replicate_exp2_converged.yaml with the joint-type
# selector fixed to the torso (ga.actuated_type), so every genome is a torso-actuated walker and the
# search is only over bodies and compliant joints. It separates "no torso gait exists in this model"
# from "the search misses it" (the paper: 29 of 100 exp2 seeds ended torso-actuated, its best 3.42 m
# in 6 s). Everything else as exp2_converged, the stuck rule over the whole episode included: the
# first pinned run read it per 1 s window, as exp2_converged_1s_window did (this file at code
# 3244fca, stuck_window_s 1.0; its report: docs/replication/exp2_torso_pinned_1s_window/).
# Scale: 10 seeds x 100 generations x 100 genomes = 100,000 genomes, 3 episodes each (about
# a third of the exp2 run's wall time: ~4 h on 2 cores). Resumable (make replicate-exp2_torso_pinned).
name: replicate_exp2_torso_pinned
description: "exp2 with the actuated joint pinned to the torso, converged physics: 10 seeds x 100 generations x 100 genomes, 6 s"
body: biped_single_actuator
duration_s: 6.0
total_mass_kg: 20.0
physics:
  mode: converged                # per-family numbers, each with its source (docs/model.md, Converged physics)
  engine: mujoco                 # the default for compliant joints: its dampers deliver c v exactly (docs/model.md)
  timestep_s: 0.005              # study: with the integrator axes 6 of 6 keep 70-143 % at dt/2; dt 0.01 alone: 2 of 6 (issue 22)
  gravity_m_s2: 9.8              # paper section 2.1
  friction: 1.0                  # paper section 2.1
  contact_stiffness_n_m: 5000.0  # paper section 2.1 (its 20 kg ground): a flat box settles m g / (2 K) = 2.0 cm
  contact_damping_n_s_m: 450.0   # 0.71 of critical 2 sqrt(K m) = 632 N s/m for 20 kg (the kit's 0.7); the paper's 3000 is 4.7x
  oscillator_torque_limit_nm: 100.0  # as configs/replicate_exp2.yaml (docs/model.md)
  pybullet_contact: every_link   # the other-engine condition: every link gets the ground contact above, as in
  # MuJoCo (pybullet's default gave only the root link it: docs/model.md). The study above ran before this
  # was found (root_link); re-measured on its 6 best walkers: 3 of 6 keep 70-143 % with every_link, 4 of 6 with root_link.
termination:
  fall_height_ratio: 0.1  # "drops 90% below the initial height" (docs/replication/sensitivity.md)
  crawl_contact: true  # ... and no crawling: a trunk link touching the ground ends the episode
  stuck_distance_m: 0.005  # paper section 2.2 (ii)(2): "If the position of the foot does not move more than 0.005 [m]"
  stuck_window_s: 6.0    # it names no window: one window, the whole episode (as exp2_converged)
ga:
  seeds: 10         # issue 24: at least 10 seeds x 100 x 100
  actuated_type: torso  # the selector pinned (docs/running.md, ga.actuated_type)
  generations: 100
  population: 100
  crossover_rate: 0.1
  mutation_rate: 0.1
  fitness: worst_case  # study: worst case 4 of 6 converged, the mean 2 of 6 (docs/model.md)
perturbations:  # robust fitness that sees the integrator only (no floor, build or servo ranges)
  conditions: 2                # 3 episodes per genome
  timestep_scale: [0.5, 1.0]   # each condition at a step between dt/2 and dt (drawn per generation)
  engine: [same, other]        # condition 0 in MuJoCo, condition 1 in pybullet (without it: 0 of 6 transfer)
