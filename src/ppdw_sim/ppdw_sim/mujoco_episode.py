"""One evaluation of a walker in MuJoCo: the same result keys and terminations as episode.py.

Compliant joints are passive (joint stiffness and damping inside MuJoCo) and the oscillators'
targets are open-loop in time, so the servo plan of the whole episode is known in advance
(mujoco_world.World.servo_plan; per step only the feedback term kp q / h is added, World.set_servo)
and the steps run in chunks of CHUNK_STEPS in a tight loop of ``mj_step`` (``mujoco.rollout`` was tried: ~3 ms per call here, more than a chunk's steps). Every step's state (joint angles and velocities, base pose) and sensors (the
COG, the feet's centres of mass, trunk-ground contacts) are stored, and the termination rules of
episode.py are applied to each stored step in order, so an episode ends at the same step, with
the same result, as checking after every step; the steps a chunk ran beyond it are discarded.
With an on_frame callback the steps run one at a time instead (mj_step; mj_forward before each
frame so the world's poses are those of the frame's time); both ways give bit-identical results.

Per step k (t = k dt), in episode.py's order: "unstable" on any non-finite state or sensor,
on_frame, "fell" when the COG height is below fall_height_ratio times its start, "crawled" when a
trunk link touches the ground (termination.crawl_contact), "stuck" at the end of each window of
stuck_window_s when no foot moved more than stuck_distance_m from where it was at the window's
start. Energy: the servo torque applied during step k (the servo constraint's force, as
pybullet's motor torque) times the joint velocity after it. A perturbed condition's command
latency (``latency_steps`` n) shifts the servo plan as in episode.py (step k plays Gait time
(k - n) dt; for k <= n the first target is held at zero target velocity); on a slope the fall test
uses the COG height above the inclined ground, as episode.py does.
"""

from __future__ import annotations

import logging

import mujoco
import numpy as np

from ppdw_sim.body import WalkerSpec
from ppdw_sim.config import ExperimentConfig
from ppdw_sim.mujoco_world import World
from ppdw_sim.outcome import EpisodeResult, episode_result
from ppdw_sim.servo_model import ServoJoints, ServoLimits

log = logging.getLogger(__name__)

CHUNK_STEPS = 25  # steps between termination checks (a check after a chunk covers each of its steps)


class _Trace:
    """The stored steps of one episode: state index k = 0 (start) .. steps, as one array per row
    [joint angles | velocities | sensors] (so one finiteness check covers the whole state)."""

    def __init__(self, world: World, steps: int) -> None:
        m = world.model
        nq, nv = m.nq, m.nv
        self.rows = np.full((steps + 1, nq + nv + m.nsensordata), np.nan)
        self.q, self.v, self.sensors = self.rows[:, :nq], self.rows[:, nq : nq + nv], self.rows[:, nq + nv :]
        self.sensor_col = nq + nv  # column of sensordata[0] in rows
        self.tau = np.full((steps, len(world.actuated)), np.nan)  # servo torque of step k at row k - 1
        self.q[0], self.v[0] = world.data.qpos, world.data.qvel
        self.sensors[0] = world.data.sensordata


def _sensor(model: mujoco.MjModel, name: str) -> slice:
    i = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, name)
    adr = int(model.sensor_adr[i])
    return slice(adr, adr + int(model.sensor_dim[i]))


class _Rules:
    """episode.py's termination rules, applied to stored steps (vectorised over a range of steps)."""

    def __init__(self, world: World, config: ExperimentConfig, trace: _Trace) -> None:
        term, m = config.termination, world.model
        self.trace = trace
        self.com = _sensor(m, "com")
        col = trace.sensor_col
        self.feet = [
            np.arange(f.start, f.stop) + col for f in (_sensor(m, "com_" + f) for f in world.spec.feet)
        ]
        touch = (
            [_sensor(m, "touch_" + n).start + col for n in world.spec.trunk_links]
            if term.crawl_contact
            else []
        )
        self.touch = np.array(touch, dtype=int)
        self.com_z = col + self.com.start + 2
        slope = config.physics.slope_rad
        self.up = np.array([-np.sin(slope), 0.0, np.cos(slope)]) if slope else None  # ground normal
        self.com_cols = np.arange(self.com.start, self.com.stop) + col
        self.fall_z = term.fall_height_ratio * float(self._height(trace.rows[0:1])[0])
        self.stuck2 = term.stuck_distance_m**2
        self.window = max(1, int(round(term.stuck_window_s / config.physics.timestep_s)))

    def _height(self, rows: np.ndarray) -> np.ndarray:
        """COG height above the ground (m) of stored step rows (along the slope's normal)."""
        if self.up is None:
            return rows[:, self.com_z]
        return rows[:, self.com_cols] @ self.up

    def first(self, k1: int, k2: int) -> tuple[int, str | None]:
        """The first step k in [k1, k2] that ends the episode and why, else (k2, None).

        Per step in episode.py's order: unstable, fell, crawled, then stuck (at window ends)."""
        rows = self.trace.rows[k1 : k2 + 1]
        unstable = ~np.isfinite(rows).all(axis=1)
        fell = self._height(rows) < self.fall_z
        ends = unstable | fell
        if len(self.touch):
            ends |= (rows[:, self.touch] > 0).any(axis=1)
        first_k = k1 + int(ends.argmax()) if ends.any() else k2 + 1
        w = self.window
        for k in range(-(-k1 // w) * w, min(first_k, k2 + 1), w):  # window ends before first_k
            if self._stuck(k):
                return k, "stuck"
        if first_k > k2:
            return k2, None
        i = first_k - k1
        return first_k, "unstable" if unstable[i] else "fell" if fell[i] else "crawled"

    def _stuck(self, k: int) -> bool:
        rows = self.trace.rows
        start = k - self.window
        moved2 = 0.0
        for foot in self.feet:
            d = rows[start + 1 : k + 1, foot] - rows[start, foot]
            moved2 = max(moved2, float((d * d).sum(axis=1).max()))
        return moved2 <= self.stuck2


def _integrals(world: World, trace: _Trace, k: int, dt: float) -> tuple[float, float]:
    """(sum over oscillators and steps 1..k of |tau dq| dt (J), of |dq| dt (rad))."""
    if not world.actuated or k == 0:
        return 0.0, 0.0
    v = trace.v[1 : k + 1, world.servo_vadr]
    work = sum((np.abs(trace.tau[:k] * v) * dt).ravel().tolist())
    travel = sum((np.abs(v) * dt).ravel().tolist())
    return work, travel


def _servo_command(world: World, config: ExperimentConfig, trace: _Trace, latency_steps: int):
    """With an ``actuator:`` block, command(k): before step k, the RC servo model's velocity motors
    (servo_model.ServoJoints, the torque of step k - 1 as the motor's last torque), as episode.py
    commands them in pybullet; else None (the oscillators' position servo plan)."""
    limits = ServoLimits.from_config(config)
    if limits is None or not world.actuated:
        return None
    dt = config.physics.timestep_s
    servo = ServoJoints(limits, [world.start_inertias[j.name] for j in world.actuated], dt)
    oscillators = [j.controller for j in world.actuated]
    hold = [o.target_rad(0.0) for o in oscillators]  # the held first target while k <= latency
    qpos, qvel = world.data.qpos, world.data.qvel
    qadr, vadr = world.servo_qadr.tolist(), world.servo_vadr.tolist()
    first = [0.0] * len(oscillators)

    def command(k: int) -> None:
        targets = servo.step_targets_rad(oscillators, hold, k, latency_steps)
        last_tau = trace.tau[k - 2].tolist() if k > 1 else first
        speeds, caps = servo.commands(targets, [qpos[i] for i in qadr], [qvel[i] for i in vadr], last_tau)
        world.set_velocity_motors(speeds, caps)

    return command


def run_mujoco(
    spec: WalkerSpec,
    config: ExperimentConfig,
    on_frame=None,
    frame_every: int = 1,
    latency_steps: int = 0,
    push: tuple[int, np.ndarray] | None = None,
) -> EpisodeResult:
    """Simulate one episode in MuJoCo; on_frame(t_s, world, q, dq, tau) as in episode.Episode.run;
    ``push`` (step k, impulse N s): the force impulse / dt on the root link's centre of mass during
    step k (xfrc_applied, as pybullet's applyExternalForce at the base position in episode.py)."""
    world = World(spec, config.physics)
    dt = config.physics.timestep_s
    steps = int(round(config.duration_s / dt))
    trace = _Trace(world, steps)
    rules = _Rules(world, config, trace)
    command = _servo_command(world, config, trace, latency_steps)
    plan = None
    if command is None:  # the oscillators' position servo: its whole plan in advance
        plan = world.servo_plan((np.arange(1, steps + 1) - latency_steps) * dt)
        if latency_steps > 0:  # held first target: kp q*(0) / h, zero target velocity
            held = np.array([j.controller.target_rad(0.0) for j in world.actuated]) * world.servo_kp_h
            plan[:latency_steps] = held
        command = (lambda k: world.set_servo(plan[k - 1])) if world.actuated else (lambda k: None)
    fast = plan is not None and world.servo_kv == 1.0 and len(world.actuated) <= 4  # inlined in _run_chunked
    kick = (-1, None) if push is None else (int(push[0]), np.asarray(push[1], dtype=float) / dt)
    idx = [world.joint_index[j.name] for j in spec.movable_joints]
    if on_frame:
        on_frame(0.0, world, *world.joint_states(idx))
        k, terminated = _run_stepwise(
            world, trace, rules, command, kick, steps, on_frame, frame_every, idx, dt
        )
    else:
        k, terminated = _run_chunked(world, trace, rules, plan if fast else None, command, kick, steps)
    work, travel = _integrals(world, trace, k, dt)
    com = rules.com
    world.close()
    return episode_result(
        spec, config, trace.sensors[0, com], trace.sensors[k, com], k * dt, work, travel,
        len(world.actuated), spec.gait.cycle_s, terminated,
    )  # fmt: skip


def _run_stepwise(world, trace, rules, command, kick, steps, on_frame, frame_every, idx, dt):
    m, d = world.model, world.data
    push_k, push_force = kick
    for k in range(1, steps + 1):
        command(k)
        if k == push_k:
            d.xfrc_applied[world.root_body, :3] = push_force
        mujoco.mj_step(m, d)
        if k == push_k:
            d.xfrc_applied[world.root_body, :3] = 0.0
        trace.tau[k - 1] = world.servo_tau = world.servo_torques()
        mujoco.mj_forward(m, d)  # sensors and poses of state k (mj_step computed those of k - 1)
        trace.q[k], trace.v[k], trace.sensors[k] = d.qpos, d.qvel, d.sensordata
        _, why = rules.first(k, k)
        if why != "unstable" and k % frame_every == 0:
            on_frame(k * dt, world, *world.joint_states(idx))
        if why is not None:
            return k, why
    return steps, None


def _run_chunked(world, trace, rules, plan, command, kick, steps):
    """plan: the servo plan to inline (kv = 1, at most 4 oscillators), else None (command(k))."""
    m, d = world.model, world.data
    step, q, v, sensors, tau = mujoco.mj_step, trace.q, trace.v, trace.sensors, trace.tau
    qpos, qvel, sensordata, qfrc = d.qpos, d.qvel, d.sensordata, d.qfrc_constraint  # live views
    kp_h = world.servo_kp_h
    # World.set_servo / servo_torques inlined with scalar indices (the same float operations);
    # one oscillator (the single-actuator bodies) without the inner loop
    rotors, angles = world.rotor_vadr.tolist(), world.servo_qadr.tolist()
    inline = plan is not None
    one = inline and len(rotors) == 1
    r0, a0 = (rotors[0], angles[0]) if one else (-1, -1)
    plan0 = plan[:, 0].tolist() if one else []
    plan_rows = plan.tolist() if inline and not one else []
    servos = list(enumerate(zip(rotors, angles, strict=True)))
    push_k, push_force = kick
    xfrc, root = d.xfrc_applied, world.root_body
    # the fall and crawl rules on the step's sensors as they arrive: a chunk stops one step after
    # an ending step instead of running to its end (rules.first then finds that step as always)
    # on a slope the height is along the ground normal: only the chunk-end rules.first applies
    com_z, fall_z = rules.com.start + 2, (rules.fall_z if rules.up is None else -np.inf)
    touch = (rules.touch - trace.sensor_col).tolist()
    checked = 0  # steps 1..checked passed every rule
    a = 0
    while a < steps:
        n = min(CHUNK_STEPS, steps - a)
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
                n = k - a  # step k - 1 ends the episode (or an earlier one does)
                break
        a += n
        if a - 1 > checked:
            k, why = rules.first(checked + 1, a - 1)
            if why is not None:
                return k, why
            checked = a - 1
    mujoco.mj_forward(m, d)
    sensors[steps] = d.sensordata
    return rules.first(checked + 1, steps)
