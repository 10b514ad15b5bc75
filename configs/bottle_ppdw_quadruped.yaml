# Issue 11 / paper section 5.2, Fig. 13(b): the real quadruped PPDW of the bottle kit (~0.3 kg):
# a front bottle (servo case and board) and a rear bottle (battery pack inside) end to end, joined
# by the servo (the actuated torso roll joint), four rigid legs cut from bottles glued on their
# sides at the outer ends on compliant shoulders and hips (one spring and damper), cardboard soles.
# The same parts as configs/bottle_ppdw.yaml; weigh and measure yours (docs/build.md), re-evolve.
# Genes (genome.py): leg length and pitch, sole size, hip spring and damping, battery position
# behind the servo axis, servo amplitude (at most actuator.amplitude_max_rad) and cycle.
name: bottle_ppdw_quadruped
description: "Bottle-kit quadruped PPDW (Fig. 13b) with an MG996R torso servo: 6 seeds x 30 generations x 40 genomes, 10 s"
body: bottle_ppdw_quadruped
duration_s: 10.0
physics:                         # the kit's converged physics, as configs/bottle_ppdw.yaml (docs/model.md)
  mode: converged
  engine: mujoco
  timestep_s: 0.002
  gravity_m_s2: 9.8
  friction: 0.6                  # cardboard sole on a wooden floor (assumed; measure: tan of the slip angle)
  contact_stiffness_n_m: 5000.0  # kit scale: the ~0.3 kg kit sinks ~0.5 mm into a cardboard sole on wood
  contact_damping_n_s_m: 50.0    # ~0.6 of critical damping 2 sqrt(K m) = 77 N s/m for the ~0.3 kg kit
  pybullet_contact: every_link   # pybullet (engine: pybullet / the other-engine check) gives every link, not only
  # the root, the friction and ground spring-damper above, as MuJoCo has them. Measured 2026-12-18
  # (issue 22, docs/model.md): 3 random walkers of this body keep 121 / 113 / 62 % of their MuJoCo
  # distance in pybullet at dt, varying 2-16 % over dt..dt/4 (root_link: 96 / 63 / 0.4 %).
  # oscillator_torque_limit_nm / oscillator_speed_limit_rad_s: from the actuator below (stall, no-load)
actuator:
  model: "TowerPro MG996R"
  supply_v: 4.8                  # 4 x AA NiMH
  stall_torque_nm: 0.922         # datasheet: 9.4 kgf cm at 4.8 V (11 kgf cm at 6 V)
  no_load_speed_rad_s: 6.16      # datasheet: 0.17 s / 60 deg at 4.8 V (0.14 s at 6 V)
  travel_rad: 0.785              # +-45 deg between the bridge's 1000 and 2000 us at the nominal us_per_rad
  amplitude_max_rad: 0.70        # the amplitude gene's bound: 40 deg, 54 us inside each end of the travel
  response_time_s: 0.03          # position-loop time constant: assumed (not on datasheets; measure: docs/build.md)
  deadband_rad: 0.0079           # datasheet: dead band 5 us, at 636.6 us/rad
  pulse_period_s: 0.02           # the RC frame: 50 Hz (Maestro default period 20 ms)
  center_us: 1500.0              # nominal; calibrate (docs/servo.md)
  us_per_rad: 636.6              # nominal: 1000 us per 90 deg; calibrate
  mass_kg: 0.055                 # datasheet: 55 g
  source: "TowerPro MG996R datasheet (4.8 V column); response time assumed"
kit:
  bottle_diameter_m: 0.065       # a 500 ml PET water bottle: 65 mm ...
  bottle_length_m: 0.205         # ... by 205 mm, cap on
  bottle_mass_kg: 0.018          # 18 g empty with cap (lightweight bottles weigh 10-20 g: weigh yours)
  board_mass_kg: 0.005           # Pololu Micro Maestro 6: 3.0 g, plus 2 g of header and servo lead
  battery_mass_kg: 0.114         # 4 x AA NiMH at 26 g plus a 10 g 2x2 holder
  battery_length_m: 0.058        # 2x2 AA holder: 58 x 31 x 31 mm, slid into the torso bottle
  battery_width_m: 0.031
  glue_per_joint_kg: 0.002       # about half a 7 x 100 mm hot-glue stick (4.5 g) per glued joint
  foot_thickness_m: 0.003        # corrugated cardboard sole ...
  foot_areal_density_kg_m2: 0.55 # ... 550 g/m^2 (B flute)
  source: "typical 500 ml PET bottle, Pololu Micro Maestro product page, AA NiMH cells; weigh your own"
termination:
  fall_height_ratio: 0.1
  crawl_contact: true            # a trunk link (either body, the battery) on the ground ends the episode
  stuck_distance_m: 0.002        # the kit's scale: 2 mm of foot movement per window
  stuck_window_s: 1.0
ga:
  seeds: 6
  generations: 30
  population: 40
  crossover_rate: 0.1
  mutation_rate: 0.1
  fitness: mean  # robust fitness (issue 11): the mean over the nominal world and the perturbed ones
perturbations:  # the real floor, build and servo (docs/running.md); redrawn every generation
  conditions: 2
  timestep_scale: [0.5, 1.0]  # each at a step between dt/2 and dt: no gait of one time step only
  # (no engine: other here: chosen while pybullet lacked the kit's link contacts, before pybullet_contact above)
  friction_scale: [0.7, 1.3]  # smooth floor to rubber on carpet, of the modelled 1.0
  contact_stiffness_scale: [0.5, 2.0]  # soft to hard floor
  contact_damping_scale: [0.5, 2.0]
  slope_deg: [-2.0, 2.0]  # an uneven room floor
  mass_scale: [0.9, 1.1]  # the build weighs +-10 % of the model (kitchen scale, glue)
  torque_scale: 0.8  # the servo delivers 20 % less torque than its datasheet (a tired battery)
  latency_s: [0.02, 0.04]  # RC pulse period + Maestro/USB link: 2-4 steps
  push_impulse_n_s: [0.0, 0.03]  # a small push: up to 0.1 m/s on the ~0.3 kg walker
  push_time_s: [1.0, 5.0]
  push_yaw_deg: [-180.0, 180.0]
