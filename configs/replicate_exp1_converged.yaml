# The first experiment (paper sections 3.1-3.3, Tables 4-8, Figs. 4-7) with the paper's 30 seeds in
# converged physics (issue 22 / issue 24): the 9-link, 8-DOF biped exactly as
# configs/replicate_exp1.yaml (each contralateral joint set an oscillator or compliant, chosen by
# evolution; 10 s episodes; same terminations, with the stuck rule read over the whole episode, and
# rates), with the physics chosen by the
# converged-physics study (docs/model.md, "Converged physics": the 20 kg families' table and the
# study's results) and robust fitness that sees the integrator.
#
# Scale: 30 seeds x 100 generations x 50 genomes = 150,000 genomes (issue 24; the paper: 30 x 200
# x 200 = 1,200,000), each 3 episodes (nominal + 2 conditions: 1 MuJoCo, 1 pybullet).
# Study (6 seeds x 12 generations x 30 genomes, these settings; docs/model.md): 4 of 6 best walkers
# keep 70-143 % at dt/2, 3 of 6 in pybullet, 2 of 6 converged (4 conditions instead of 2: 3, 2, 2).
# Wall time on 2 cores (local backend, 2 workers, the shared machine at load ~3-4): the study's
# measured 158 ms per genome (whole run) to 261 ms (its last quarter) give 6.6-10.9 h;
# full-length episodes every time (CPU, bench/bench_converged_cost.py: MuJoCo 68 ms at dt, 94 ms at
# dt x [0.5, 1] on average, pybullet 395 ms: 557 ms per genome, 3.6x the paper mode's 153 ms
# pybullet episode) on 2 free cores give 11.6 h. Resumable.
name: replicate_exp1_converged
description: "Replication of exp1 (free joint types) in converged physics: 30 seeds x 100 generations x 50 genomes, 10 s"
body: biped
duration_s: 10.0
total_mass_kg: 20.0
physics:
  mode: converged                # per-family numbers, each with its source (docs/model.md, Converged physics)
  engine: mujoco                 # the default for compliant joints: its dampers deliver c v exactly (docs/model.md)
  timestep_s: 0.005              # as exp2's converged config (the study: docs/model.md); the paper's 0.01 s came with ODE
  gravity_m_s2: 9.8              # paper section 2.1
  friction: 1.0                  # paper section 2.1
  contact_stiffness_n_m: 5000.0  # paper section 2.1 (its 20 kg ground): a flat box settles m g / (2 K) = 2.0 cm
  contact_damping_n_s_m: 450.0   # 0.71 of critical 2 sqrt(K m) = 632 N s/m for 20 kg (the kit's 0.7); the paper's 3000 is 4.7x
  oscillator_torque_limit_nm: 100.0  # as configs/replicate_exp1.yaml (docs/model.md)
  pybullet_contact: every_link   # the other-engine condition: every link gets the ground contact above, as in
  # MuJoCo (pybullet's default gave only the root link it: docs/model.md). The study above ran before this was found.
termination:
  fall_height_ratio: 0.1  # "drops 90% below the initial height" (docs/replication/sensitivity.md)
  crawl_contact: true  # ... and no crawling: a trunk link touching the ground ends the episode
  stuck_distance_m: 0.005  # paper section 2.2 (ii)(2): "If the position of the foot does not move more than 0.005 [m]"
  stuck_window_s: 10.0    # it names no window: one window, the whole episode (stuck only if no foot ever moves 5 mm).
  # The paper-mode configs read it per 1 s window; in exp2 that ended 16-18 % of the torso genomes' episodes and removed
  # the type from 21 of 30 seeds by generation ~10, while without the rule the torso share rose (docs/replication/README.md).
ga:
  seeds: 30         # issue 24: the paper's 30 seeds, 150,000 genomes (30 x 100 x 50)
  generations: 100
  population: 50
  crossover_rate: 0.1
  mutation_rate: 0.1
  fitness: worst_case  # study (exp2): worst case 4 of 6 converged, the mean 2 of 6 (docs/model.md)
perturbations:  # robust fitness that sees the integrator only (no floor, build or servo ranges)
  conditions: 2                # 3 episodes per genome
  timestep_scale: [0.5, 1.0]   # each condition at a step between dt/2 and dt (drawn per generation)
  engine: [same, other]        # condition 0 in MuJoCo, condition 1 in pybullet
