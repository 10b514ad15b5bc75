"""One episode in pybullet: the plan's commands per step, the trace's rows (engines/base.py).

Per step k (dt = physics.timestep_s, t = k dt):
1. compliant joints get their spring-damper F = -k q - c dq from
   actuation.joint_model.CompliantJoints (an explicit spring torque where the step resolves it, an
   implicit stiff form where it does not, and the damper as a brake solved with every other force;
   effective inertias from the mass matrix); with ``physics.compliant_damper: probe`` the brakes'
   limits come from probe steps taken after 2. and 3. (engines/pybullet/probe.py);
2. oscillators get angle control toward Gait.targets_rad(t) (the plan's command time) through
   pybullet's constraint motor, limited to physics.oscillator_torque_limit_nm; with an
   ``actuator:`` block (an RC servo) they are actuation.servo_model.ServoJoints instead: the target
   of the last pulse, the position loop and the motor's torque-speed line (stall torque = that
   torque limit, no-load speed = physics.oscillator_speed_limit_rad_s) as a velocity motor;
3. the plan's push, if at step k: applyExternalForce at the root link's centre of mass;
4. step; read the motor torque tau actually applied and the new state into trace row k.
"""

from __future__ import annotations

import math

import numpy as np
import pybullet as pb

from ppdw_sim.actuation.joint_model import CompliantJoints
from ppdw_sim.actuation.servo_model import ServoJoints
from ppdw_sim.engines.base import CHUNK_STEPS
from ppdw_sim.engines.pybullet.probe import ProbeDamper
from ppdw_sim.engines.pybullet.world import World, apply_compliant
from ppdw_sim.episode.plan import EpisodePlan
from ppdw_sim.episode.trace import Trace


def _nothing() -> None:
    """No push this step."""


class PybulletSession:
    """An episode of the plan's walker in a fresh pybullet world (engines/base.Session)."""

    def __init__(self, plan: EpisodePlan, stepwise: bool, renderable: bool = False) -> None:
        self.plan = plan
        self.chunk = 1 if stepwise else CHUNK_STEPS
        spec, ph, term = plan.spec, plan.config.physics, plan.config.termination
        self.world = world = World(spec, ph, renderable=renderable)
        try:
            self._setup(world, spec, ph, term)
        except Exception:
            world.close()
            raise

    def _setup(self, world, spec, ph, term) -> None:
        plan = self.plan
        joints = spec.movable_joints
        self.idx = idx = [world.joint_index[j.name] for j in joints]
        self.osc_pos, self.comp_pos = plan.oscillator_positions, plan.compliant_positions
        self.oscillators = plan.oscillators
        self.osc_idx = [idx[k] for k in self.osc_pos]
        self.comp_idx = [idx[k] for k in self.comp_pos]
        n_osc = len(self.osc_idx)
        self.forces = [ph.oscillator_torque_limit_nm] * n_osc
        self.pos_gains = [ph.oscillator_position_gain] * n_osc
        self.vel_gains = [ph.oscillator_velocity_gain] * n_osc
        rows = list(world.link_index)
        self.feet = [rows.index(f) for f in spec.feet]
        self.com0 = world.com()
        self.masses = (world.masses / world.masses.sum()).tolist()
        slope = ph.slope_rad
        self.flat = slope == 0.0
        self.sn, self.cs = math.sin(slope), math.cos(slope)  # height above the ground = cs z - sn x
        self.hold = plan.hold_rad
        self.push_k, self.push_force = plan.push_step, plan.push_force_n
        self.trace = Trace(plan.steps, len(self.feet), n_osc)
        self.positions = np.full((plan.steps + 1, len(self.masses), 3), np.nan)
        q0, dq0, tau0 = world.joint_states(idx)
        self._frame = (q0, dq0, tau0)
        self.q, self.dq = q0.tolist(), dq0.tolist()
        positions = world.link_com_positions()
        self.positions[0] = positions
        t = self.trace
        c0 = self.com0
        t.height_m[0] = float(c0[2] if self.flat else self.cs * c0[2] - self.sn * c0[0])
        t.finite[0] = True
        t.feet_m[0] = positions[self.feet]
        self.compliant = (
            CompliantJoints(
                [joints[k].controller for k in self.comp_pos],
                world.effective_inertias(self.comp_idx),
                plan.dt_s,
            )
            if self.comp_idx
            else None
        )
        self.motor_tau = [0.0] * len(self.comp_idx)
        self.probe = (
            ProbeDamper(world.client, world.body, idx, self.comp_idx, self.compliant)
            if self.comp_idx and ph.compliant_damper == "probe"
            else None
        )
        limits = plan.servo_limits
        self.servo = (
            ServoJoints(limits, world.effective_inertias(self.osc_idx), plan.dt_s)
            if limits and self.osc_idx
            else None
        )
        self.servo_tau = [0.0] * n_osc
        self.crawl = term.crawl_contact
        self.k = 0

    def advance(self, fall_height_m: float) -> int:
        """Run up to the session's chunk of steps (engines/base.Session.advance).

        The chunk's trace rows are gathered as Python floats and written into the trace's arrays once
        at its end (the same float64 values as writing them per step, for less time per step)."""
        plan, world, trace = self.plan, self.world, self.trace
        c, body = world.client, world.body
        idx, osc_pos, comp_pos, osc_idx, comp_idx = (
            self.idx,
            self.osc_pos,
            self.comp_pos,
            self.osc_idx,
            self.comp_idx,
        )
        oscillators, hold, lag = self.oscillators, self.hold, plan.latency_steps
        compliant, servo, masses, feet = self.compliant, self.servo, self.masses, self.feet
        probe = self.probe
        brake = bool(comp_idx) and probe is None
        get_states, set_motors = pb.getJointStates, pb.setJointMotorControlArray
        get_links, get_base = pb.getLinkStates, pb.getBasePositionAndOrientation
        link_ids, touches = world.link_ids, world.trunk_touches_ground
        flat, sn, cs = self.flat, self.sn, self.cs
        crawl, step, isfinite = self.crawl, world.step, math.isfinite
        q, dq = self.q, self.dq
        torques: list[float] = []
        first = self.k + 1
        last = min(plan.steps, self.k + self.chunk)
        heights, finite, contact, feet_rows, position_rows = [], [], [], [], []
        servo_torque, servo_speed = [], []
        for k in range(first, last + 1):
            if brake:
                torques, targets, limits = compliant.commands(
                    [q[p] for p in comp_pos], [dq[p] for p in comp_pos], self.motor_tau
                )
                apply_compliant(c, body, comp_idx, torques, targets, limits)
            if servo is not None:
                targets = servo.step_targets_rad(oscillators, hold, k, lag)
                speeds, caps = servo.commands(
                    targets, [q[p] for p in osc_pos], [dq[p] for p in osc_pos], self.servo_tau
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
                if not plan.is_held(k):
                    t_cmd = plan.command_time_s(k)  # the step's end, delayed by the latency
                    osc_targets = [o.target_rad(t_cmd) for o in oscillators]
                    velocities = [o.target_velocity_rad_s(t_cmd) for o in oscillators]
                else:
                    osc_targets, velocities = hold, [0.0] * len(hold)
                set_motors(
                    body, osc_idx, pb.POSITION_CONTROL, targetPositions=osc_targets, targetVelocities=velocities,
                    forces=self.forces, positionGains=self.pos_gains, velocityGains=self.vel_gains,
                    physicsClientId=c,
                )  # fmt: skip
            push = self._push if k == self.push_k else _nothing
            if probe is not None:
                torques, targets, limits = probe.commands([q[p] for p in comp_pos], push)
                apply_compliant(c, body, comp_idx, torques, targets, limits)
            push()
            step()
            states = get_states(body, idx, physicsClientId=c)
            work = 0.0
            osc_tau = [states[p][3] for p in osc_pos]
            osc_speed = [states[p][1] for p in osc_pos]
            for tau, speed in zip(osc_tau, osc_speed, strict=True):
                work += abs(tau * speed)
            servo_torque.append(osc_tau)
            servo_speed.append(osc_speed)
            q = [s[0] for s in states]
            dq = [s[1] for s in states]
            self.motor_tau = [states[p][3] for p in comp_pos]
            self.servo_tau = osc_tau
            positions = [get_base(body, physicsClientId=c)[0]]
            positions += [s[0] for s in get_links(body, link_ids, physicsClientId=c)]
            if flat:
                com_z = sum([m * p[2] for m, p in zip(masses, positions, strict=True)])
            else:
                com_z = sum([m * (cs * p[2] - sn * p[0]) for m, p in zip(masses, positions, strict=True)])
            position_rows.append(positions)
            heights.append(com_z)
            feet_rows.append([positions[f] for f in feet])
            finite.append(isfinite(work + com_z + sum(q) + sum(dq) + sum([p[0] + p[1] for p in positions])))
            touching = crawl and touches()
            contact.append(touching)
            self.k = k
            if self.chunk == 1:
                effort = np.array([s[3] for s in states])  # motor torques; + the explicit spring torques
                if comp_idx:
                    effort[comp_pos] += torques
                self._frame = (np.array(q), np.array(dq), effort)
            if touching or not com_z >= fall_height_m:
                break
        end = self.k + 1
        if end > first:
            self.positions[first:end] = position_rows
            trace.height_m[first:end] = heights
            trace.feet_m[first:end] = feet_rows
            trace.finite[first:end] = finite
            trace.trunk_contact[first:end] = contact
            if osc_pos:
                trace.servo_torque_nm[first - 1 : end - 1] = servo_torque
                trace.servo_speed_rad_s[first - 1 : end - 1] = servo_speed
        self.q, self.dq = q, dq
        return self.k

    def _push(self) -> None:
        """The plan's push for the coming step: applyExternalForce at the root link's centre of mass
        (pybullet clears it after the step)."""
        c, body = self.world.client, self.world.body
        where = pb.getBasePositionAndOrientation(body, physicsClientId=c)[0]
        pb.applyExternalForce(body, -1, self.push_force.tolist(), where, pb.WORLD_FRAME, physicsClientId=c)

    def frame(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q, dq, effort) of the last step (stepwise sessions; the start state before any step)."""
        return self._frame

    def com_m(self, step: int) -> np.ndarray:
        """The COG (m) after step k: the masses' mean of the stored link positions (the start: World.com)."""
        if step == 0:
            return self.com0
        return np.array(self.masses) @ self.positions[step]

    def close(self) -> None:
        """Release the world."""
        self.world.close()
