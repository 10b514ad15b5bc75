"""The installed `evaluate` CLI: --json keys, genome files, clear errors, renders, and determinism
across processes (bit-identical to an in-process evaluation).
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest
from conftest import REPO, executable
from ppdw_sim.description.genome import genome_length
from ppdw_sim.evaluate import evaluate_loci
from ppdw_sim.experiment.config import load_config
from sim_fixtures import ACTIVE_GENOME, PPDW_BIPED_WALKER, PPDW_QUAD_WALKER, RESULT_KEYS

pytestmark = pytest.mark.timeout(120)

QUAD_CFG = str(REPO / "configs" / "ppdw_quadruped.yaml")
ACTIVE_CFG = str(REPO / "configs" / "exp1b_active_only.yaml")


def evaluate(*args: str, cwd: Path = REPO) -> subprocess.CompletedProcess:
    return subprocess.run(
        [str(executable("ppdw_sim", "evaluate")), *args],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=cwd,
        env=os.environ.copy(),
    )


def evaluate_json(*args: str, cwd: Path = REPO) -> dict:
    out = evaluate(*args, "--json", cwd=cwd)
    assert out.returncode == 0, out.stderr
    lines = [ln for ln in out.stdout.splitlines() if ln.strip()]
    assert len(lines) == 1, f"--json must print one JSON object, got: {out.stdout!r}"
    return json.loads(lines[0])


def genome_file(path: Path, config, loci, **extra) -> Path:
    path.write_text(json.dumps({"config": config, "loci": loci, **extra}))
    return path


def test_json_has_every_result_key_plus_loci_and_config():
    rec = evaluate_json("--config", QUAD_CFG, "--random-seed", "3")
    assert RESULT_KEYS | {"loci", "config"} <= set(rec)
    assert rec["config"] == QUAD_CFG
    assert len(rec["loci"]) == genome_length("ppdw_quadruped")
    assert all(-1 <= x <= 1 for x in rec["loci"])
    assert rec["terminated"] in (None, "fell", "crawled", "stuck", "unstable")
    assert isinstance(rec["actuated_joints"], list) and rec["actuated_joints"] == ["torso"]
    again = evaluate_json("--config", QUAD_CFG, "--random-seed", "3")
    assert again == rec
    other = evaluate_json("--config", QUAD_CFG, "--random-seed", "4")
    assert other["loci"] != rec["loci"]


def test_genome_file_is_evaluated_like_the_library(tmp_path):
    path = genome_file(tmp_path / "g.json", QUAD_CFG, PPDW_QUAD_WALKER, seed=7, generation=3)
    rec = evaluate_json("--genome", str(path))
    assert rec["loci"] == PPDW_QUAD_WALKER
    assert rec["config"] == QUAD_CFG
    expected = evaluate_loci(load_config(QUAD_CFG), PPDW_QUAD_WALKER)
    assert {k: rec[k] for k in expected} == expected
    assert rec["terminated"] is None and rec["fitness"] == rec["distance_m"] > 0


def test_genome_file_config_is_found_relative_to_the_file(tmp_path):
    (tmp_path / "configs").mkdir()
    (tmp_path / "configs" / "mine.yaml").write_text((REPO / "configs" / "ppdw_biped.yaml").read_text())
    (tmp_path / "runs" / "a").mkdir(parents=True)
    path = genome_file(tmp_path / "runs" / "a" / "best.json", "configs/mine.yaml", PPDW_BIPED_WALKER)
    elsewhere = tmp_path / "runs"
    rec = evaluate_json("--genome", str(path), cwd=elsewhere)
    assert rec["loci"] == PPDW_BIPED_WALKER
    assert Path(rec["config"]).resolve() == (tmp_path / "configs" / "mine.yaml").resolve()
    # --config overrides the genome file's config
    rec2 = evaluate_json(
        "--genome", str(path), "--config", str(REPO / "configs" / "demo.yaml"), cwd=elsewhere
    )
    assert rec2["config"] == str(REPO / "configs" / "demo.yaml")
    assert rec2["sim_time_s"] <= load_config(REPO / "configs" / "demo.yaml").duration_s


def test_genome_file_with_embedded_config_mapping(tmp_path):
    data = load_config(QUAD_CFG).to_dict()
    path = tmp_path / "g.json"
    path.write_text(
        json.dumps({"config": "no/such/file.yaml", "config_data": data, "loci": PPDW_QUAD_WALKER})
    )
    rec = evaluate_json("--genome", str(path))
    assert rec["loci"] == PPDW_QUAD_WALKER and rec["terminated"] is None


BAD_GENOMES = {
    "missing": (None, "not found"),
    "not_json": ("{loci: [", "JSON"),
    "a_list": ("[0.1, 0.2]", "'config' and 'loci'"),
    "no_loci": (json.dumps({"config": QUAD_CFG}), "'config' and 'loci'"),
    "loci_not_a_list": (json.dumps({"config": QUAD_CFG, "loci": 0.5}), "list"),
    "wrong_length": (json.dumps({"config": QUAD_CFG, "loci": [0.0] * 9}), "needs 10 loci, got 9"),
    "out_of_range": (json.dumps({"config": QUAD_CFG, "loci": [0.0] * 9 + [1.5]}), "outside [-1, 1]"),
    "off_grid": (json.dumps({"config": QUAD_CFG, "loci": [0.0] * 9 + [0.005]}), "0.01 grid"),
    "non_numeric": (json.dumps({"config": QUAD_CFG, "loci": [0.0] * 9 + ["x"]}), "numbers"),
    "config_missing": (json.dumps({"config": "configs/nope.yaml", "loci": [0.0] * 10}), "nope.yaml"),
    "config_invalid": (
        json.dumps({"config": {"name": "x", "body": "ppdw_biped", "duration_s": -1}, "loci": [0.0] * 10}),
        "duration_s",
    ),
}


@pytest.mark.parametrize("case", list(BAD_GENOMES))
def test_bad_genome_file_exits_nonzero_with_a_clear_message(tmp_path, case):
    text, phrase = BAD_GENOMES[case]
    path = tmp_path / "bad.json"
    if text is not None:
        path.write_text(text)
    out = evaluate("--genome", str(path), "--json")
    assert out.returncode != 0
    assert "Traceback" not in out.stderr, out.stderr
    assert "evaluate: error:" in out.stderr
    assert phrase in out.stderr, out.stderr
    assert out.stdout.strip() == ""


def test_usage_errors_exit_nonzero_without_traceback(tmp_path):
    for args in ([], ["--random-seed", "1"], ["--config", str(tmp_path / "none.yaml"), "--random-seed", "1"]):
        out = evaluate(*args)
        assert out.returncode != 0, args
        assert "Traceback" not in out.stderr, out.stderr


@pytest.mark.timeout(120)
@pytest.mark.parametrize("engine", ["pybullet", "mujoco"])
def test_png_and_gif_are_written(tmp_path, engine):
    cfg = tmp_path / "short.yaml"
    cfg.write_text(
        (REPO / "configs" / "ppdw_quadruped.yaml").read_text().replace("duration_s: 10.0", "duration_s: 1.0")
    )
    assert load_config(cfg).duration_s == 1.0
    path = genome_file(tmp_path / "g.json", str(cfg), PPDW_QUAD_WALKER)
    png, gif = tmp_path / "out" / "walk.png", tmp_path / "out" / "walk.gif"
    rec = evaluate_json("--genome", str(path), "--engine", engine, "--png", str(png), "--gif", str(gif))
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert gif.read_bytes()[:6] in (b"GIF89a", b"GIF87a")
    import imageio.v2 as imageio

    strip = imageio.imread(png)
    assert strip.ndim == 3 and strip.shape[0] == 240 and strip.shape[1] == 6 * 320
    assert strip.std() > 1.0, "blank picture"
    frames = imageio.mimread(gif)
    assert len(frames) >= 6
    # rendering does not change the physics
    assert {k: rec[k] for k in RESULT_KEYS} == {
        k: v for k, v in evaluate_json("--genome", str(path), "--engine", engine).items() if k in RESULT_KEYS
    }


@pytest.mark.timeout(120)
def test_bit_identical_across_processes_and_in_process(tmp_path):
    for cfg, loci in ((QUAD_CFG, PPDW_QUAD_WALKER), (ACTIVE_CFG, ACTIVE_GENOME)):
        path = genome_file(tmp_path / "g.json", cfg, loci)
        first = evaluate_json("--genome", str(path))
        second = evaluate_json("--genome", str(path))
        assert first == second
        inproc = evaluate_loci(load_config(cfg), loci)
        assert {k: first[k] for k in inproc} == inproc
        assert first["sim_time_s"] > 2.0  # long enough for any nondeterminism to show


def test_condition_reruns_one_perturbed_world_and_bad_ones_are_refused():
    from ppdw_sim.experiment.perturbation import Condition

    cfg = str(REPO / "configs" / "ppdw_biped.yaml")
    cond = {"mass_scale": 1.1, "latency_s": 0.03, "slope_deg": 1.5}
    got = evaluate_json("--config", cfg, "--random-seed", "5", "--condition", json.dumps(cond))
    expected = evaluate_loci(load_config(cfg), got["loci"], Condition.from_dict(cond))
    assert {k: v for k, v in got.items() if k not in ("loci", "config")} == expected
    assert got != evaluate_json("--config", cfg, "--random-seed", "5")
    for text, needle in (('{"mass_scal": 1}', "mass_scal"), ("{", "--condition: not JSON"),
                         ('{"torque_scale": -1}', "condition.torque_scale")):  # fmt: skip
        out = evaluate("--config", cfg, "--random-seed", "5", "--condition", text)
        assert out.returncode == 2 and needle in out.stderr and "Traceback" not in out.stderr, out.stderr
