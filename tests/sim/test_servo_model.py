"""The RC servo model against physics (issue 11): a DC motor's torque-speed line, its position loop.

A lever on a fixed base (no gravity) driven by servo_model.ServoJoints exactly as the episode drives
the torso joint, in both engines: in pybullet a velocity motor with the model's target and force
limit, in MuJoCo the walker's servo constraint (mjcf.servo_rotor_xml / servo_tendon_xml) set by
mujoco_world.apply_velocity_motors; loaded by a constant joint torque: the steady speed is the line
w0 (1 - L / tau_s), a load above the stall torque back-drives it, a small step settles with the
loop's time constant; then the bottle walker's episode: its torso joint never gets more than the
stall torque nor runs faster than no-load speed, where an ideal motor with the same gait does.
"""

from __future__ import annotations

import copy
import math
from pathlib import Path

import mujoco
import numpy as np
import pybullet as pb
import pytest
import yaml
from ppdw_sim.actuation.servo_model import ServoJoints, ServoLimits
from ppdw_sim.description import genome as G
from ppdw_sim.description.families import decode_for
from ppdw_sim.engines.mujoco.mjcf import ROTOR, SERVO, servo_rotor_xml, servo_tendon_xml
from ppdw_sim.engines.mujoco.world import apply_velocity_motors
from ppdw_sim.engines.pybullet.world import configure_engine, load_urdf_text
from ppdw_sim.experiment.config import config_from_dict, load_config
from ppdw_sim.simulation import Episode

pytestmark = pytest.mark.timeout(300)

REPO = Path(__file__).resolve().parents[2]
DT = 0.01
MG996R = ServoLimits(
    stall_torque_nm=0.922,
    no_load_speed_rad_s=6.16,
    response_time_s=0.03,
    deadband_rad=0.0079,
    pulse_period_s=0.02,
)

LEVER = """<robot name="lever">
 <link name="base"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
 <link name="arm"><inertial><mass value="0.1"/>
  <inertia ixx="{i}" iyy="1e-3" izz="1e-3" ixy="0" ixz="0" iyz="0"/></inertial></link>
 <joint name="servo" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="1 0 0"/>
  <limit lower="-1000" upper="1000" effort="1000" velocity="1000"/></joint>
</robot>"""


LEVER_MJCF = """<mujoco model="lever">
 <option timestep="{h!r}" gravity="0 0 0" integrator="implicitfast"/>
 <worldbody>
  <body name="arm"><joint name="servo" type="hinge" axis="1 0 0"/>
   <inertial pos="0 0 0" mass="0.1" diaginertia="{i!r} 1e-3 1e-3"/></body>
  {rotor}
 </worldbody>
 <tendon>{tendon}</tendon>
</mujoco>"""


def run_lever(inertia, load_nm, target_rad, seconds, model_inertia=None, limits=MG996R, engine="pybullet"):
    """(t, q, dq, motor torque) of the lever under a constant load torque, servo toward target."""
    if engine == "mujoco":
        return run_lever_mujoco(inertia, load_nm, target_rad, seconds, model_inertia, limits)
    client = pb.connect(pb.DIRECT)
    try:
        configure_engine(client, DT, 50, 0.0)
        body = load_urdf_text(client, LEVER.format(i=inertia), useFixedBase=True)
        pb.changeDynamics(
            body, 0, linearDamping=0, angularDamping=0, maxJointVelocity=1000, physicsClientId=client
        )
        pb.setJointMotorControl2(body, 0, pb.VELOCITY_CONTROL, force=0.0, physicsClientId=client)
        servo = ServoJoints(limits, [model_inertia or inertia], DT)
        q, v, tau, rows = 0.0, 0.0, 0.0, []
        for k in range(1, int(round(seconds / DT)) + 1):
            speeds, caps = servo.commands([target_rad], [q], [v], [tau])
            pb.setJointMotorControlArray(
                body, [0], pb.TORQUE_CONTROL, forces=[load_nm], physicsClientId=client
            )
            pb.setJointMotorControlArray(
                body, [0], pb.VELOCITY_CONTROL, targetVelocities=speeds, forces=caps, physicsClientId=client
            )
            pb.stepSimulation(physicsClientId=client)
            q, v, _, tau = pb.getJointState(body, 0, physicsClientId=client)
            rows.append((k * DT, q, v, tau))
        return np.array(rows)
    finally:
        pb.disconnect(client)


def run_lever_mujoco(inertia, load_nm, target_rad, seconds, model_inertia, limits):
    """run_lever in MuJoCo: the walkers' servo constraint, torque = -qfrc_constraint of the rotor."""
    xml = LEVER_MJCF.format(
        h=DT, i=inertia, rotor=servo_rotor_xml("servo"), tendon=servo_tendon_xml("servo", 1.0, DT)
    )
    m = mujoco.MjModel.from_xml_string(xml)
    d = mujoco.MjData(m)
    servo = ServoJoints(limits, [model_inertia or inertia], DT)
    hinge = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "servo")
    qa, va = int(m.jnt_qposadr[hinge]), int(m.jnt_dofadr[hinge])
    rotor = [int(m.jnt_dofadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, ROTOR + "servo")])]
    tendon = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_TENDON, SERVO + "servo")]
    tau, rows = 0.0, []
    for k in range(1, int(round(seconds / DT)) + 1):
        speeds, caps = servo.commands([target_rad], [float(d.qpos[qa])], [float(d.qvel[va])], [tau])
        apply_velocity_motors(m, d, rotor, tendon, speeds, caps)
        d.qfrc_applied[va] = load_nm
        mujoco.mj_step(m, d)
        tau = float(-d.qfrc_constraint[rotor[0]])
        rows.append((k * DT, float(d.qpos[qa]), float(d.qvel[va]), tau))
    return np.array(rows)


ENGINES = pytest.mark.parametrize("engine", ["pybullet", "mujoco"])


@pytest.mark.parametrize("share", [0.0, 0.25, 0.5, 0.75])
@pytest.mark.parametrize("inertia", [2e-4, 2e-3])
@ENGINES
def test_steady_speed_under_load_is_on_the_torque_speed_line(share, inertia, engine):
    """Load L = share x stall against the motion: the servo runs at w0 (1 - L / tau_s)."""
    rows = run_lever(inertia, -share * MG996R.stall_torque_nm, 1000.0, 1.5, engine=engine)
    expected = MG996R.no_load_speed_rad_s * (1.0 - share)
    assert rows[-1, 2] == pytest.approx(expected, rel=5e-3, abs=1e-3)
    assert np.abs(rows[-20:, 2] - expected).max() < 0.01 * MG996R.no_load_speed_rad_s  # steady, no chatter
    assert np.abs(rows[:, 3]).max() <= MG996R.stall_torque_nm * (1 + 1e-9)


@ENGINES
def test_the_line_holds_when_the_models_inertia_is_off(engine):
    """The effective inertia only shapes transients: half or twice the true one, same steady speed."""
    for model in (1e-3, 4e-3):
        rows = run_lever(2e-3, -0.5 * MG996R.stall_torque_nm, 1000.0, 1.5, model_inertia=model, engine=engine)
        assert rows[-1, 2] == pytest.approx(0.5 * MG996R.no_load_speed_rad_s, rel=5e-3)


@ENGINES
def test_a_load_above_stall_back_drives_the_servo(engine):
    rows = run_lever(2e-3, -1.2 * MG996R.stall_torque_nm, 1000.0, 1.0, engine=engine)
    assert rows[-1, 2] < -0.1  # turning backwards
    assert rows[-1, 3] == pytest.approx(MG996R.stall_torque_nm, rel=1e-6)  # pushing with all it has


@ENGINES
def test_small_step_settles_with_the_loop_time_constant(engine):
    """Error / response_time as target speed: q_n = q* (1 - (1 - h / T)^n) for a light lever."""
    target = 0.05  # rad: 0.05 / 0.03 s = 1.7 rad/s, below the no-load speed
    rows = run_lever(1e-4, 0.0, target, 0.3, engine=engine)
    ratio = 1.0 - DT / MG996R.response_time_s
    for n in (1, 2, 3, 6):
        expected = target * (1.0 - ratio**n)
        if target - expected > MG996R.deadband_rad:
            assert rows[n - 1, 1] == pytest.approx(expected, rel=2e-3)
    assert abs(rows[-1, 1] - target) <= MG996R.deadband_rad + 1e-9  # settles inside the deadband


@ENGINES
def test_inside_the_deadband_the_servo_holds(engine):
    rows = run_lever(1e-3, 0.0, 0.5 * MG996R.deadband_rad, 0.2, engine=engine)
    assert np.abs(rows[:, 1]).max() < 1e-6


def test_the_target_is_held_between_pulses():
    servo = ServoJoints(MG996R, [1e-3], DT)
    assert [servo.command_time_s(t) for t in (0.0, 0.01, 0.019, 0.02, 0.03, 0.05)] == pytest.approx(
        [0.0, 0.0, 0.0, 0.02, 0.02, 0.04]
    )
    assert MG996R.torque_line_nm(MG996R.no_load_speed_rad_s, 1.0) == 0.0
    assert MG996R.torque_line_nm(-3.0, 1.0) == MG996R.stall_torque_nm  # braking: capped at stall
    assert MG996R.target_speed_rad_s(10.0) == MG996R.no_load_speed_rad_s


def _episode_torso(config, loci):
    spec = decode_for(config, loci)
    k = [j.name for j in spec.movable_joints].index("torso")
    rows = []
    Episode(spec, config).run(on_frame=lambda t, w, q, dq, tau: rows.append((t, q[k], dq[k], tau[k])))
    return np.array(rows)


@ENGINES
def test_the_walkers_torso_joint_can_do_no_more_than_the_servo(engine):
    """A fast, wide gait (0.2 s cycle, 0.7 rad: 22 rad/s peak target speed) on the bottle biped."""
    config = load_config(REPO / "configs" / "bottle_ppdw.yaml").with_overrides(engine=engine)
    names = [g.name for g in G.gene_table(config.body)]
    loci = [0.0] * len(names)
    loci[names.index("torso.amplitude")], loci[names.index("cycle")] = 1.0, -1.0
    loci[names.index("hip.elasticity")] = 0.6
    servo = _episode_torso(config, loci)
    a = config.actuator
    assert np.abs(servo[:, 3]).max() <= a.stall_torque_nm * (1 + 1e-9)
    assert np.abs(servo[:, 2]).max() <= a.no_load_speed_rad_s * 1.05
    assert np.abs(servo[:, 1]).max() < a.amplitude_max_rad  # it cannot even reach the amplitude
    # the same gait on a motor 100 times stronger and faster: what the servo model takes away
    d = copy.deepcopy(yaml.safe_load((REPO / "configs" / "bottle_ppdw.yaml").read_text()))
    d["physics"]["engine"] = engine
    d["actuator"].update(
        stall_torque_nm=92.2, no_load_speed_rad_s=616.0, response_time_s=0.01, deadband_rad=0.0
    )
    strong = _episode_torso(config_from_dict(d), loci)
    assert np.abs(strong[:, 2]).max() > 2.0 * a.no_load_speed_rad_s
    assert np.abs(strong[:, 1]).max() > 0.9 * a.amplitude_max_rad
    assert math.isfinite(float(np.abs(strong[:, 3]).max()))
