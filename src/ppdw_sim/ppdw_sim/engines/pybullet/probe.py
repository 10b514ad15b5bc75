"""The probe damper in pybullet (``physics.compliant_damper: probe``, actuation/joint_model.py).

Before each step of an episode with n compliant joints, the world is stepped n + 1 times and put
back each time, everything but the compliant joints as the step will have it (servo and oscillator
commands, the push, the resolved springs' explicit torques):

1. with every damper off (brakes at force 0, stiff springs off): the free velocities v_free;
2. for each compliant joint j, also a small test torque tau_j on joint j
   (CompliantJoints.probe_torques): column j of the response S = (v - v_free) / tau_j, the
   velocity change of every compliant joint per N m on j, the body's inertia behind it included
   (the ground under a foot, the servos holding the other joints, the legs' closed loop through
   the ground).

CompliantJoints.implicit_commands then solves tau = -(K' q + D v+), v+ = v_free + S tau, and the
step runs with brakes (a stiff joint: a motor toward v+) limited to |tau|. A probe that ignores
the constraints (h / I on the diagonal, or the compliant block of M^-1) slips more than the
previous-step brake on evolved walkers: their legs are coupled through the ground (docs/model.md
has the numbers).

Putting the state back (resetJointState, resetBasePositionAndOrientation, resetBaseVelocity) leaves
the next step what it would have been to rounding (a null probe changes an episode's results in
the 14th digit, measured); pybullet's saveState / restoreState restore it bit for bit, but saveState
costs about ten steps. Deterministic either way: the same calls in the same order in any process.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pybullet as pb

from ppdw_sim.actuation.joint_model import CompliantJoints
from ppdw_sim.engines.pybullet.world import apply_compliant


class WorldRewind:
    """Remember a multibody's state and put it back (base pose and velocity, joint angles and speeds)."""

    def __init__(self, client: int, body: int, joint_indices: list[int]) -> None:
        self.client, self.body, self.joints = client, body, list(joint_indices)
        self._joints: list[tuple[float, float]] = []
        self._base: tuple = ()

    def mark(self) -> None:
        """Remember the current state."""
        c, b = self.client, self.body
        self._joints = [s[:2] for s in pb.getJointStates(b, self.joints, physicsClientId=c)]
        self._base = (
            *pb.getBasePositionAndOrientation(b, physicsClientId=c),
            *pb.getBaseVelocity(b, physicsClientId=c),
        )

    def rewind(self) -> None:
        """Put the remembered state back."""
        c, b = self.client, self.body
        for i, (q, v) in zip(self.joints, self._joints, strict=True):
            pb.resetJointState(b, i, q, v, physicsClientId=c)
        pos, orn, lin, ang = self._base
        pb.resetBasePositionAndOrientation(b, pos, orn, physicsClientId=c)
        pb.resetBaseVelocity(b, lin, ang, physicsClientId=c)


class ProbeDamper:
    """The probe damper of one episode's (or rig's) compliant joints (module doc)."""

    def __init__(
        self,
        client: int,
        body: int,
        movable_indices: list[int],
        compliant_indices: list[int],
        joints: CompliantJoints,
    ) -> None:
        self.client, self.body, self.idx, self.joints = client, body, list(compliant_indices), joints
        self.rewind = WorldRewind(client, body, movable_indices)
        self._off = [0.0] * len(self.idx)

    def _probe(self, torques: list[float], before_step: Callable[[], None]) -> np.ndarray:
        """Step with these explicit compliant torques and every compliant motor off; the compliant
        joints' velocities (rad/s) at its end; the state put back."""
        c, b = self.client, self.body
        apply_compliant(c, b, self.idx, torques, self._off, self._off)
        before_step()
        pb.stepSimulation(physicsClientId=c)
        v = np.array([s[1] for s in pb.getJointStates(b, self.idx, physicsClientId=c)])
        self.rewind.rewind()
        return v

    def commands(
        self, angle_rad: list[float], before_step: Callable[[], None]
    ) -> tuple[list[float], list[float], list[float]]:
        """This step's compliant commands (explicit torques N m, motor targets rad/s, motor limits N m);
        before_step applies, before each probe step, what pybullet clears after every step (the push)."""
        self.rewind.mark()
        spring = self.joints.spring_torques(angle_rad)
        v_free = self._probe(spring, before_step)
        test = self.joints.probe_torques(angle_rad, v_free.tolist())
        response = np.empty((len(self.idx), len(self.idx)))
        for j, tau in enumerate(test):
            torques = list(spring)
            torques[j] += tau
            response[:, j] = (self._probe(torques, before_step) - v_free) / tau
        return self.joints.implicit_commands(angle_rad, v_free.tolist(), response)
