"""The convergence checks beside the time-step scales each best walker was selected at (hand-made
walkers and studies with known kept ratios, then one real robust run through build_report)."""

from __future__ import annotations

import math
from types import SimpleNamespace

import pytest
from conftest import REPO
from ppdw_evolve.evaluation.backends import LocalEvaluator
from ppdw_evolve.report import convergence as conv
from ppdw_evolve.report import selection_conditions as sc
from ppdw_evolve.report.build import ReportOptions, build_report
from ppdw_evolve.report.ordering import spearman
from ppdw_sim.experiment.config import config_from_dict, load_config
from test_robust_run import evolve, robust_dict

OWN, OTHER = "mujoco", "pybullet"
RANGE = (0.5, 1.0)
NOMINAL_M = 2.0
# seed: (drawn own-engine scale, dt/2 kept, drawn other-engine scale, other engine kept)
CASES = {
    0: (0.55, 1.0, 0.90, 1.0),  # near both checks, keeps both
    1: (0.90, 0.4, 0.60, 0.5),  # far from both, loses both
    2: (0.80, 0.8, 0.95, 2.0),  # far from dt/2 but keeps it; near dt in pybullet and gains too much there
    3: (0.60, 1.1, 0.70, 0.9),  # near dt/2 and keeps it; far from dt in pybullet, keeps it anyway
}


def result(own: float, other: float) -> dict:
    """A stored robust result: the generation's two conditions as the run stores them."""
    return {"conditions": [
        {"condition": {"timestep_scale": own}, "fitness": 1.0, "terminated": None},
        {"condition": {"engine": "other", "timestep_scale": other}, "fitness": 1.0, "terminated": None},
    ]}  # fmt: skip


def study(seed: int, half_kept: float, other_kept: float) -> conv.WalkerConvergence:
    cfg = {"physics": {"engine": OWN, "timestep_s": 0.002}}
    wc = conv.WalkerConvergence(conv.StudyWalker(f"seed {seed}", cfg, (0.0,)))
    episode = lambda kept: {"distance_m": NOMINAL_M * kept, "terminated": None}  # noqa: E731
    wc.runs = {(OWN, 1.0): episode(1.0), (OWN, 0.5): episode(half_kept), (OTHER, 1.0): episode(other_kept)}
    return wc


@pytest.fixture()
def check_rows() -> list[sc.CheckRow]:
    walkers = [SimpleNamespace(seed=s, result=result(c[0], c[2])) for s, c in CASES.items()]
    studies = [study(s, c[1], c[3]) for s, c in CASES.items()]
    return sc.rows(walkers, studies, OWN)


def test_a_condition_runs_in_the_own_engine_unless_it_names_the_other():
    assert sc.condition_side({"timestep_scale": 0.7}, OWN) == "own"
    assert sc.condition_side({"engine": "same"}, OWN) == "own"
    assert sc.condition_side({"engine": OWN}, OWN) == "own"
    assert sc.condition_side({"engine": "other"}, OWN) == "other"
    assert sc.condition_side({"engine": OTHER}, OWN) == "other"
    with pytest.raises(ValueError, match="'ode'"):
        sc.condition_side({"engine": "ode"}, OWN)


def test_drawn_scales_by_side_with_scale_1_for_a_condition_without_one():
    r = result(0.6, 0.8)
    r["conditions"].append({"condition": {"friction_scale": 1.2}, "fitness": 1.0, "terminated": None})
    assert sc.drawn_scales(r, OWN) == {"own": [0.6, 1.0], "other": [0.8]}
    assert sc.drawn_scales({}, OWN) == {"own": [], "other": []}
    assert sc.closest([0.6, 1.0], 0.5) == 0.6 and sc.closest([0.6, 1.0], 1.0) == 1.0
    assert sc.closest([], 0.5) is None


def test_rows_carry_the_drawn_scales_the_kept_ratios_and_the_verdicts(check_rows):
    assert [r.seed for r in check_rows] == [0, 1, 2, 3]
    r2 = check_rows[2]
    assert r2.drawn == {"own": 0.80, "other": 0.95}
    assert r2.kept["own"] == pytest.approx(0.8) and r2.kept["other"] == pytest.approx(2.0)
    assert r2.keeps == {"own": True, "other": False} and r2.converged is False
    assert check_rows[0].converged is True and check_rows[1].keeps == {"own": False, "other": False}


def test_a_walker_without_a_study_has_no_row():
    walkers = [SimpleNamespace(seed=5, result=result(0.6, 0.9))]
    assert sc.rows(walkers, [study(4, 1.0, 1.0)], OWN) == []


def test_near_means_within_half_the_range_of_the_checked_scale():
    assert sc.is_near(0.74, "own", RANGE) and not sc.is_near(0.76, "own", RANGE)
    assert sc.is_near(0.76, "other", RANGE) and not sc.is_near(0.74, "other", RANGE)


def test_split_counts_passes_near_and_far(check_rows):
    assert sc.split(check_rows, "own", RANGE) == {"near": (2, 2), "far": (1, 2)}
    assert sc.split(check_rows, "other", RANGE) == {"near": (1, 2), "far": (1, 2)}


def test_drift_correlation_ranks_distance_from_the_check_against_ln_kept(check_rows):
    # own: |drawn - 0.5| = 0.05, 0.40, 0.30, 0.10 and |ln kept| = 0, 0.92, 0.22, 0.10: the same order
    assert sc.drift_correlation(check_rows, "own") == (pytest.approx(1.0), 4)
    # other: |drawn - 1| = 0.10, 0.40, 0.05, 0.30 and |ln kept| = 0, 0.69, 0.69, 0.11
    rho, n = sc.drift_correlation(check_rows, "other")
    xs, ys = [0.10, 0.40, 0.05, 0.30], [0.0, math.log(2), math.log(2), abs(math.log(0.9))]
    assert n == 4 and rho == pytest.approx(spearman(xs, ys))


def test_a_check_that_ended_early_says_how_in_the_table():
    walkers = [SimpleNamespace(seed=0, result=result(0.98, 0.7))]
    wc = study(0, 1.0, 0.9)
    wc.runs[(OWN, 0.5)]["terminated"] = "crawled"
    (row,) = sc.rows(walkers, [wc], OWN)
    assert row.ended == {"own": "crawled", "other": None} and row.keeps["own"] is False
    assert "| 0 | 0.98 | 100 % (crawled) | no | 0.70 | 90 % | yes | no |" in sc.table([row], OTHER)


def test_a_check_that_lost_everything_is_left_out_of_the_correlation():
    walkers = [SimpleNamespace(seed=s, result=result(0.6, 0.9)) for s in range(4)]
    studies = [study(s, k, 1.0) for s, k in enumerate((1.0, 0.9, 0.0, -0.5))]
    assert sc.drift_correlation(sc.rows(walkers, studies, OWN), "own")[1] == 2


def test_section_has_the_table_and_the_near_far_counts(check_rows):
    config = load_config(REPO / "configs" / "replicate_exp2_converged.yaml")
    walkers = [SimpleNamespace(seed=s, result=result(c[0], c[2])) for s, c in CASES.items()]
    studies = [study(s, c[1], c[3]) for s, c in CASES.items()]
    assert config.physics.engine == OWN
    text = "\n".join(sc.section(SimpleNamespace(config=config, walkers=walkers), studies))
    assert "### Convergence against the conditions of selection" in text
    assert "| 2 | 0.80 | 80 % | yes | 0.95 | 200 % | no | no |" in text
    assert "passed by 2 of 2 walkers selected near it and 1 of 2 selected far from it" in text
    assert "rho(|drawn - checked scale|, |ln kept|) = +1.00 over 4." in text


def test_no_section_without_drawn_time_steps_or_without_a_study():
    plain = load_config(REPO / "configs" / "exp2_single_actuator.yaml")
    walkers = [SimpleNamespace(seed=0, result=result(0.6, 0.9))]
    assert sc.section(SimpleNamespace(config=plain, walkers=walkers), [study(0, 1.0, 1.0)]) == []
    robust = load_config(REPO / "configs" / "replicate_exp2_converged.yaml")
    assert sc.section(SimpleNamespace(config=robust, walkers=walkers), None) == []
    assert sc.section(SimpleNamespace(config=robust, walkers=walkers), []) == []


def test_the_report_of_a_robust_run_has_the_section(tmp_path):
    """A real 1-generation robust run (dt and engine axes), robustness checks on, no sweep."""
    config = config_from_dict(robust_dict(generations=1))
    db = tmp_path / "robust.sqlite"
    with LocalEvaluator(config) as ev:
        evolve(db, ev, config)
    opts = ReportOptions(render=False, convergence_sweep=False)
    text = build_report(str(db), tmp_path / "rep", options=opts).read_text()
    studied = text.split("## Convergence: time step and engine")[1].split("**converged")[0]
    studied = [line.split(" | ")[0].removeprefix("| seed ") for line in studied.splitlines()
               if line.startswith("| seed ") and "stored best did not complete" not in line]  # fmt: skip
    section = text.split("### Convergence against the conditions of selection")[1].split("\n## ")[0]
    body = [line for line in section.splitlines() if line.startswith("| ") and not line.startswith("| seed")]
    assert studied and [line.split(" | ")[0].removeprefix("| ") for line in body] == studied
    assert "walkers selected near it" in section
