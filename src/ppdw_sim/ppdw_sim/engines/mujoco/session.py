"""One episode in MuJoCo: the plan's commands, the trace's rows (engines/base.py).

Compliant joints are passive (joint stiffness and damping inside MuJoCo) and the oscillators'
targets are open-loop in time, so the position servo's plan of the whole episode is known in
advance (World.servo_plan at the plan's command times; per step only the feedback term kp q / h is
added, World.set_servo) and the steps run in chunks (CHUNK_STEPS in Python; in C, engines.base.chunk_length:
up to the next stuck-window end) in a tight loop of ``mj_step``
(``mujoco.rollout`` was tried: ~3 ms per call here, more than a chunk's steps). Every step's state
(joint angles and velocities, base pose) and sensors (the COG, the feet's centres of mass,
trunk-ground contacts) are stored as raw rows [q | v | sensors]; completed rows become the trace's
rows (finite, height, feet, trunk contact, servo speeds). ``mj_step``'s sensors are those of the
step's start, so after step k row k - 1 is complete (row k after the next step, or after the
final mj_forward). A stepwise session (on_frame) runs mj_forward after each step instead, so the
world's poses are those of the frame's time; both ways give bit-identical results.

Energy: the servo torque applied during step k is the servo constraint's force (as pybullet's motor
torque). With an ``actuator:`` block the RC servo model (actuation.servo_model) drives the servo
constraint step by step (World.set_velocity_motors). The push: xfrc_applied on the root body
(MuJoCo applies it at the body's centre of mass) during its one step.
"""

from __future__ import annotations

import logging

import mujoco
import numpy as np

from ppdw_sim.actuation.servo_model import ServoJoints
from ppdw_sim.engines.base import CHUNK_STEPS, chunk_length
from ppdw_sim.engines.mujoco import c_loop
from ppdw_sim.engines.mujoco.world import World
from ppdw_sim.episode.plan import EpisodePlan
from ppdw_sim.episode.rules import stuck_window_steps
from ppdw_sim.episode.trace import Trace

log = logging.getLogger(__name__)


def _sensor(model: mujoco.MjModel, name: str) -> slice:
    i = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, name)
    adr = int(model.sensor_adr[i])
    return slice(adr, adr + int(model.sensor_dim[i]))


class MujocoSession:
    """An episode of the plan's walker in a MuJoCo world (engines/base.Session)."""

    def __init__(self, plan: EpisodePlan, stepwise: bool) -> None:
        self.plan = plan
        self.stepwise = stepwise
        spec, config = plan.spec, plan.config
        self.world = world = World(spec, config.physics)
        m = world.model
        steps = plan.steps
        nq, nv = m.nq, m.nv
        self.rows = np.full((steps + 1, nq + nv + m.nsensordata), np.nan)
        self.q, self.v, self.sensors = self.rows[:, :nq], self.rows[:, nq : nq + nv], self.rows[:, nq + nv :]
        col = nq + nv  # column of sensordata[0] in rows
        self.trace = Trace(steps, len(spec.feet), len(world.actuated))
        self.tau = self.trace.servo_torque_nm  # servo torque of step k at row k - 1
        d = world.data
        self.q[0], self.v[0], self.sensors[0] = d.qpos, d.qvel, d.sensordata
        self.com = _sensor(m, "com")
        self.com_cols = np.arange(self.com.start, self.com.stop) + col
        self.com_z = col + self.com.start + 2
        self.foot_cols = np.concatenate(
            [np.arange(f.start, f.stop) + col for f in (_sensor(m, "com_" + f) for f in spec.feet)]
        )
        touch = (
            [_sensor(m, "touch_" + n).start + col for n in spec.trunk_links]
            if config.termination.crawl_contact
            else []
        )
        self.touch = np.array(touch, dtype=int)
        slope = config.physics.slope_rad
        self.up = np.array([-np.sin(slope), 0.0, np.cos(slope)]) if slope else None  # ground normal
        self.complete = -1  # rows 0 .. complete are in the trace
        self._fill(0)
        self.idx = [world.joint_index[j.name] for j in spec.movable_joints]
        self._set_commands()
        self.window = stuck_window_steps(config)  # the C loop's chunks end where the stuck rule looks
        self.a = 0  # steps run

    def _set_commands(self) -> None:
        """command(k) before step k: the RC servo model's velocity motors (with an ``actuator:``
        block) or the position servo's plan, inlined in the chunk loop where it can be."""
        plan, world = self.plan, self.world
        limits = plan.servo_limits
        self.servo_plan = None  # the position servo's plan (steps x servos): kv v* + kp q* / h (rad/s)
        self.inline = False  # _run_chunk's Python loop inlines the plan (as Python floats)
        self.c_chunk: c_loop.ChunkRunner | None = None  # the chunk loop in C (c_loop.py) where it applies
        if limits is not None and world.actuated:
            servo = ServoJoints(limits, [world.start_inertias[j.name] for j in world.actuated], plan.dt_s)
            oscillators, hold, lag = plan.oscillators, plan.hold_rad, plan.latency_steps
            qpos, qvel = world.data.qpos, world.data.qvel
            qadr, vadr = world.servo_qadr.tolist(), world.servo_vadr.tolist()
            first = [0.0] * len(oscillators)
            tau = self.tau

            def command(k: int) -> None:
                targets = servo.step_targets_rad(oscillators, hold, k, lag)
                last_tau = tau[k - 2].tolist() if k > 1 else first
                speeds, caps = servo.commands(
                    targets, [qpos[i] for i in qadr], [qvel[i] for i in vadr], last_tau
                )
                world.set_velocity_motors(speeds, caps)

            self.command = command
            return
        servo_plan = world.servo_plan(plan.command_times_s())
        if plan.latency_steps > 0:  # held first target: kp q*(0) / h, zero target velocity
            servo_plan[: plan.latency_steps] = np.array(plan.hold_rad) * world.servo_kp_h
        self.command = (lambda k: world.set_servo(servo_plan[k - 1])) if world.actuated else (lambda k: None)
        self.servo_plan = servo_plan
        lib = c_loop.library() if world.servo_kv == 1.0 and not self.stepwise else None
        if lib is not None:
            self.c_chunk = c_loop.ChunkRunner(lib, self, servo_plan)
        elif world.servo_kv == 1.0 and len(world.actuated) <= 4:
            self.inline = True
            self.plan0 = servo_plan[:, 0].tolist() if len(world.actuated) == 1 else []
            self.plan_rows = servo_plan.tolist() if len(world.actuated) != 1 else []

    def _height(self, rows: np.ndarray) -> np.ndarray:
        """COG height above the ground (m) of raw rows (along the slope's normal)."""
        if self.up is None:
            return rows[:, self.com_z]
        return rows[:, self.com_cols] @ self.up

    def _fill(self, k2: int) -> None:
        """Trace rows complete+1 .. k2 from the raw rows."""
        k1 = self.complete + 1
        if k2 < k1:
            return
        rows, t = self.rows[k1 : k2 + 1], self.trace
        t.finite[k1 : k2 + 1] = np.isfinite(rows).all(axis=1)
        t.height_m[k1 : k2 + 1] = self._height(rows)
        t.feet_m[k1 : k2 + 1] = rows[:, self.foot_cols].reshape(len(rows), -1, 3)
        if len(self.touch):
            t.trunk_contact[k1 : k2 + 1] = (rows[:, self.touch] > 0).any(axis=1)
        if self.world.actuated:
            s1 = max(k1, 1)
            t.servo_speed_rad_s[s1 - 1 : k2] = self.v[s1 : k2 + 1][:, self.world.servo_vadr]
        self.complete = k2

    def advance(self, fall_height_m: float) -> int:
        """Run the next chunk (one step when stepwise); the last step whose trace row is complete."""
        steps = self.plan.steps
        if self.stepwise:
            self._step_once(self.a + 1)
            self.a += 1
            self._fill(self.a)
            return self.complete
        # on a slope the fall height is along the ground normal: only the rules see it
        n = (
            chunk_length(self.a, steps, self.window)
            if self.c_chunk is not None
            else min(CHUNK_STEPS, steps - self.a)
        )
        self.a += self._run_chunk(n, fall_height_m if self.up is None else -np.inf)
        if self.a == steps:
            mujoco.mj_forward(self.world.model, self.world.data)
            self.sensors[steps] = self.world.data.sensordata
            self._fill(steps)
        else:
            self._fill(self.a - 1)
        return self.complete

    def _step_once(self, k: int) -> None:
        world, m, d = self.world, self.world.model, self.world.data
        plan = self.plan
        self.command(k)
        if k == plan.push_step:
            d.xfrc_applied[world.root_body, :3] = plan.push_force_n
        mujoco.mj_step(m, d)
        if k == plan.push_step:
            d.xfrc_applied[world.root_body, :3] = 0.0
        self.tau[k - 1] = world.servo_tau = world.servo_torques()
        mujoco.mj_forward(m, d)  # sensors and poses of state k (mj_step computed those of k - 1)
        self.q[k], self.v[k], self.sensors[k] = d.qpos, d.qvel, d.sensordata

    def _run_chunk(self, n: int, fall_z: float) -> int:
        """Run steps a+1 .. a+n (stopping one step after a step whose sensors show a fall or a trunk
        contact); the number of steps run."""
        if self.c_chunk is not None:
            return self.c_chunk.run(self.a, n, fall_z)
        world, plan = self.world, self.plan
        m, d = world.model, world.data
        step, q, v, sensors, tau = mujoco.mj_step, self.q, self.v, self.sensors, self.tau
        qpos, qvel, sensordata, qfrc = d.qpos, d.qvel, d.sensordata, d.qfrc_constraint  # live views
        kp_h = world.servo_kp_h
        # World.set_servo / servo_torques inlined with scalar indices (the same float operations);
        # one oscillator (the single-actuator bodies) without the inner loop
        rotors, angles = world.rotor_vadr.tolist(), world.servo_qadr.tolist()
        inline = self.inline
        one = inline and len(rotors) == 1
        r0, a0 = (rotors[0], angles[0]) if one else (-1, -1)
        servos = list(enumerate(zip(rotors, angles, strict=True)))
        plan0, plan_rows = (self.plan0, self.plan_rows) if inline else ([], [])
        push_k, push_force = plan.push_step, plan.push_force_n
        xfrc, root = d.xfrc_applied, world.root_body
        com_z = self.com.start + 2
        touch = (self.touch - (m.nq + m.nv)).tolist()
        command = self.command
        a = self.a
        for k in range(a + 1, a + n + 1):
            if one:
                qvel[r0] = plan0[k - 1] - kp_h * qpos[a0]
            elif inline:
                row = plan_rows[k - 1]
                for i, (ra, qa) in servos:
                    qvel[ra] = row[i] - kp_h * qpos[qa]
            else:
                command(k)
            if k == push_k:
                xfrc[root, :3] = push_force
            step(m, d)
            if k == push_k:
                xfrc[root, :3] = 0.0
            if one:
                tau[k - 1, 0] = -qfrc[r0]
            elif inline:
                for i, (ra, _) in servos:
                    tau[k - 1, i] = -qfrc[ra]
            else:
                tau[k - 1] = world.servo_torques()
            q[k], v[k] = qpos, qvel
            sensors[k - 1] = sensordata  # mj_step's sensors are those of the step's start
            ended = sensordata[com_z] < fall_z
            if not ended:
                for i in touch:
                    if sensordata[i] > 0:
                        ended = True
                        break
            if ended:
                return k - a  # step k - 1 ends the episode (or an earlier one does)
        return n

    def frame(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q, dq, effort) of every movable joint now (World.joint_states)."""
        return self.world.joint_states(self.idx)

    def com_m(self, step: int) -> np.ndarray:
        """The COG (m) after step k: the whole-body COM sensor of that row."""
        return self.sensors[step, self.com]

    def close(self) -> None:
        """Release the world (its MjData goes back to the structure's pool)."""
        self.world.close()
