"""export --servo (issue 11, section 3): a bridge params file per best walker that the bridge loads
and whose limits hold every sample of the evolved gait; streamed to a mock Maestro, no target at
the limits."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from ppdw_evolve.evaluation.backends import LocalEvaluator
from ppdw_evolve.evolution.run import run_evolution
from ppdw_evolve.nodes.export import main
from ppdw_evolve.store.results import ResultsStore
from ppdw_servo_bridge.demo_stream import load_params_file, stream
from ppdw_servo_bridge.gait.playback import Playback
from ppdw_servo_bridge.nodes.processes import default_install_dir
from ppdw_sim.description.genome import genome_length
from ppdw_sim.description.walker import gait_from_genome_file, load_genome_file
from ppdw_sim.experiment.config import load_config

pytestmark = pytest.mark.timeout(240, method="signal")

REPO = Path(__file__).resolve().parents[2]
CONFIG = load_config(REPO / "configs" / "bottle_ppdw.yaml").with_overrides(
    seeds=2, generations=2, population=6, duration_s=2.0
)


@pytest.fixture(scope="module")
def db(tmp_path_factory):
    path = tmp_path_factory.mktemp("servo_export") / "bottle.sqlite"
    with ResultsStore.create(path, CONFIG) as store, LocalEvaluator(CONFIG) as ev:
        run_evolution(CONFIG, ev, store, [0, 1], n_loci=genome_length(CONFIG.body))
    return path


@pytest.fixture(scope="module")
def exported(db, tmp_path_factory):
    out = tmp_path_factory.mktemp("best")
    assert main(["--db", str(db), "--out", str(out), "--servo", "maestro"]) == 0
    return out


def samples_us(genome: Path, cal, cycles: float = 3.0) -> np.ndarray:
    """Every pulse the gait player would send at 50 Hz over a few cycles, through the calibration."""
    gait = gait_from_genome_file(genome)
    n = int(cycles * gait.cycle_s * 50.0) + 1
    play = Playback(gait, 50.0, 1.0, 0.0, 0.0)
    return np.array([cal.pulse_us(play.targets_at(k)[cal.name]) for k in range(n)])


def test_params_file_beside_each_genome_loads_in_the_bridge(exported):
    a, speed = CONFIG.actuator, CONFIG.physics.oscillator_speed_limit_rad_s
    for seed in (0, 1):
        params = exported / f"best_seed{seed}.servo_maestro.yaml"
        text = params.read_text()
        assert text.count("TO CALIBRATE") == 2  # center_us and us_per_rad
        cfg = load_params_file(params, "maestro", "/dev/null")
        (torso,) = cfg.joints
        assert (torso.name, torso.channel) == ("torso", 0)
        assert torso.min_us == pytest.approx(a.center_us - a.travel_rad * a.us_per_rad, abs=0.01)
        assert torso.max_us == pytest.approx(a.center_us + a.travel_rad * a.us_per_rad, abs=0.01)
        assert torso.speed_us_s == pytest.approx(speed * a.us_per_rad, abs=0.1)
        assert (torso.center_us, torso.us_per_rad) == (a.center_us, a.us_per_rad)
        assert cfg.timeout_s == 0.5 and cfg.protocol == "maestro"  # the template's settings


def test_every_sample_of_the_evolved_gait_is_inside_the_limits(exported):
    for seed in (0, 1):
        genome = exported / f"best_seed{seed}.json"
        (cal,) = load_params_file(
            exported / f"best_seed{seed}.servo_maestro.yaml", "maestro", "/dev/null"
        ).joints
        us = samples_us(genome, cal)
        assert (us > cal.min_us).all() and (us < cal.max_us).all()
        assert np.array_equal(us, [cal.clamp_pulse_us(u) for u in us])  # the clamp changes nothing


def test_the_widest_decodable_gait_is_inside_the_limits_too(exported, tmp_path):
    """Loci +1 everywhere: the largest amplitude the gene allows still keeps off the limits."""
    doc = json.loads((exported / "best_seed0.json").read_text())
    doc["loci"] = [1.0] * genome_length(CONFIG.body)
    genome = tmp_path / "best_seed0.json"
    genome.write_text(json.dumps(doc))
    (cal,) = load_params_file(exported / "best_seed0.servo_maestro.yaml", "maestro", "/dev/null").joints
    us = samples_us(genome, cal)
    peak = CONFIG.actuator.center_us + 0.70 * 636.6  # amplitude_max_rad through the nominal calibration
    assert peak - 2.0 < us.max() <= peak + 1e-9
    assert us.max() < cal.max_us and us.min() > cal.min_us


def test_ssc32_params_load_too(db, tmp_path):
    assert main(["--db", str(db), "--out", str(tmp_path), "--servo", "ssc32", "--seeds", "1"]) == 0
    cfg = load_params_file(tmp_path / "best_seed1.servo_ssc32.yaml", "ssc32", "/dev/null")
    assert cfg.protocol == "ssc32" and cfg.joints[0].speed_us_s > 0


def test_a_run_without_a_servo_is_refused_clearly(tmp_path, capsys):
    cfg = load_config(REPO / "configs" / "demo.yaml").with_overrides(
        seeds=1, generations=1, population=2, duration_s=0.5
    )
    path = tmp_path / "ideal.sqlite"
    with ResultsStore.create(path, cfg) as store, LocalEvaluator(cfg) as ev:
        run_evolution(cfg, ev, store, [0], n_loci=genome_length(cfg.body))
    assert main(["--db", str(path), "--out", str(tmp_path / "out"), "--servo", "maestro"]) == 2
    assert "has no actuator block" in capsys.readouterr().err
    assert not list((tmp_path / "out").glob("*.yaml"))


def test_streamed_to_the_mock_maestro_no_target_is_at_the_limits(exported, tmp_path):
    """What `make demo` does and prints: the evolved gait with its params file, 0 targets clamped."""
    genome = exported / "best_seed0.json"
    assert load_genome_file(genome).config.actuator.is_servo
    result = stream(
        genome,
        2.0,
        "maestro",
        install_dir=default_install_dir(),
        params_file=exported / "best_seed0.servo_maestro.yaml",
        workdir=tmp_path,
    )
    targets = result.gait_targets_us("torso")
    assert len(targets) >= 40
    assert result.at_limits("torso") == 0
    summary = result.summary()
    assert f"(the bridge's clamp): 0 of {len(targets)}" in summary and "device errors: none" in summary
    assert f"{len(targets)}/{len(targets)} equal Gait.targets_rad" in summary  # exactly the evolved gait


def test_export_draws_each_bottle_walkers_build_plan(exported):
    from matplotlib.image import imread
    from ppdw_evolve.report.build_plan import draw_build_plan

    for seed in (0, 1):
        png = exported / f"best_seed{seed}.plan.png"
        image = imread(png)
        assert image.shape[0] > 500 and image.shape[1] > 1000
        assert image[..., :3].std() > 0.05  # a drawing, not a blank page
    genome = load_genome_file(exported / "best_seed0.json")
    spec, p, a = genome.spec(), genome.spec().parameters, genome.config.actuator
    labels = "\n".join(draw_build_plan(spec, genome.config, exported / "again.png", "t"))
    assert f"leg {p['leg.length_m'] * 100:.1f} cm" in labels
    assert (
        f"sole {p['foot.length_m'] * 100:.1f} cm" in labels
        and f"sole {p['foot.width_m'] * 100:.1f} cm" in labels
    )
    assert f"hip spring {p['hip.elasticity']:.3g} N m/rad" in labels
    assert f"{p['battery.position_m'] * 100:.1f} cm above servo axis" in labels
    assert f"servo zero ({a.center_us:.0f} us)" in labels and "travel +-45 deg" in labels
    assert f"amplitude +-{math.degrees(p['torso.amplitude']):.0f} deg" in labels
    for link in spec.links:  # every part's mass
        assert f" {link.mass_kg * 1000:.0f} g" in labels


def test_a_quadruped_build_plan_is_drawn_too(tmp_path):
    from ppdw_evolve.report.build_plan import draw_build_plan
    from ppdw_sim.description.families import decode, decode_for

    config = load_config(REPO / "configs" / "bottle_ppdw_quadruped.yaml")
    spec = decode_for(config, [0.0] * genome_length(config.body))
    labels = "\n".join(draw_build_plan(spec, config, tmp_path / "q.png", "q"))
    assert f"{spec.parameters['battery.position_m'] * 100:.1f} cm behind servo axis" in labels
    assert (tmp_path / "q.png").stat().st_size > 20_000
    with pytest.raises(ValueError, match="bottle kit"):
        draw_build_plan(
            decode("ppdw_biped", [0.0] * genome_length("ppdw_biped")), config, tmp_path / "x.png", "x"
        )
