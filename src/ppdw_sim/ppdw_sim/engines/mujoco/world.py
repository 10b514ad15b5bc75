"""The MuJoCo world: the same ground, contacts and walker as physics.World, in MuJoCo.

Built from the spec's MJCF (mjcf.py) and then completed on the compiled model, because two
settings depend on the walker's mass distribution in its start pose:

- ground contact, as Bullet combines it: physics.contact_stiffness_n_m K and
  contact_damping_n_s_m C are set on the ground and on every walker link (pybullet's
  changeDynamics), and Bullet's contact point gets the two springs in series and the two dampers
  in parallel, K_c = K/2 and C_c = 2 C (btManifoldResult::calculateCombinedContactStiffness /
  ...Damping), solved implicitly (ERP = h K_c / (h K_c + C_c), CFM = 1 / (h K_c + C_c)). MuJoCo's
  soft constraint with impedance d, direct solref (-s1, -s2) and effective contact mass m (1/kg:
  w' = w mu^2 (1 + mu^2) / 2, w = the body's body_invweight0) steps the contact velocity as
  v+ = v (1 - h s2) + h (1 - d) a0 - h s1 r; that is the implicit spring-damper
  v+ = (m v + h m a0 - h K_c r) / (m + h C_c + h^2 K_c) exactly when
  d = x / (1 + x), x = (h C_c + h^2 K_c) w', s1 = K_c (1 - d) w', s2 = (C_c + h K_c) (1 - d) w'
  (:func:`contact_solref`): stable for any K and C (h s2 = d < 1), and a flat box on its four
  corners settles at m g / (4 K_c) = m g / (2 K), sinking with the time constant C_c / K_c.
- compliant joints: MuJoCo joint stiffness k with joint damping solved implicitly (integrator
  implicitfast). A joint the step resolves (omega h <= joint_model.STIFF_OMEGA_DT, omega =
  sqrt(k / I), I = 1 / (M^-1)_jj at the start pose) gets damping c; an unresolved one gets
  c + h k, which turns the explicit spring -k q into implicit Euler in position, -k (q + h v+):
  v+ = (I v + h L - h k q) / (I + h c + h^2 k), joint_model's stiff form.
- oscillators: pybullet's POSITION_CONTROL servo is a velocity constraint solved with the
  contacts: within a step it drives the joint to v+ = v + kv (v* - v) + kp (q* - q) / h
  (kp = oscillator_position_gain, kv = oscillator_velocity_gain, targets of the step's end) with at
  most the torque limit. MuJoCo gets the same constraint (mjcf.py): a tendon joint - rotor with
  frictionloss = the torque limit, and before every step :meth:`World.set_servo` sets the rotor's
  velocity to that v+. The servo torque is the tendon's constraint force (minus the rotor's
  qfrc_constraint, the rotor touching nothing else).

World holds the same small interface the episode and on_frame consumers use (com,
link_com_positions, link_frame_poses, joint_states, effective_inertias, step, close).
"""

from __future__ import annotations

import logging
import math

import mujoco
import numpy as np

from ppdw_sim.actuation.joint_model import regime
from ppdw_sim.description.body import WalkerSpec
from ppdw_sim.description.control import Compliance, Oscillator
from ppdw_sim.engines.mujoco.mjcf import GROUND, ROTOR, SERVO
from ppdw_sim.engines.mujoco.model import acquire_data, build_model, release_data
from ppdw_sim.experiment.config import PhysicsConfig

log = logging.getLogger(__name__)


def _warn(message: str) -> None:
    """MuJoCo's warnings (e.g. an unstable episode's NaN acceleration) go to logging, not to a
    MUJOCO_LOG.TXT in the working directory."""
    log.warning("MuJoCo: %s", message.strip())


mujoco.set_mju_user_warning(_warn)

CONTACT_STIFFNESS_SHARE = 0.5  # K_c / K: the link's and the ground's springs in series (Bullet)
CONTACT_DAMPING_SHARE = 2.0  # C_c / C: the link's and the ground's dampers in parallel (Bullet)


def inverse_mass_diagonal(model: mujoco.MjModel, data: mujoco.MjData, dofs: list[int]) -> list[float]:
    """(M^-1)_jj (1/(kg m^2)) of the given dofs in data's current pose (mj_forward must have run)."""
    out = []
    for dof in dofs:
        unit = np.zeros(model.nv)
        unit[dof] = 1.0
        x = np.zeros(model.nv)
        mujoco.mj_solveM(model, data, x.reshape(1, -1), unit.reshape(1, -1))
        out.append(float(x[dof]))
    return out


def contact_solref(
    physics: PhysicsConfig, inverse_weight: float, timestep_s: float
) -> tuple[tuple[float, float], float]:
    """((-s1, -s2) direct solref, impedance d) of a walker geom on a body of that inverse weight (1/kg):
    the implicit spring-damper K_c, C_c per contact point (module doc)."""
    mu, h = physics.friction, timestep_s
    w = inverse_weight * max(mu * mu * (1.0 + mu * mu), 1e-9) / 2.0
    k_c = CONTACT_STIFFNESS_SHARE * physics.contact_stiffness_n_m
    c_c = CONTACT_DAMPING_SHARE * physics.contact_damping_n_s_m
    x = (h * c_c + h * h * k_c) * w
    d = min(max(x / (1.0 + x), 1e-4), 0.9999)
    return (-k_c * (1.0 - d) * w, -(c_c + h * k_c) * (1.0 - d) * w), d


def compliant_damping(joint: Compliance, inertia_kg_m2: float, timestep_s: float) -> tuple[float, bool]:
    """MuJoCo joint damping (N m s/rad) of a compliant joint of that effective inertia, and whether it
    is stiff: c, or c + h k where the step does not resolve the spring (implicit Euler in position)."""
    stiff = regime(joint, inertia_kg_m2, timestep_s).stiff
    return joint.viscosity + (timestep_s * joint.elasticity if stiff else 0.0), stiff


def apply_velocity_motors(
    model: mujoco.MjModel, data: mujoco.MjData, rotor_vadr, tendons, speeds_rad_s, force_limits_nm
) -> None:
    """Servo constraints (mjcf.servo_tendon_xml) as velocity motors for the next step: each rotor turns
    at its target velocity (rad/s) and its tendon's friction loss, the force the constraint may use
    to make the joint follow, is the force limit (N m; 0 removes the constraint: no motor torque)."""
    data.qvel[rotor_vadr] = speeds_rad_s
    model.tendon_frictionloss[tendons] = force_limits_nm


class World:
    """One MuJoCo model and data holding the ground and one walker; close() releases it."""

    def __init__(self, spec: WalkerSpec, physics: PhysicsConfig) -> None:
        self.spec = spec
        self.physics = physics
        self.model, self._structure = build_model(spec, physics)  # = MjModel.from_xml_string(to_mjcf(...))
        self.data = acquire_data(self._structure, self.model)
        m, d, h = self.model, self.data, physics.timestep_s
        self.ground = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, GROUND)
        for g in range(m.ngeom):
            if g != self.ground:
                solref, imp = contact_solref(physics, float(m.body_invweight0[m.geom_bodyid[g], 0]), h)
                m.geom_solref[g] = solref
                m.geom_solimp[g] = [imp, imp, 0.001, 0.5, 2.0]
        m.geom_solmix[self.ground] = 0.0  # the walker geom's solref/solimp govern every contact
        self.link_index = {
            lk.name: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, lk.name) for lk in spec.links
        }
        self.joint_index = {
            j.name: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, j.name) for j in spec.movable_joints
        }
        self.masses = np.array([spec.link(name).mass_kg for name in self.link_index])
        self.body_ids = list(self.link_index.values())
        mujoco.mj_forward(m, d)
        joints = spec.movable_joints
        dofs = [int(m.jnt_dofadr[self.joint_index[j.name]]) for j in joints]
        self.start_inertias = {
            j.name: 1.0 / inv for j, inv in zip(joints, inverse_mass_diagonal(m, d, dofs), strict=True)
        }
        self.stiff: dict[str, bool] = {}
        for j, dof in zip(joints, dofs, strict=True):
            if isinstance(j.controller, Compliance):
                m.dof_damping[dof], self.stiff[j.name] = compliant_damping(
                    j.controller, self.start_inertias[j.name], h
                )
        self.actuated = [j for j in joints if isinstance(j.controller, Oscillator)]
        act = [self.joint_index[j.name] for j in self.actuated]
        rotors = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, ROTOR + j.name) for j in self.actuated]
        self.servo_qadr = np.array([int(m.jnt_qposadr[i]) for i in act], dtype=int)
        self.servo_vadr = np.array([int(m.jnt_dofadr[i]) for i in act], dtype=int)
        self.rotor_vadr = np.array([int(m.jnt_dofadr[i]) for i in rotors], dtype=int)
        self.servo_tendons = np.array(
            [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_TENDON, SERVO + j.name) for j in self.actuated],
            dtype=int,
        )
        self.root_body = self.link_index[spec.root.name]
        self.servo_kv = physics.oscillator_velocity_gain
        self.servo_kp_h = physics.oscillator_position_gain / h  # 1/s
        self.servo_tau = np.zeros(len(self.actuated))  # N m: the servo torques of the last step

    def servo_plan(self, t_s: np.ndarray) -> np.ndarray:
        """kv v*(t) + kp q*(t) / h (rad/s) of the oscillators at the step-end times t_s: (len(t_s), n)."""
        t = np.asarray(t_s, dtype=float)[:, None]
        amp = np.array([j.controller.amplitude_rad for j in self.actuated])
        omega = np.array([2.0 * math.pi / j.controller.cycle_s for j in self.actuated])
        phase = np.array([j.controller.phase_rad for j in self.actuated])
        arg = omega * t + phase
        return self.servo_kv * amp * omega * np.cos(arg) + self.servo_kp_h * amp * np.sin(arg)

    def set_servo(self, plan_row: np.ndarray) -> None:
        """Before a step: rotor velocities = the servo targets v + kv (v* - v) + kp (q* - q) / h."""
        d = self.data
        target = plan_row - self.servo_kp_h * d.qpos[self.servo_qadr]
        if self.servo_kv != 1.0:
            target += (1.0 - self.servo_kv) * d.qvel[self.servo_vadr]
        d.qvel[self.rotor_vadr] = target

    def set_velocity_motors(self, speeds_rad_s, force_limits_nm) -> None:
        """Before a step: drive the oscillator joints as pybullet's VELOCITY_CONTROL motors do (the RC
        servo model, servo_model.ServoJoints.commands): target velocities with at most those forces."""
        apply_velocity_motors(
            self.model, self.data, self.rotor_vadr, self.servo_tendons, speeds_rad_s, force_limits_nm
        )

    def servo_torques(self) -> np.ndarray:
        """The servo torques (N m) of the oscillators during the last mj_step (read before any mj_forward)."""
        return -self.data.qfrc_constraint[self.rotor_vadr]

    def joint_states(self, indices: list[int]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Angles (rad), velocities (rad/s) and torques (N m: servo plus spring-damper) of joints."""
        m, d = self.model, self.data
        qadr = [int(m.jnt_qposadr[i]) for i in indices]
        vadr = [int(m.jnt_dofadr[i]) for i in indices]
        tau = np.array(d.qfrc_passive[vadr])
        servo = dict(zip(self.servo_vadr.tolist(), self.servo_tau.tolist(), strict=True))
        tau += np.array([servo.get(v, 0.0) for v in vadr])
        return d.qpos[qadr].copy(), d.qvel[vadr].copy(), tau

    def link_com_positions(self) -> np.ndarray:
        """World centre-of-mass position of every link (root first), shape (n_links, 3), in m."""
        return self.data.xipos[self.body_ids].copy()

    def link_frame_poses(self) -> dict[str, tuple[tuple[float, ...], tuple[float, ...]]]:
        """World pose (xyz m, quaternion xyzw) of every URDF link frame (= MuJoCo body frame)."""
        d = self.data
        out = {}
        for name, b in self.link_index.items():
            w, x, y, z = (float(v) for v in d.xquat[b])
            out[name] = (tuple(float(v) for v in d.xpos[b]), (x, y, z, w))
        return out

    def effective_inertias(self, indices: list[int]) -> list[float]:
        """Effective inertia (kg m^2) of each given joint in the current pose: 1 / (M^-1)_jj."""
        dofs = [int(self.model.jnt_dofadr[i]) for i in indices]
        return [1.0 / v for v in inverse_mass_diagonal(self.model, self.data, dofs)]

    def com(self) -> np.ndarray:
        """Whole-body centre of gravity (m)."""
        return self.masses @ self.link_com_positions() / self.masses.sum()

    def trunk_touches_ground(self) -> bool:
        """True if a trunk link (WalkerSpec.trunk_links) is in contact with the ground now."""
        trunk = {self.link_index[n] for n in self.spec.trunk_links}
        m, d = self.model, self.data
        for i in range(d.ncon):
            g1, g2 = int(d.contact.geom1[i]), int(d.contact.geom2[i])
            other = g2 if g1 == self.ground else g1 if g2 == self.ground else -1
            if other >= 0 and int(m.geom_bodyid[other]) in trunk:
                return True
        return False

    def step(self) -> None:
        """Advance one time step."""
        mujoco.mj_step(self.model, self.data)

    def close(self) -> None:
        """Hand the MjData back for the next world of this structure (idempotent); the world is
        unusable afterwards."""
        if self.data is not None:
            release_data(self._structure, self.data)
            self.data = None
