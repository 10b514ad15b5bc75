"""The live view's walk loop: the best walker's replay at real time, looping, on a given clock."""

from __future__ import annotations

import sys

import pytest
from conftest import REPO

sys.path.insert(0, str(REPO / "src" / "ppdw_evolve"))

from ppdw_evolve.live.walk_loop import WalkLoop  # noqa: E402
from ppdw_evolve.mcap.run_recorder import walk_frames  # noqa: E402
from ppdw_sim.experiment.config import load_config  # noqa: E402

S = 1_000_000_000
START = 1_800_000_000 * S


@pytest.fixture(scope="module")
def walk():
    config = load_config(REPO / "configs" / "demo.yaml").with_overrides(duration_s=0.4)
    loci = [0.5, -0.2, 0.1, 0.3, -0.4, 0.6, -0.7, 0.8, 0.2, -0.1]
    return walk_frames(config, loci, 4)  # 25 Hz frames: t = 0, 0.04, ..., 0.4 s


def topics(messages) -> list[str]:
    return [m.topic for m in messages]


def test_frames_come_at_real_time_and_the_loop_restarts(walk):
    urdf, frames = walk
    loop = WalkLoop(urdf, frames, START, pause_s=0.5)
    first = loop.due(START)
    assert topics(first) == ["/replay/robot_description", "/replay/joint_states", "/replay/tf"]
    assert loop.next_due_ns() == START + round(frames[1].t_s * S)
    assert loop.due(START + round(frames[1].t_s * S) - 1) == []  # not before its time
    second = loop.due(START + round(frames[1].t_s * S))
    assert topics(second) == ["/replay/joint_states", "/replay/tf"]
    assert {m.log_ns for m in second} == {START + round(frames[1].t_s * S)}
    rest = loop.due(START + round(frames[-1].t_s * S))
    assert len(rest) == 2 * (len(frames) - 2)
    period = round((frames[-1].t_s + 0.5) * S)
    assert loop.next_due_ns() == START + period
    assert loop.due(START + period - 1) == []  # the pause after the last frame
    again = loop.due(START + period)
    assert topics(again)[0] == "/replay/robot_description" and loop.loops == 2
    assert [m.cdr for m in again[1:]] != [m.cdr for m in first[1:]]  # restamped (header stamps)
    assert [m.log_ns - START - period for m in again] == [m.log_ns - START for m in first]


def test_after_a_stall_the_walk_starts_over_instead_of_racing(walk):
    urdf, frames = walk
    loop = WalkLoop(urdf, frames, START, pause_s=0.0)
    loop.due(START + round(frames[-1].t_s * S))  # the whole first loop
    late = START + 100 * S
    out = loop.due(late)
    assert topics(out) == ["/replay/robot_description", "/replay/joint_states", "/replay/tf"]
    assert {m.log_ns for m in out} == {late}


def test_bad_input_is_refused(walk):
    urdf, frames = walk
    with pytest.raises(ValueError):
        WalkLoop(urdf, frames, START, pause_s=-1.0)
    with pytest.raises(ValueError):
        WalkLoop("<robot", frames, START)
