# Section 5 / Fig. 13(a): the hand-designed one-motor biped PPDW. One actuated torso roll joint,
# compliant hip pitch joints, rigid legs with feet. Its few free parameters are the genes
# (torso height and mass share, leg length and pitch, foot size, hip elasticity/viscosity,
# torso amplitude, cycle). The paper tuned these by hand; we search them at a small GA scale.
name: ppdw_biped
description: "One-motor biped PPDW (Fig. 13a): 10 seeds x 50 generations x 50 genomes, 10 s"
body: ppdw_biped
duration_s: 10.0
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
  seeds: 10
  generations: 50
  population: 50
  crossover_rate: 0.1
  mutation_rate: 0.1
