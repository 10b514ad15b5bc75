# The paper's stuck rule read over the whole episode (issue 24: why torso genomes lose exp2's early
# generations): configs/replicate_exp2_converged.yaml exactly, seeds 0-9 and generations 0-14 only,
# with one stuck window as long as the episode. Section 2.2 (ii)(2): "If the position of the foot
# does not move more than 0.005 [m], the individual is terminated and acquires -1.0 [m] as its
# fitness ... (preventing still movement)"; it names no window. exp2_converged reads it per 1 s
# window (a walker whose feet stand still for any whole second is stuck); here a walker is stuck only
# if no foot ever moves 5 mm from where it started. Paired with exp2_converged's seeds 0-9 (the same
# generation 0) and configs/replicate_exp2_no_stuck.yaml (no stuck rule).
# Scale: 10 seeds x 15 generations x 100 genomes = 15,000 genomes, 3 episodes each (~30 min on 2
# cores). Resumable (make replicate-exp2_stuck_episode).
name: replicate_exp2_stuck_episode
description: "Ablation: exp2_converged with the stuck rule over the whole episode, seeds 0-9, generations 0-14, 6 s"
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
  stuck_distance_m: 0.005
  stuck_window_s: 6.0   # the ablation: one window, the whole episode (exp2_converged: 1 s windows)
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
