"""One evaluation of a walker (sections 2.2 and 2.6): terminations, distance and energy.

Per step (dt = physics.timestep_s, time t = k dt):
1. read joint angles q and velocities dq;
2. compliant joints get their spring-damper F = -k q - c dq from joint_model.CompliantJoints (an
   explicit spring torque where the step resolves it, an implicit stiff form where it does not, and
   the damper as a brake solved with every other force; effective inertias from the mass matrix);
   oscillators get angle control toward Gait.targets_rad(t + dt) through pybullet's constraint
   motor, limited to physics.oscillator_torque_limit_nm; with an ``actuator:`` block (an RC servo)
   they are servo_model.ServoJoints instead: the target of the last pulse, the position loop and
   the motor's torque-speed line (stall torque = that torque limit, no-load speed =
   physics.oscillator_speed_limit_rad_s) as a velocity motor;
3. step; read the motor torque tau actually applied and the new velocities.

Energy (over the N actuated joints only; compliant joints are passive):
- mechanical_energy_j = sum_i integral |tau_i dq_i| dt over the episode;
- energy_paper_j (equation 2, as printed): (sum_i integral_0^T |2 pi tau_i dq_i| dt) * T, with T the
  walking cycle (the shared oscillator cycle); the integral over one cycle is the episode integral
  divided by the number of cycles in the episode, n = sim_time_s / T;
- efficiency_paper_j_per_m (equation 3): energy_paper_j / Dis, Dis = distance per cycle = distance_m / n;
- energy_paper_25nm_j / efficiency_paper_25nm_j_per_m: equations 2 and 3 with the measured joint
  speeds and tau = energy.paper_average_torque_nm (25 N m: "calculated with average torque 25 Nm",
  Table 6), i.e. 2 pi tau (sum_i integral |dq_i| dt per cycle) T, and that divided by Dis;
- cost_of_transport = mechanical_energy_j / (m g distance_m).
Ratios with distance <= 0 (or without oscillators) are null.

Disturbances of a perturbed condition (perturbation.Condition): ``latency_steps`` n delays the
oscillator targets, step k commands Gait time (k - n) dt, and for k <= n the servo holds the target
of t = 0 at zero target velocity; ``push`` (step k, impulse J N s) applies the force J / dt at the
root link's centre of mass during step k. On a slope (physics.slope_rad != 0) the fall test uses the
COG height above the inclined ground, n . c with n = (-sin s, 0, cos s).

Terminations (fitness -1.0): "fell" when the COG height drops below fall_height_ratio times its
initial height; "crawled" (only with termination.crawl_contact) when a trunk link (torso, hip,
pelvis: WalkerSpec.trunk_links, not part of a leg) touches the ground; "stuck" when, within a
window of stuck_window_s (consecutive windows from t = 0), no foot moves farther than stuck_distance_m from where it was at the window's start; "unstable"
when any state becomes non-finite. Otherwise fitness = distance_m = forward (x) displacement of the
COG over duration_s.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pybullet as pb

from ppdw_sim.body import WalkerSpec
from ppdw_sim.config import ExperimentConfig
from ppdw_sim.control import Compliance, Oscillator
from ppdw_sim.joint_model import CompliantJoints
from ppdw_sim.outcome import EpisodeResult, episode_result
from ppdw_sim.physics import World, apply_compliant
from ppdw_sim.servo_model import ServoJoints, ServoLimits

FrameCallback = Callable[[float, "World", np.ndarray, np.ndarray, np.ndarray], None]
"""on_frame(t_s, world, q rad, dq rad/s, effort N m): effort is the torque each joint's controller
applied during the last step (motor torque, plus the explicit spring torque of compliant joints)."""


class Episode:
    """A walker in a fresh world for one configured episode."""

    def __init__(
        self,
        spec: WalkerSpec,
        config: ExperimentConfig,
        latency_steps: int = 0,
        push: tuple[int, np.ndarray] | None = None,
    ) -> None:
        """``latency_steps`` (steps) and ``push`` ((step, impulse N s)) as in the module docstring."""
        if int(latency_steps) != latency_steps or latency_steps < 0:
            raise ValueError(f"latency_steps must be an integer >= 0, got {latency_steps!r}")
        self.spec = spec
        self.config = config
        self.latency_steps = int(latency_steps)
        self.push = push

    def run(
        self, on_frame: FrameCallback | None = None, frame_every: int = 1, renderable: bool = False
    ) -> EpisodeResult:
        """Simulate; on_frame(t_s, world, q, dq, tau) is called every `frame_every` steps (and at t=0)."""
        if self.config.physics.engine == "mujoco":
            from ppdw_sim.mujoco_episode import run_mujoco

            return run_mujoco(
                self.spec, self.config, on_frame, max(1, frame_every), self.latency_steps, self.push
            )
        world = World(self.spec, self.config.physics, renderable=renderable)
        try:
            return self._run(world, on_frame, max(1, frame_every))
        finally:
            world.close()

    def _run(self, world: World, on_frame, frame_every: int) -> EpisodeResult:
        cfg, ph, term = self.config, self.config.physics, self.config.termination
        dt = ph.timestep_s
        joints = self.spec.movable_joints
        idx = [world.joint_index[j.name] for j in joints]
        osc_pos = [k for k, j in enumerate(joints) if isinstance(j.controller, Oscillator)]
        comp_pos = [k for k, j in enumerate(joints) if isinstance(j.controller, Compliance)]
        oscillators = [joints[k].controller for k in osc_pos]
        compliances = [joints[k].controller for k in comp_pos]
        osc_idx = [idx[k] for k in osc_pos]
        comp_idx = [idx[k] for k in comp_pos]
        forces = [ph.oscillator_torque_limit_nm] * len(osc_idx)
        pos_gains = [ph.oscillator_position_gain] * len(osc_idx)
        vel_gains = [ph.oscillator_velocity_gain] * len(osc_idx)
        rows = list(world.link_index)
        feet = [rows.index(f) for f in self.spec.feet]
        c, body = world.client, world.body
        gait = self.spec.gait
        cycle = gait.cycle_s

        com0 = world.com()
        masses = (world.masses / world.masses.sum()).tolist()
        link_ids = world.link_ids
        positions = world.link_com_positions().tolist()
        foot_ref = [positions[f] for f in feet]
        foot_max2 = 0.0
        stuck2 = term.stuck_distance_m**2
        steps = int(round(cfg.duration_s / dt))
        window_steps = max(1, int(round(term.stuck_window_s / dt)))
        slope = ph.slope_rad
        sn, cs = math.sin(slope), math.cos(slope)  # height above the ground = cs z - sn x
        fall_z = term.fall_height_ratio * float(com0[2] if slope == 0.0 else cs * com0[2] - sn * com0[0])
        lag = self.latency_steps
        hold = [o.target_rad(0.0) for o in oscillators]  # the held first target while k <= lag
        push_k, push_force = (0, None) if self.push is None else (self.push[0], self.push[1] / dt)
        q0, dq0, tau0 = world.joint_states(idx)
        if on_frame:
            on_frame(0.0, world, q0, dq0, tau0)
        q, dq = q0.tolist(), dq0.tolist()
        compliant = CompliantJoints(compliances, world.effective_inertias(comp_idx), dt) if comp_idx else None
        motor_tau = [0.0] * len(comp_idx)
        servo_limits = ServoLimits.from_config(cfg)
        servo = (
            ServoJoints(servo_limits, world.effective_inertias(osc_idx), dt)
            if servo_limits and osc_idx
            else None
        )
        servo_tau = [0.0] * len(osc_idx)
        work_abs = 0.0
        travel = 0.0  # sum over oscillators of integral |dq| dt (rad)
        crawl = term.crawl_contact
        plane, get_contacts = world.plane, pb.getContactPoints
        trunk_links = {world.link_index[name] for name in self.spec.trunk_links}
        terminated: str | None = None
        get_states, set_motors = pb.getJointStates, pb.setJointMotorControlArray
        get_links, get_base = pb.getLinkStates, pb.getBasePositionAndOrientation
        k = 0
        for k in range(1, steps + 1):
            t_next = k * dt
            if comp_idx:
                torques, targets, limits = compliant.commands(
                    [q[p] for p in comp_pos], [dq[p] for p in comp_pos], motor_tau
                )
                apply_compliant(c, body, comp_idx, torques, targets, limits)
            if servo is not None:
                targets = servo.step_targets_rad(oscillators, hold, k, lag)
                speeds, caps = servo.commands(
                    targets, [q[p] for p in osc_pos], [dq[p] for p in osc_pos], servo_tau
                )
                set_motors(
                    body,
                    osc_idx,
                    pb.VELOCITY_CONTROL,
                    targetVelocities=speeds,
                    forces=caps,
                    physicsClientId=c,
                )
            elif osc_idx:
                if k > lag:
                    t_cmd = (k - lag) * dt  # t_next without latency
                    osc_targets = [o.target_rad(t_cmd) for o in oscillators]
                    velocities = [o.target_velocity_rad_s(t_cmd) for o in oscillators]
                else:
                    osc_targets, velocities = hold, [0.0] * len(hold)
                set_motors(
                    body, osc_idx, pb.POSITION_CONTROL, targetPositions=osc_targets, targetVelocities=velocities,
                    forces=forces, positionGains=pos_gains, velocityGains=vel_gains, physicsClientId=c,
                )  # fmt: skip
            if k == push_k:
                where = get_base(body, physicsClientId=c)[0]
                pb.applyExternalForce(body, -1, push_force.tolist(), where, pb.WORLD_FRAME, physicsClientId=c)
            world.step()
            states = get_states(body, idx, physicsClientId=c)
            for p in osc_pos:
                s = states[p]
                work_abs += abs(s[3] * s[1]) * dt
                travel += abs(s[1]) * dt
            q = [s[0] for s in states]
            dq = [s[1] for s in states]
            motor_tau = [states[p][3] for p in comp_pos]
            servo_tau = [states[p][3] for p in osc_pos]
            positions = [get_base(body, physicsClientId=c)[0]]
            positions += [s[0] for s in get_links(body, link_ids, physicsClientId=c)]
            if slope == 0.0:
                com_z = sum(m * p[2] for m, p in zip(masses, positions, strict=True))
            else:
                com_z = sum(m * (cs * p[2] - sn * p[0]) for m, p in zip(masses, positions, strict=True))
            if not math.isfinite(work_abs + com_z + sum(q) + sum(dq) + sum(p[0] + p[1] for p in positions)):
                terminated = "unstable"
                break
            if on_frame and k % frame_every == 0:
                effort = np.array([s[3] for s in states])  # motor torques; + the explicit spring torques
                if comp_idx:
                    effort[comp_pos] += torques
                on_frame(t_next, world, np.array(q), np.array(dq), effort)
            if com_z < fall_z:
                terminated = "fell"
                break
            if crawl and any(pt[3] in trunk_links for pt in get_contacts(body, plane, physicsClientId=c)):
                terminated = "crawled"
                break
            for f, ref in zip(feet, foot_ref, strict=True):
                p = positions[f]
                d2 = (p[0] - ref[0]) ** 2 + (p[1] - ref[1]) ** 2 + (p[2] - ref[2]) ** 2
                if d2 > foot_max2:
                    foot_max2 = d2
            if k % window_steps == 0:
                if foot_max2 <= stuck2:
                    terminated = "stuck"
                    break
                foot_ref, foot_max2 = [positions[f] for f in feet], 0.0
        com = np.array(masses) @ np.array(positions, dtype=float)
        sim_time = k * dt
        return self._result(com0, com, sim_time, work_abs, travel, len(osc_pos), cycle, terminated)

    def _result(self, com0, com, sim_time, work_abs, travel, n_osc, cycle, terminated) -> EpisodeResult:
        return episode_result(
            self.spec, self.config, com0, com, sim_time, work_abs, travel, n_osc, cycle, terminated
        )
