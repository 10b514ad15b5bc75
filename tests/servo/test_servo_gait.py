"""Gait files and playback: trajectories come from ppdw_sim.description.control.Gait, mapped and ramped."""

from __future__ import annotations

import json
import math

import pytest
from ppdw_servo_bridge.gait.playback import Playback
from ppdw_servo_bridge.gait.source import gait_from_dict, load_gait
from ppdw_sim.description.control import Gait, Oscillator

pytestmark = pytest.mark.timeout(30)


def write(tmp_path, data, name="gait.json"):
    path = tmp_path / name
    path.write_text(json.dumps(data) if not isinstance(data, str) else data)
    return path


def test_single_joint_gait_file(tmp_path):
    gait = load_gait(
        write(tmp_path, {"joint": "torso", "amplitude_rad": 0.3, "cycle_s": 1.2, "phase_rad": 0.5})
    )
    assert gait == Gait({"torso": Oscillator(0.3, 1.2, 0.5)})


def test_oscillator_list_shares_and_overrides_the_cycle(tmp_path):
    data = {
        "name": "x",
        "cycle_s": 1.05,
        "oscillators": [
            {"joint": "lower_hip_l", "amplitude_rad": 0.2},
            {"joint": "lower_hip_r", "amplitude_rad": 0.2, "phase_rad": math.pi},
            {"joint": "knee_l", "amplitude_rad": 0.1, "cycle_s": 0.5},
        ],
    }
    gait = load_gait(write(tmp_path, data))
    assert gait.oscillators == {
        "lower_hip_l": Oscillator(0.2, 1.05, 0.0),
        "lower_hip_r": Oscillator(0.2, 1.05, math.pi),
        "knee_l": Oscillator(0.1, 0.5, 0.0),
    }


def test_shipped_gait_files_load():
    from conftest import REPO

    assert load_gait(REPO / "configs" / "gait_torso.json").joint_names == ["torso"]
    assert load_gait(REPO / "configs" / "gait_biped_hip.json").joint_names == ["lower_hip_l", "lower_hip_r"]


@pytest.mark.parametrize(
    "data, match",
    [
        ("{not json", "not valid JSON"),
        ("[1, 2]", "JSON object"),
        ({"foo": 1}, "neither a genome file"),
        ({"joint": "torso", "cycle_s": 1.0, "amplitude_rad": "big"}, "finite number"),
        ({"joint": "torso", "amplitude_rad": 0.3}, "cycle_s is missing"),
        ({"joint": "torso", "amplitude_rad": 0.3, "cycle_s": 0.0}, "cycle_s must be > 0"),
        ({"joint": "torso", "amplitude_rad": 2.0, "cycle_s": 1.0}, "pi/2"),
        ({"joint": "", "amplitude_rad": 0.3, "cycle_s": 1.0}, "joint"),
        ({"joint": "torso", "amplitude_rad": 0.3, "cycle_s": 1.0, "amp": 1}, "unknown keys"),
        ({"cycle_s": 1.0, "oscillators": []}, "non-empty"),
        ({"cycle_s": 1.0, "oscillators": [{"joint": "a", "amplitude_rad": 0.1}] * 2}, "twice"),
    ],
)
def test_bad_gait_files_raise_value_error(tmp_path, data, match):
    with pytest.raises(ValueError, match=match):
        load_gait(write(tmp_path, data))


def test_missing_gait_file(tmp_path):
    with pytest.raises(ValueError, match="cannot read"):
        load_gait(tmp_path / "nope.json")


def test_gait_from_dict_is_the_sim_controller():
    gait = gait_from_dict({"joint": "torso", "amplitude_rad": 0.3, "cycle_s": 1.0})
    assert gait.targets_rad(0.25) == {"torso": pytest.approx(0.3)}


def test_playback_samples_on_the_rate_grid_with_ramp_scale_and_mapping():
    gait = Gait({"torso": Oscillator(0.3, 1.0), "upper_hip": Oscillator(0.2, 1.0, 1.0)})
    pb = Playback(
        gait, rate_hz=50.0, amplitude_scale=0.8, ramp_s=0.5, duration_s=1.0, joint_map={"torso": "waist"}
    )
    for k in (0, 5, 12, 25, 49):
        t = k / 50.0
        scale = 0.8 * min(1.0, t / 0.5)
        assert pb.targets_at(k) == {"waist": pytest.approx(gait.targets_rad(t, scale)["torso"], abs=1e-15)}
    assert pb.sample_count == 50


def test_playback_never_repeats_skips_late_samples_and_ends():
    pb = Playback(Gait({"torso": Oscillator(0.3, 1.0)}), rate_hz=50.0, duration_s=0.2)
    ticks = [0.0, 0.0199, 0.0391, 0.1001, 0.1185, 0.1402, 0.161, 0.179, 0.2, 0.22]
    assert [pb.next_index(t) for t in ticks] == [0, 1, 2, 5, 6, 7, 8, 9, None, None]


def test_playback_identity_map_and_bad_mapping():
    gait = Gait({"torso": Oscillator(0.3, 1.0)})
    assert Playback(gait).joint_map == {"torso": "torso"}
    with pytest.raises(ValueError, match="not in the gait"):
        Playback(gait, joint_map={"knee_l": "knee"})
    with pytest.raises(ValueError):
        Playback(gait, rate_hz=0.0)
