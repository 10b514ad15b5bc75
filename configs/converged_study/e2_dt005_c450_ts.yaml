# Converged-physics study (issue 22, docs/model.md "Converged physics"): candidate e2_dt005_c450_ts.
# exp2 in MuJoCo: dt 0.005 s, ground 5000 N/m / 450.0 N s/m, fitness mean. Run as the pilot: seeds 4, generations 15, population 24.
name: study_e2_dt005_c450_ts
description: "converged study candidate e2_dt005_c450_ts: exp2, MuJoCo dt 0.005, ground C 450.0, fitness mean"
body: biped_single_actuator
duration_s: 6.0
total_mass_kg: 20.0
physics:
  mode: converged
  engine: mujoco
  timestep_s: 0.005
  gravity_m_s2: 9.8
  friction: 1.0
  contact_stiffness_n_m: 5000.0
  contact_damping_n_s_m: 450.0
  oscillator_torque_limit_nm: 100.0
termination:
  fall_height_ratio: 0.1
  crawl_contact: true
  stuck_distance_m: 0.005
  stuck_window_s: 1.0
ga:
  seeds: 6
  generations: 16
  population: 30
  crossover_rate: 0.1
  mutation_rate: 0.1
  fitness: mean
perturbations:
  conditions: 2
  timestep_scale: [0.5, 1.0]
