"""The live view's pure logic, on a given clock: the walk loop (a walker's replay at real time,
looping), the choice of walker (one seed at a time, a newer best only at a walk's end), the pacing
of bursts and the parameters a client sets."""

from __future__ import annotations

import sys

import pytest
from conftest import REPO

sys.path.insert(0, str(REPO / "src" / "ppdw_evolve"))

from ppdw_evolve.live.choice import WalkerChoice  # noqa: E402
from ppdw_evolve.live.controls import Controls  # noqa: E402
from ppdw_evolve.live.pacing import Pacer  # noqa: E402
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


def test_walked_and_loop_end_say_when_the_walk_on_screen_is_over(walk):
    urdf, frames = walk
    loop = WalkLoop(urdf, frames, START, pause_s=0.5)
    assert loop.description().topic == "/replay/robot_description" and loop.last_pose == []
    loop.due(START + round(frames[-2].t_s * S))
    assert not loop.walked()
    last = loop.due(START + round(frames[-1].t_s * S))
    assert loop.walked() and loop.loop_end_ns == START + round((frames[-1].t_s + 0.5) * S)
    assert loop.last_pose == last and topics(last) == ["/replay/joint_states", "/replay/tf"]
    loop.due(loop.loop_end_ns)  # the next loop starts: not walked any more
    assert not loop.walked() and loop.loops == 2


# -- which walker, when (live.choice) -----------------------------------------------------------


def offer(choice: WalkerChoice, seed: int, generation: int, fitness: float) -> None:
    choice.offer(seed, generation, fitness, [float(seed), float(generation)])


def test_a_newer_best_waits_for_the_walk_on_screen_to_end():
    choice = WalkerChoice([0, 1])
    assert choice.pick(walk_ended=True) is None  # nothing to show yet
    offer(choice, 0, 0, 1.0)
    first = choice.pick(walk_ended=True)
    assert first is not None and first.key == (0, 0) and choice.shown == first
    offer(choice, 0, 1, 2.0)
    assert choice.pick(walk_ended=False) is None  # mid-walk: keep walking
    assert choice.pick(walk_ended=False) is None
    second = choice.pick(walk_ended=True)
    assert second is not None and second.key == (0, 1)
    assert choice.pick(walk_ended=True) is None  # the same best again: nothing new to start
    offer(choice, 0, 1, 2.0)  # later generations offer the same best so far
    offer(choice, 0, 0, 5.0)  # an older generation's best never replaces a newer one
    assert choice.pick(walk_ended=True) is None


def test_follow_shows_the_runs_best_and_sticks_to_one_seed():
    choice = WalkerChoice([0, 1, 2])
    offer(choice, 1, 0, 1.0)
    offer(choice, 0, 0, 1.0)  # a tie: the lowest seed
    assert choice.pick(walk_ended=True).key == (0, 0)
    shown = []
    for g in range(1, 6):  # the seeds alternate, seed 1 leads from generation 3
        offer(choice, 0, g, 1.0 + 0.1 * g)
        offer(choice, 1, g, 1.0 + 0.2 * g if g >= 3 else 1.0)
        for ended in (False, False, True):
            picked = choice.pick(walk_ended=ended)
            if picked is not None:
                shown.append((picked.key, ended))
    assert all(ended for _, ended in shown)  # every switch at a walk's end
    assert [key for key, _ in shown] == [(0, 1), (0, 2), (1, 3), (1, 4), (1, 5)]
    offer(choice, 0, 6, 1.6)  # seed 0 ties seed 1's 1.6: the seed on screen stays
    offer(choice, 1, 6, 1.6)
    assert choice.pick(walk_ended=True).key == (1, 6)


def test_a_chosen_seed_shows_at_once_and_only_that_seed():
    choice = WalkerChoice([0, 1], live_seed=-1)
    offer(choice, 0, 0, 3.0)
    assert choice.pick(walk_ended=True).key == (0, 0)
    choice.select(1)  # seed 1 has no walker yet: seed 0's stays on screen
    assert choice.pick(walk_ended=False) is None and choice.shown.seed == 0
    offer(choice, 1, 0, 0.5)
    assert choice.pick(walk_ended=False).key == (1, 0)  # at once, mid-walk: the user asked
    offer(choice, 0, 1, 9.0)  # a far better seed 0 is not shown: one seed at a time
    offer(choice, 1, 1, 0.6)
    assert choice.pick(walk_ended=False) is None
    assert choice.pick(walk_ended=True).key == (1, 1)
    choice.select(-1)  # back to the run's best: at once
    assert choice.pick(walk_ended=False).key == (0, 1)
    choice.select(-1)  # choosing the same again changes nothing
    assert choice.pick(walk_ended=True) is None


def test_bad_choices_are_refused_with_the_valid_ones():
    with pytest.raises(ValueError, match=r"one of the run's seeds \[3, 4\], got 7"):
        WalkerChoice([3, 4], live_seed=7)
    choice = WalkerChoice([3, 4])
    assert choice.check(True) == "live_seed must be an integer, got True"
    assert choice.check(-2) is not None and choice.check(4) is None and choice.check(-1) is None
    with pytest.raises(ValueError):
        choice.select(0)
    assert choice.live_seed == -1
    offer(choice, 9, 0, 100.0)  # a seed outside the run is ignored
    assert choice.wanted() is None


# -- spreading bursts (live.pacing) ---------------------------------------------------------------

MS = 1_000_000


def test_a_burst_goes_out_at_the_pace_and_the_first_at_once():
    pacer: Pacer[int] = Pacer(interval_s=0.1, max_lag_s=3.0)
    assert pacer.next_due_ns() is None and pacer.due(0) == []
    pacer.push(range(5), START)
    assert pacer.due(START) == [0]
    assert pacer.next_due_ns() == START + 100 * MS
    assert pacer.due(START + 99 * MS) == []
    assert pacer.due(START + 100 * MS) == [1]
    assert pacer.due(START + 1000 * MS) == [2, 3]  # a late caller: no burst of everything lost
    assert pacer.drain() == [4] and len(pacer) == 0


def test_a_long_backlog_is_spread_over_the_max_lag():
    pacer: Pacer[int] = Pacer(interval_s=0.1, max_lag_s=2.0)
    pacer.push(range(100), START)  # 10 s at the pace: spread over 2 s instead
    sent, now = [], START
    while len(pacer):
        sent += pacer.due(now)
        now += 5 * MS
    assert sent == list(range(100))
    assert 1.9 * S <= now - START <= 2.2 * S


def test_pacer_refuses_bad_timings():
    with pytest.raises(ValueError):
        Pacer(interval_s=0.0)
    with pytest.raises(ValueError):
        Pacer(interval_s=1.0, max_lag_s=0.5)


# -- what a client sets (live.controls) ------------------------------------------------------------


def test_controls_set_a_valid_seed_and_refuse_the_rest():
    choice = WalkerChoice([0, 1])
    changes = []
    controls = Controls(choice.seeds, -1, choice.check, lambda: changes.append(1))
    assert controls.get([]) == {"live_seed": -1, "live_walker": "none yet", "seeds": [0, 1]}
    assert controls.set({"live_seed": 1.0}) == {"live_seed": 1} and changes == [1]  # a JSON 1.0 is 1
    assert controls.set({"live_seed": 1}) == {"live_seed": 1} and changes == [1]  # no change, no call
    assert controls.set({"live_seed": 5, "seeds": [9], "speed": 2}) == {"live_seed": 1, "seeds": [0, 1]}
    assert controls.take_refusals() == [
        "live_seed must be -1 (the run's best) or one of the run's seeds [0, 1], got 5",
        "seeds is read only",
        "no parameter 'speed'; the live view has live_seed, live_walker, seeds",
    ]
    assert controls.take_refusals() == []
    controls.set_walker("seed=1 generation=2 fitness=0.5")
    assert controls.get(["live_walker"]) == {"live_walker": "seed=1 generation=2 fitness=0.5"}
