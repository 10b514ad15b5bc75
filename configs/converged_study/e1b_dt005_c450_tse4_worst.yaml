# Converged-physics study (issue 22, docs/model.md "Converged physics"): candidate e1b_dt005_c450_tse4_worst.
# exp1b active in MuJoCo: dt 0.005 s, ground 5000 N/m / 450.0 N s/m, fitness worst_case, 4 conditions. The study size is its ga block.
name: study_e1b_dt005_c450_tse4_worst
description: "converged study candidate e1b_dt005_c450_tse4_worst: exp1b active, MuJoCo dt 0.005, ground C 450.0, fitness worst_case, 4 conditions"
body: biped_active
duration_s: 10.0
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
  generations: 12
  population: 30
  crossover_rate: 0.1
  mutation_rate: 0.1
  fitness: worst_case
perturbations:
  conditions: 4
  timestep_scale: [0.5, 1.0]
  engine: [same, other]
