"""The pybullet world of section 2.1: ground, contacts, one walker, and stepping.

Every episode starts from an empty world (resetSimulation, then every engine parameter set again),
so an evaluation is independent of what ran before: bit-identical results in any process and any
order. DIRECT clients are reused from a small per-process pool: connecting, and building the
first ground plane in a new client, cost ~25 ms each (as much as 100 steps of a walker). Ground contact is a spring-damper
(contactStiffness / contactDamping on the plane and the walker), friction 1.0, gravity 9.8, and
time step 0.01 s, as configured. physics.pybullet_contact says which walker links get them:
the root link only (the default: pybullet drops the other links' changeDynamics call, see
set_every_link_contact) or every link (the converged kit configs).
"""

from __future__ import annotations

import os
import tempfile

import numpy as np
import pybullet as pb

from ppdw_sim.description.body import WalkerSpec
from ppdw_sim.description.urdf import to_urdf
from ppdw_sim.experiment.config import PhysicsConfig

MAX_JOINT_VELOCITY_RAD_S = 1000.0  # pybullet clamps joint speed (default 100); a clamp that is hit
# changes momentum non-physically (a flailing walker could "fly"), so it is set out of reach.


def effective_inertias(client: int, body: int, indices: list[int]) -> list[float]:
    """1 / (M^-1)_jj (kg m^2) for the given joint indices of a multibody in its current pose."""
    n = pb.getNumJoints(body, physicsClientId=client)
    dofs = [i for i in range(n) if pb.getJointInfo(body, i, physicsClientId=client)[2] != pb.JOINT_FIXED]
    q = [s[0] for s in pb.getJointStates(body, dofs, physicsClientId=client)] if dofs else []
    mass = np.array(pb.calculateMassMatrix(body, q, physicsClientId=client), dtype=float)
    inverse = np.linalg.inv(mass)
    offset = mass.shape[0] - len(dofs)  # 6 base rows for a floating base, 0 for a fixed one
    return [float(1.0 / inverse[offset + dofs.index(i), offset + dofs.index(i)]) for i in indices]


def configure_engine(client: int, timestep_s: float, solver_iterations: int, gravity_m_s2: float) -> None:
    """Gravity (m/s^2, along -z) and the solver settings every ppdw world uses."""
    pb.setGravity(0.0, 0.0, -gravity_m_s2, physicsClientId=client)
    pb.setPhysicsEngineParameter(
        fixedTimeStep=timestep_s,
        numSolverIterations=solver_iterations,
        numSubSteps=0,
        deterministicOverlappingPairs=1,
        physicsClientId=client,
    )


def set_every_link_contact(
    client: int, body: int, plane: int, num_joints: int, physics: PhysicsConfig
) -> None:
    """physics.pybullet_contact: every_link. pybullet's changeDynamics silently drops a call on a link
    (index >= 0) that also sets linearDamping / angularDamping / maxJointVelocity (base-level
    settings), so World's own call reaches the root link only. This sets friction and the contact
    spring-damper on every link in a call of its own, and ground friction 1.0: Bullet multiplies the
    two frictions (btManifoldResult::calculateCombinedFriction), so each contact has `friction`
    (MuJoCo's, which takes the larger geom friction), springs K in series (K/2) and dampers C in
    parallel (2 C), as engines/mujoco/world.py models it."""
    for link in range(-1, num_joints):
        pb.changeDynamics(
            body,
            link,
            lateralFriction=physics.friction,
            contactStiffness=physics.contact_stiffness_n_m,
            contactDamping=physics.contact_damping_n_s_m,
            physicsClientId=client,
        )
    pb.changeDynamics(plane, -1, lateralFriction=1.0, physicsClientId=client)


def load_urdf_text(client: int, urdf: str, **load_options) -> int:
    """Load URDF text (through a temporary file) with inertias from the file; returns the body id."""
    fd, path = tempfile.mkstemp(suffix=".urdf", prefix="ppdw_")
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(urdf)
        return pb.loadURDF(path, flags=pb.URDF_USE_INERTIA_FROM_FILE, physicsClientId=client, **load_options)
    finally:
        os.unlink(path)


def apply_compliant(
    client: int,
    body: int,
    indices: list[int],
    torques: list[float],
    targets: list[float],
    limits: list[float],
) -> None:
    """Send one step's compliant-joint commands (joint_model.CompliantJoints.commands) to pybullet."""
    pb.setJointMotorControlArray(body, indices, pb.TORQUE_CONTROL, forces=torques, physicsClientId=client)
    pb.setJointMotorControlArray(
        body, indices, pb.VELOCITY_CONTROL, targetVelocities=targets, forces=limits, physicsClientId=client
    )


_POOL_SIZE = 4
_idle_clients: list[int] = []


def _acquire_client() -> int:
    """A connected DIRECT client: an idle one from the pool, else a new connection."""
    while _idle_clients:
        client = _idle_clients.pop()
        if pb.isConnected(physicsClientId=client):
            return client
    return pb.connect(pb.DIRECT)


def _release_client(client: int) -> None:
    """Empty the client's world and keep it for the next World (disconnect beyond the pool size)."""
    try:
        if len(_idle_clients) < _POOL_SIZE:
            pb.resetSimulation(physicsClientId=client)
            _idle_clients.append(client)
        else:
            pb.disconnect(physicsClientId=client)
    except pb.error:
        pass


class World:
    """One pybullet client holding the ground and one walker; close() releases it."""

    def __init__(self, spec: WalkerSpec, physics: PhysicsConfig, renderable: bool = False) -> None:
        self.spec = spec
        self.physics = physics
        self.client = _acquire_client()
        try:
            self._build(renderable)
        except Exception:
            self.close()
            raise

    def _build(self, renderable: bool) -> None:
        c, ph = self.client, self.physics
        pb.resetSimulation(physicsClientId=c)
        configure_engine(c, ph.timestep_s, ph.solver_iterations, ph.gravity_m_s2)
        plane_shape = pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=c)
        plane_visual = -1
        if renderable:
            plane_visual = pb.createVisualShape(
                pb.GEOM_BOX, halfExtents=[50, 50, 0.001], rgbaColor=[0.82, 0.86, 0.8, 1], physicsClientId=c
            )
        # Slope: the ground rises along +x by slope_rad.
        orn = pb.getQuaternionFromEuler([0.0, -ph.slope_rad, 0.0])
        self.plane = pb.createMultiBody(0, plane_shape, plane_visual, [0, 0, 0], orn, physicsClientId=c)
        root = self.spec.frame_origin(self.spec.root.name)
        base = [float(root[0]), float(root[1]), float(root[2])]
        self.body = load_urdf_text(c, to_urdf(self.spec), basePosition=base)
        n = pb.getNumJoints(self.body, physicsClientId=c)
        self.joint_index: dict[str, int] = {}
        self.link_index: dict[str, int] = {self.spec.root.name: -1}
        for i in range(n):
            info = pb.getJointInfo(self.body, i, physicsClientId=c)
            self.link_index[info[12].decode()] = i
            if info[2] == pb.JOINT_REVOLUTE:
                self.joint_index[info[1].decode()] = i
        for link in [-1, *range(n)]:
            pb.changeDynamics(
                self.body,
                link,
                lateralFriction=ph.friction,
                contactStiffness=ph.contact_stiffness_n_m,
                contactDamping=ph.contact_damping_n_s_m,
                linearDamping=0.0,
                angularDamping=0.0,
                maxJointVelocity=MAX_JOINT_VELOCITY_RAD_S,
                physicsClientId=c,
            )
        pb.changeDynamics(
            self.plane,
            -1,
            lateralFriction=ph.friction,
            contactStiffness=ph.contact_stiffness_n_m,
            contactDamping=ph.contact_damping_n_s_m,
            physicsClientId=c,
        )
        if ph.pybullet_contact == "every_link":
            set_every_link_contact(c, self.body, self.plane, n, ph)
        movable = list(self.joint_index.values())
        # Free every revolute joint of pybullet's default velocity motor; controllers take over.
        pb.setJointMotorControlArray(
            self.body, movable, pb.VELOCITY_CONTROL, forces=[0.0] * len(movable), physicsClientId=c
        )
        self.masses = np.array([self.spec.link(name).mass_kg for name in self.link_index])
        self.link_ids = [i for i in self.link_index.values() if i >= 0]
        self.trunk_link_ids = frozenset(self.link_index[name] for name in self.spec.trunk_links)

    def joint_states(self, indices: list[int]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Angles (rad), velocities (rad/s) and applied motor torques (N m) of the given joints."""
        states = pb.getJointStates(self.body, indices, physicsClientId=self.client)
        q = np.array([s[0] for s in states])
        dq = np.array([s[1] for s in states])
        tau = np.array([s[3] for s in states])
        return q, dq, tau

    def link_com_positions(self) -> np.ndarray:
        """World centre-of-mass position of every link (root first), shape (n_links, 3), in m."""
        base = pb.getBasePositionAndOrientation(self.body, physicsClientId=self.client)[0]
        states = pb.getLinkStates(self.body, self.link_ids, physicsClientId=self.client)
        return np.array([base, *[s[0] for s in states]])

    def link_frame_poses(self) -> dict[str, tuple[tuple[float, ...], tuple[float, ...]]]:
        """World pose (xyz m, quaternion xyzw) of every URDF link frame."""
        c = self.client
        pos, orn = pb.getBasePositionAndOrientation(self.body, physicsClientId=c)
        # The base pose pybullet reports is the inertial frame; convert to the URDF link frame.
        inv_pos, inv_orn = pb.invertTransform(*pb.getDynamicsInfo(self.body, -1, physicsClientId=c)[3:5])
        root_pos, root_orn = pb.multiplyTransforms(pos, orn, inv_pos, inv_orn)
        out = {self.spec.root.name: (tuple(root_pos), tuple(root_orn))}
        states = pb.getLinkStates(self.body, self.link_ids, physicsClientId=c)
        names = [n for n, i in self.link_index.items() if i >= 0]
        for name, s in zip(names, states, strict=True):
            out[name] = (tuple(s[4]), tuple(s[5]))
        return out

    def set_pose(
        self, root_frame: tuple[tuple[float, ...], tuple[float, ...]], angles_rad: dict[str, float]
    ) -> None:
        """Place the walker (no dynamics): the root link frame's world pose (xyz m, quaternion xyzw)
        and each named joint's angle; every link frame follows by forward kinematics (used to draw
        poses another engine computed)."""
        c = self.client
        inertial_pos, inertial_orn = pb.getDynamicsInfo(self.body, -1, physicsClientId=c)[3:5]
        pos, orn = pb.multiplyTransforms(*root_frame, inertial_pos, inertial_orn)
        pb.resetBasePositionAndOrientation(self.body, pos, orn, physicsClientId=c)
        for name, q in angles_rad.items():
            pb.resetJointState(self.body, self.joint_index[name], float(q), physicsClientId=c)

    def effective_inertias(self, indices: list[int]) -> list[float]:
        """Effective inertia (kg m^2) of each given joint in the current pose: 1 / (M^-1)_jj.

        M is the whole walker's mass matrix (floating base included), so this is the inertia the
        joint's own torque accelerates with every other joint free: the smallest it can show.
        """
        return effective_inertias(self.client, self.body, indices)

    def com(self) -> np.ndarray:
        """Whole-body centre of gravity (m)."""
        return self.masses @ self.link_com_positions() / self.masses.sum()

    def trunk_touches_ground(self) -> bool:
        """True if a trunk link (WalkerSpec.trunk_links) is in contact with the ground now."""
        contacts = pb.getContactPoints(self.body, self.plane, physicsClientId=self.client)
        return any(pt[3] in self.trunk_link_ids for pt in contacts)

    def step(self) -> None:
        """Advance one time step."""
        pb.stepSimulation(physicsClientId=self.client)

    def close(self) -> None:
        """Release the client (idempotent): its world is emptied and the client pooled."""
        if self.client is not None and self.client >= 0:
            _release_client(self.client)
        self.client = -1
