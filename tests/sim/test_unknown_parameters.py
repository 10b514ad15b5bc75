"""Parameters a node does not declare are refused (ppdw_sim.nodes.parameters).

The name matching is pure (no ROS); the mixin is checked on an rclpy node in this process; every
installed node executable refuses a misspelled ``-p`` at start-up with one line and a non-zero exit
before it does anything. (The sim node's refusal of a later ``set_parameters`` call is in
test_sim_node.py, the evolve node's start-up refusal in test_evolve_node.py.)
"""

from __future__ import annotations

import subprocess

import pytest
from conftest import executable
from ppdw_sim.nodes.parameters import (
    StrictParameters,
    UnknownParameterError,
    nearest_name,
    unknown_parameters_line,
)

DECLARED = ["config", "generations", "population", "seeds", "torso.center_us", "use_sim_time"]


def test_all_declared_gives_none():
    assert unknown_parameters_line(["config", "seeds"], DECLARED, "evolve") is None
    assert unknown_parameters_line([], DECLARED) is None


def test_a_typo_is_named_with_its_nearest_name():
    line = unknown_parameters_line(["generatons"], DECLARED, "evolve")
    assert line == "evolve: unknown parameter 'generatons' (did you mean 'generations'?)"
    assert nearest_name("torso.centre_us", DECLARED) == "torso.center_us"


def test_several_unknown_and_one_without_a_near_name_lists_the_valid_ones():
    line = unknown_parameters_line(["xyzzy", "popluation", "config"], DECLARED, "evolve")
    assert line == (
        "evolve: unknown parameters 'popluation' (did you mean 'population'?), 'xyzzy'; "
        "valid: config, generations, population, seeds, torso.center_us"
    )  # rclpy's own automatic parameters are valid but not offered
    assert "\n" not in line


def test_the_mixin_refuses_at_start_up_and_in_set_parameters():
    import rclpy
    from rclpy.context import Context
    from rclpy.node import Node
    from rclpy.parameter import Parameter

    class Probe(StrictParameters, Node):
        def __init__(self, context):
            super().__init__("strict_probe", context=context)
            self.declare_parameter("genome", [0.0])
            self.declare_parameter("queue", 1)

    ctx = Context()
    rclpy.init(context=ctx, args=["probe", "--ros-args", "-p", "queu:=2", "-p", "queue:=3"])
    try:
        node = Probe(ctx)
        with pytest.raises(
            UnknownParameterError,
            match=r"^unknown parameter 'queu' \(did you mean 'queue'\?\)$",
        ):
            node.refuse_unknown_overrides()
        assert node.get_parameter("queue").value == 3  # declared names still take their overrides
        result = node.set_parameters_atomically([Parameter("genom", value=[1.0])])
        assert not result.successful and "'genom' (did you mean 'genome'?)" in result.reason
        (result,) = node.set_parameters([Parameter("genom", value=[1.0])])
        assert not result.successful and "did you mean 'genome'" in result.reason
        assert node.set_parameters_atomically([Parameter("queue", value=5)]).successful
        assert node.get_parameter("queue").value == 5
        node.destroy_node()
    finally:
        rclpy.shutdown(context=ctx)


def empty_mcap(path):
    from ppdw_evolve.mcap.recorder import Recorder

    Recorder(path).close()
    return path


NODES = [  # package, executable, arguments before --ros-args, typo, its nearest name, exit status
    ("ppdw_sim", "sim", [], "confg:=configs/demo.yaml", "config", 2),
    ("ppdw_evolve", "record", [], "outptu:=x.mcap", "output", 2),
    ("ppdw_evolve", "play", ["log.mcap"], "rat:=2.0", "rate", 2),
    ("ppdw_servo_bridge", "bridge", [], "prtocol:=ssc32", "protocol", 1),
    ("ppdw_servo_bridge", "bridge", [], "torso.chanel:=3", "torso.channel", 1),
    ("ppdw_servo_bridge", "gait_player", [], "genme:=configs/gait_torso.json", "genome", 1),
]


@pytest.mark.timeout(120)
@pytest.mark.parametrize("pkg,exe,args,typo,near,status", NODES, ids=[f"{n[1]}-{n[4]}" for n in NODES])
def test_installed_nodes_refuse_a_typo_at_start_up(tmp_path, pkg, exe, args, typo, near, status):
    if exe == "play":
        empty_mcap(tmp_path / "log.mcap")
    before = sorted(p.name for p in tmp_path.iterdir())
    cmd = [str(executable(pkg, exe)), *args, "--ros-args", "-p", typo]
    proc = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=90)
    out = proc.stdout + proc.stderr
    assert proc.returncode == status, out
    name = typo.split(":=")[0]
    lines = [x for x in out.splitlines() if "unknown parameter" in x]
    assert len(lines) == 1 and f"'{name}' (did you mean '{near}'?)" in lines[0], out
    assert "Traceback" not in out
    assert sorted(p.name for p in tmp_path.iterdir()) == before  # nothing written
