# The second experiment (paper section 4, Tables 9-10, Fig. 12) at the paper's per-seed budget in
# converged physics (issue 22 / issue 24): the single-actuator biped exactly as
# configs/replicate_exp2.yaml (same body, 6 s episodes, terminations, crossover/mutation rates; the stuck
# rule read over the whole episode, see termination below),
# with the physics chosen by the converged-physics study (docs/model.md, "Converged physics": the
# 20 kg families' table and the study's results) and robust fitness that sees the integrator.
#
# Scale: 30 seeds x 100 generations x 100 genomes = 300,000 genomes (the paper's per-seed budget,
# 30 % of its 100 seeds), each 3 episodes (nominal + 2 conditions: 1 MuJoCo, 1 pybullet).
# Study (two runs of 6 seeds x 16 generations x 30 genomes, these settings, seeds 0-11;
# docs/model.md): 12 of 12 best walkers keep 70-143 % at dt/2, 6 of 12 in pybullet, 6 of 12 converged.
# Wall time on 2 cores (local backend, 2 workers, the shared machine at load ~3-4): the study's
# measured 136 ms per genome (whole run) to 256 ms (its last quarter, as walkers complete more
# episodes) give 11-21 h; full-length episodes every time (CPU, bench/bench_converged_cost.py: MuJoCo
# 38 ms at dt, 53 ms at dt x [0.5, 1] on average (x 2 ln 2), pybullet 220 ms: 311 ms per genome, 3.7x
# the paper mode's 85 ms pybullet episode) on 2 free cores give 13 h. Resumable.
name: replicate_exp2_converged
description: "Replication of exp2 (single actuator) in converged physics: 30 seeds x 100 generations x 100 genomes, 6 s"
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
  stuck_distance_m: 0.005  # paper section 2.2 (ii)(2): "If the position of the foot does not move more than 0.005 [m]"
  stuck_window_s: 6.0    # it names no window: one window, the whole episode (stuck only if no foot ever moves 5 mm).
  # The paper-mode configs read it per 1 s window; in exp2 that ended 16-18 % of the torso genomes' episodes and removed
  # the type from 21 of 30 seeds by generation ~10, while without the rule the torso share rose (docs/replication/README.md).
ga:
  seeds: 30         # issue 24: 30 seeds x 100 x 100 (the paper: 100 x 100 x 100)
  generations: 100
  population: 100
  crossover_rate: 0.1
  mutation_rate: 0.1
  fitness: worst_case  # study (seeds 0-5): worst case 4 of 6 converged, the mean 2 of 6
perturbations:  # robust fitness that sees the integrator only (no floor, build or servo ranges)
  conditions: 2                # 3 episodes per genome
  timestep_scale: [0.5, 1.0]   # each condition at a step between dt/2 and dt (drawn per generation)
  engine: [same, other]        # condition 0 in MuJoCo, condition 1 in pybullet (study, seeds 0-5: without it 1 of 6 transfer, with it 4 of 6)
