"""The shipped Foxglove layouts (docs/foxglove/*.json) fit the logs the project writes: every
topic, message path and TF frame a panel refers to exists in a real evolve run log / servo log
(read with the project's MCAP reader and decoded), plot values are numbers, and every config key
is one Foxglove's own layout model (the foxglove-sdk ``layouts`` module) knows for that panel.

And they work in the open-source Lichtblick (1.28) as in Foxglove's app, whose rules (read in
Lichtblick's source) are checked here: a custom x-axis path on another topic than its y paths
(Lichtblick's file player drops the y values of a batch of the x-axis topic), the axes of every
TF frame a walker has hidden (``transforms["frame:<id>"].visible``), legends beside the plots
rather than floating over them, no topic above 60 messages per second ("High frequency topics"),
and the walker's body and first transform at the start of each log file (before anything that
refers to its frames)."""

from __future__ import annotations

import bisect
import dataclasses
import itertools
import json
import signal
import subprocess
import sys
import time
from collections import defaultdict
from pathlib import Path

import pytest
from conftest import REPO, executable
from foxglove_paths import evaluate, is_plottable, layout_leaves, layout_references, parse

sys.path.insert(0, str(REPO / "src" / "ppdw_evolve"))

from ppdw_evolve.mcap.reader import iter_decoded, iter_raw_messages, part_paths  # noqa: E402

LAYOUTS = REPO / "docs" / "foxglove"
RUN_LAYOUT = LAYOUTS / "ppdw_run_layout.json"
SERVO_LAYOUT = LAYOUTS / "ppdw_servo_layout.json"
TOP_KEYS = {"configById", "globalVariables", "userNodes", "playbackConfig", "layout"}
TINY = ["-p", "config:=configs/bottle_ppdw.yaml", "-p", "seeds:=2", "-p", "generations:=3", "-p", "population:=6",
        "-p", "duration_s:=1.5", "-p", "backend:=local", "-p", "workers:=1"]  # fmt: skip


def decoded_by_topic(log: Path) -> dict[str, list]:
    """Every decoded message of a log (file or run folder), by topic."""
    out: dict[str, list] = defaultdict(list)
    for raw, msg in iter_decoded(log):
        out[raw.topic].append(msg)
    return out


@pytest.fixture(scope="module")
def run_folder(tmp_path_factory) -> Path:
    """A tiny evolve run recorded the way the demo records (a run folder of numbered files)."""
    tmp = tmp_path_factory.mktemp("run")
    cmd = [str(executable("ppdw_evolve", "evolve")), "--ros-args", *TINY, "-p", f"db:={tmp / 'run.sqlite'}",
           "-p", f"export_dir:={tmp / 'best'}", "-p", "record:=true", "-p", f"record_dir:={tmp / 'logs'}"]  # fmt: skip
    proc = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr + proc.stdout
    return tmp / "logs" / "bottle_ppdw"


@pytest.fixture(scope="module")
def run_log(run_folder) -> dict[str, list]:
    return decoded_by_topic(run_folder)


@pytest.fixture(scope="module")
def servo_log(tmp_path_factory) -> dict[str, list]:
    """joint_commands and joint_states recorded while a gait streams to a mock servo (as the demo)."""
    out = tmp_path_factory.mktemp("servo") / "servo.mcap"
    recorder = subprocess.Popen([str(executable("ppdw_evolve", "record")), "--ros-args", "-p", f"output:={out}",
                                 "-p", "topics:=['/joint_commands', '/joint_states']"], cwd=REPO,
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)  # fmt: skip
    try:
        time.sleep(2.0)
        stream = subprocess.run([sys.executable, "-m", "ppdw_servo_bridge.demo_stream", "configs/gait_torso.json",
                                 "--seconds", "4"], cwd=REPO, capture_output=True, text=True, timeout=90)  # fmt: skip
        assert stream.returncode == 0, stream.stderr + stream.stdout
    finally:
        recorder.send_signal(signal.SIGINT)
        recorder.wait(30)
    return decoded_by_topic(out)


def check_layout_against(layout: dict, log: dict[str, list]) -> list[str]:
    """Problems of a layout against a decoded log: missing topics, paths selecting nothing in any
    message, plot values that are not numbers, TF frames no transform names."""
    problems = []
    refs = layout_references(layout)
    for panel, path, numeric in refs.paths:
        parsed = parse(path)
        messages = log.get(parsed.topic, [])
        if not messages:
            problems.append(f"{panel}: topic {parsed.topic} of {path!r} is not in the log")
            continue
        selected = [v for m in messages for v in evaluate(parsed, m)]
        if not selected:
            problems.append(f"{panel}: {path!r} selects nothing in {len(messages)} messages")
        elif numeric and not all(is_plottable(v) for v in selected):
            problems.append(f"{panel}: {path!r} selects values a plot cannot draw: {selected[:3]}")
    frames = {
        f
        for m in log.get("/replay/tf", [])
        for t in m.transforms
        for f in (t.header.frame_id, t.child_frame_id)
    }
    problems += [f"{panel}: frame {f!r} is in no transform" for panel, f in refs.frames if f not in frames]
    return problems


def sdk_keys(cls_name: str) -> set[str]:
    """The JSON keys Foxglove's layout model (foxglove.layouts) writes for one config class."""
    import foxglove.layouts as fl

    cls = getattr(fl, cls_name)
    required = {f.name: "x" for f in dataclasses.fields(cls)
                if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING}  # fmt: skip
    return set(cls(**required)._to_dict())  # private, but the one place the SDK lists them


def unknown_keys(layout: dict) -> list[str]:
    """Config keys of the layout's panels that Foxglove's layout model does not have."""
    bad = []

    def check(where: str, obj: dict, cls_name: str) -> None:
        bad.extend(f"{where}.{k} (not in {cls_name})" for k in set(obj) - sdk_keys(cls_name))

    layer_classes = {
        "foxglove.Urdf": "BaseRendererUrdfLayerSettings",
        "foxglove.Grid": "BaseRendererGridLayerSettings",
    }
    for panel_id, config in layout["configById"].items():
        kind = panel_id.split("!", 1)[0]
        if kind == "3D":
            check(panel_id, config, "ThreeDeeConfig")
            check(f"{panel_id}.cameraState", config.get("cameraState", {}), "ThreeDeeCameraState")
            check(f"{panel_id}.publish", config.get("publish", {}), "ThreeDeePublishSettings")
            check(f"{panel_id}.scene", config.get("scene", {}), "BaseRendererSceneSettings")
            check(
                f"{panel_id}.scene.transforms",
                config.get("scene", {}).get("transforms", {}),
                "BaseRendererTransforms",
            )
            for name, layer in config.get("layers", {}).items():
                check(f"{panel_id}.layers.{name}", layer, layer_classes[layer["layerId"]])
            for name, frame in config.get("transforms", {}).items():
                check(f"{panel_id}.transforms.{name}", frame, "BaseRendererLayerSettingsTransform")
        elif kind == "Plot":
            check(panel_id, config, "PlotConfig")
            for i, series in enumerate(config.get("paths", [])):
                check(f"{panel_id}.paths[{i}]", series, "PlotSeries")
            if "xAxisPath" in config:
                check(f"{panel_id}.xAxisPath", config["xAxisPath"], "PlotXAxisPath")
        elif kind == "RawMessages":
            check(panel_id, config, "RawMessagesConfig")
        elif kind == "Parameters":  # Foxglove's model: any config; the panel needs none
            if config != {}:
                bad.append(f"{panel_id}: a config the Parameters panel does not have: {config}")
        else:
            bad.append(f"{panel_id}: unknown panel type")
    return bad


@pytest.mark.parametrize("path", [RUN_LAYOUT, SERVO_LAYOUT], ids=lambda p: p.name)
def test_layout_file_is_an_exported_foxglove_layout(path):
    layout = json.loads(path.read_text())
    assert set(layout) == TOP_KEYS
    assert sorted(layout_leaves(layout["layout"])) == sorted(layout["configById"])
    assert unknown_keys(layout) == []


def test_run_layout_fits_an_evolve_run_log(run_log):
    layout = json.loads(RUN_LAYOUT.read_text())
    assert check_layout_against(layout, run_log) == []
    refs = layout_references(layout)
    topics = {parse(p).topic for _, p, _ in refs.paths}
    assert {"/replay/robot_description", "/evolve/progress", "/evolve/best", "/evolve/results"} <= topics
    assert "<robot" in run_log["/replay/robot_description"][0].data
    want = [int({kv.key: kv.value for kv in m.values}["generation"]) for m in run_log["/evolve/progress"]]
    assert sorted(want) == [0, 0, 1, 1, 2, 2]  # both seeds' 3 generations (in flight together)


def test_servo_layout_fits_a_servo_log(servo_log):
    layout = json.loads(SERVO_LAYOUT.read_text())
    assert check_layout_against(layout, servo_log) == []
    assert {"/joint_commands", "/joint_states"} <= {
        parse(p).topic for _, p, _ in layout_references(layout).paths
    }


def test_the_check_finds_wrong_topics_fields_and_frames(run_log):
    """The check is not vacuous: a wrong topic, field, filter value, string plot or frame is reported."""
    layout = json.loads(RUN_LAYOUT.read_text())
    broken = json.loads(json.dumps(layout))
    walker = broken["configById"]["3D!ppdwwalker"]
    walker["followTf"] = "no_such_link"
    walker["layers"]["ppdw-walker"]["topic"] = "/best/robot_description"
    plot = broken["configById"]["Plot!ppdwpergen"]
    plot["paths"][0]["value"] = '/evolve/progress.values[:]{key=="bestt"}.value'
    plot["paths"][1]["value"] = "/evolve/progress.message"  # a string a plot cannot draw
    plot["paths"][2]["value"] = "/evolve/progress.valuez[0].value"
    problems = check_layout_against(broken, run_log)
    assert len(problems) == 5, problems
    broken["configById"]["Plot!ppdwrun"]["xAxisPaht"] = {"value": "/x"}
    assert unknown_keys(broken) == ["Plot!ppdwrun.xAxisPaht (not in PlotConfig)"]


def test_message_path_subset():
    class Kv:
        def __init__(self, key, value):
            self.key, self.value = key, value

    msg = type(
        "M", (), {"name": "seed 1", "values": [Kv("best", "0.5"), Kv("mean", "0.1")], "pos": [1, 2, 3]}
    )()
    assert evaluate(parse('/t.values[:]{key=="mean"}.value'), msg) == ["0.1"]
    assert evaluate(parse('/t{name=="seed 1"}.values[0].key'), msg) == ["best"]
    assert evaluate(parse('/t{name=="seed 0"}.values[0].key'), msg) == []
    assert evaluate(parse("/t.pos[1:2]"), msg) == [2, 3]
    assert evaluate(parse("/t.pos[-1]"), msg) == [3]
    with pytest.raises(ValueError):
        parse("/t.values[:]{key~='x'}")


def plots(layout: dict) -> dict[str, dict]:
    return {k: v for k, v in layout["configById"].items() if k.startswith("Plot!")}


@pytest.mark.parametrize("path", [RUN_LAYOUT, SERVO_LAYOUT], ids=lambda p: p.name)
def test_legends_sit_beside_the_plots_not_over_them(path):
    for panel, config in plots(json.loads(path.read_text())).items():
        assert config.get("legendDisplay") in ("top", "left") or config.get("showLegend") is False, panel


def test_a_custom_x_axis_comes_from_its_own_topic_and_pairs_with_its_y_values(run_folder):
    """Lichtblick pairs the i-th x value with the i-th y value of the whole log, and its file
    player leaves the y series empty when they share the x path's topic."""
    layout = json.loads(RUN_LAYOUT.read_text())
    custom = {k: c for k, c in plots(layout).items() if c.get("xAxisVal") in ("custom", "currentCustom")}
    assert custom, "the run layout has a per-generation plot"
    by_time: dict[str, list] = defaultdict(list)
    for raw, msg in sorted(iter_decoded(run_folder), key=lambda rm: rm[0].log_time_ns):
        by_time[raw.topic].append(msg)
    for panel, config in custom.items():
        x = parse(config["xAxisPath"]["value"])
        xs = [v for m in by_time[x.topic] for v in evaluate(x, m)]
        for series in config["paths"]:
            y = parse(series["value"])
            assert y.topic != x.topic, f"{panel}: {series['value']} shares the x-axis topic"
            ys = [v for m in by_time[y.topic] for v in evaluate(y, m)]
            assert len(ys) == len(xs) == 6, panel
        # each pair is one generation: x = the generation of the progress message at the same index
        gens = [int({kv.key: kv.value for kv in m.values}["generation"]) for m in by_time["/evolve/progress"]]
        assert [int(v) for v in xs] == gens


def body_frames() -> dict[str, set[str]]:
    """Every body config's TF frames (its URDF links and ``world``), from the project's own code."""
    from ppdw_evolve.mcap.walk_replay import urdf_link_parents
    from ppdw_sim.description.families import decode_for
    from ppdw_sim.description.urdf import to_urdf
    from ppdw_sim.experiment.config import ConfigError, load_config

    out = {}
    for path in sorted((REPO / "configs").glob("*.yaml")):
        try:
            config = load_config(path)
        except ConfigError:
            continue  # a servo or cluster file
        loci = [0.0] * 10
        for _ in range(2):
            try:
                spec = decode_for(config, loci)
                break
            except ValueError as exc:  # "needs N loci"
                loci = [0.0] * int(str(exc).split("needs ")[1].split()[0])
        root, parents = urdf_link_parents(to_urdf(spec))
        out[path.name] = {"world", root, *parents}
    return out


def test_every_frame_a_walker_has_is_drawn_without_axes(run_log):
    walker = json.loads(RUN_LAYOUT.read_text())["configById"]["3D!ppdwwalker"]
    hidden = {k.removeprefix("frame:") for k, v in walker["transforms"].items() if v == {"visible": False}}
    logged = {
        f for m in run_log["/replay/tf"] for t in m.transforms for f in (t.header.frame_id, t.child_frame_id)
    }
    assert len(logged) == 8 and logged <= hidden  # bottle_ppdw: world and 7 links
    frames = body_frames()
    assert len(frames) >= 10
    for name, body in frames.items():
        assert body <= hidden, f"{name}: frames with axes: {sorted(body - hidden)}"
    assert set(walker["transforms"]) == {f"frame:{f}" for f in hidden}  # nothing else in there


def test_no_topic_of_a_run_log_is_high_frequency(run_folder):
    """Lichtblick's rule for a file: messages / the log's duration <= 60 per topic; also per topic
    between its own first and last message, and in any 1 s window; a generation's results are
    not one burst at one instant but 10 Hz at most."""
    times: dict[str, list[int]] = defaultdict(list)
    for raw in iter_raw_messages(run_folder):
        times[raw.topic].append(raw.log_time_ns)
    start, end = min(min(t) for t in times.values()), max(max(t) for t in times.values())
    for topic, ts in times.items():
        ts.sort()
        assert len(ts) / ((end - start) / 1e9) <= 60, topic
        if len(ts) > 1 and ts[-1] > ts[0]:
            assert (len(ts) - 1) / ((ts[-1] - ts[0]) / 1e9) <= 60, topic
        window = max(bisect.bisect_right(ts, t + 1_000_000_000) - i for i, t in enumerate(ts))
        assert window <= 30, f"{topic}: {window} messages within 1 s"
    results = times["/evolve/results"]  # a generation's results, spread over its replay
    assert len(results) == 2 * 3 * 6 and min(b - a for a, b in itertools.pairwise(results)) >= 100_000_000


def test_each_log_file_starts_with_the_walker(run_folder):
    """At a file's first instant (where a player opens, paused) the walker's body and the
    transforms of the display frame are there, and nothing comes before them."""
    follow = json.loads(RUN_LAYOUT.read_text())["configById"]["3D!ppdwwalker"]["followTf"]
    files = part_paths(run_folder)
    assert files
    for path in files:
        raws = list(iter_decoded(path))
        first = min(raw.log_time_ns for raw, _ in raws)
        at_start = {raw.topic: msg for raw, msg in raws if raw.log_time_ns == first}
        assert "/replay/robot_description" in at_start and "/replay/tf" in at_start, path.name
        assert follow in {t.child_frame_id for t in at_start["/replay/tf"].transforms}
        starts = {raw.log_time_ns for raw, _ in raws if raw.topic == "/replay/robot_description"}
        markers = [raw.log_time_ns for raw, _ in raws if raw.topic == "/evolve/progress"]
        assert markers and set(markers) <= starts  # every generation: its walker first, at its start
