"""Pure report pieces: Table 8 classification on hand-made thresholds, the paper's numbers, the DFT."""

from __future__ import annotations

import math

import numpy as np
import pytest
from ppdw_evolve.report import paper
from ppdw_evolve.report.data import classify_compliance, energy_episode_kj, paper_types
from ppdw_evolve.report.markdown import table, to_html
from ppdw_evolve.report.sim import dominant_frequency_hz, spectrum
from ppdw_evolve.report.tables import table8_counts
from ppdw_sim.description.genome import Gene


@pytest.mark.parametrize(
    ("ce", "cv", "expected"),
    [
        (0.01, 0.01, "free"),
        (9.99, 9.99, "free"),
        (5.0, 10.0, "fixed"),  # Cv >= 10 is fixed whatever Ce
        (0.01, 1e4, "fixed"),
        (10.0, 0.5, "suspension"),  # the gap the paper leaves at Ce = 10 goes to suspension
        (10.01, 9.99, "suspension"),
        (100.0, 0.0, "suspension"),  # Ce <= 100
        (100.01, 0.0, "fixed"),  # Ce > 100
        (50.0, 10.0, "fixed"),
        (1e4, 1e-2, "fixed"),
    ],
)
def test_table8_classification(ce, cv, expected):
    assert classify_compliance(ce, cv) == expected


def test_table8_boundaries_on_the_locus_grid():
    """Loci 0.00 and 1/3 decode to Ce = 10 and 100 exactly-ish: the class edges of Table 8."""
    gene = Gene("knee.elasticity", "log", 1e-2, 1e4)
    assert gene.decode(0.0) == 10.0
    assert classify_compliance(gene.decode(0.0), 1.0) == "suspension"
    assert classify_compliance(gene.decode(-0.01), 1.0) == "free"
    assert classify_compliance(gene.decode(0.33), 1.0) == "suspension"  # 10 ** 1.99 = 97.7
    assert classify_compliance(gene.decode(0.34), 1.0) == "fixed"  # 10 ** 2.02 = 104.7
    details = [{"class": classify_compliance(ce, cv)} for ce, cv in ((1, 1), (20, 1), (20, 20), (200, 1))]
    assert table8_counts(details) == {"free": 1, "suspension": 1, "fixed": 2}


def test_paper_values_are_consistent():
    """Table 7's 14 compliant joints = 9 walkers x 4 sets - Table 6's actuated DOFs; Table 8 adds to 14."""
    assert len(paper.TABLE6) == 9
    actuated = sum(r[5] for r in paper.TABLE6)
    compliant = sum(v for v in paper.TABLE7.values() if v is not None)
    assert compliant == 9 * 4 - actuated == 14
    assert sum(paper.TABLE8.values()) == compliant
    effs = [r[4] for r in paper.TABLE6]
    assert effs == sorted(effs)
    assert sum(v["seeds"] for v in paper.TABLE10.values()) == 100
    for t in ("hip", "ankle", "torso"):  # efficiency = energy / distance (to the paper's rounding)
        v = paper.TABLE10[t]
        assert v["energy_kj"] / v["distance_m"] == pytest.approx(v["efficiency_kj_per_m"], rel=0.06)
    assert (paper.EXP2_SCALE.seeds, paper.EXP2_SCALE.generations, paper.EXP2_SCALE.population) == (
        100,
        100,
        100,
    )
    assert (paper.EXP1_SCALE.seeds, paper.EXP1_SCALE.generations, paper.EXP1_SCALE.population) == (
        30,
        200,
        200,
    )


def test_energy_and_types():
    r = {"energy_paper_j": 3000.0, "sim_time_s": 6.0, "walking_cycle_s": 1.2}
    assert energy_episode_kj(r) == pytest.approx(15.0)
    assert energy_episode_kj({"energy_paper_j": None, "sim_time_s": 6.0, "walking_cycle_s": 1.0}) is None
    assert paper_types(["torso", "upper_hip", "lower_hip", "knee"]) == ["torso", "hip", "knee"]
    assert paper_types([]) == []


def test_spectrum_of_a_sinusoid():
    t = np.arange(0, 8.0, 0.01)
    x = 0.3 * np.sin(2 * math.pi * 2.0 * t) + 0.1 * np.sin(2 * math.pi * 0.75 * t) + 5.0
    f, a = spectrum(t, x)
    assert a[np.argmin(abs(f - 2.0))] == pytest.approx(0.3, abs=1e-9)
    assert a[np.argmin(abs(f - 0.75))] == pytest.approx(0.1, abs=1e-9)
    assert a[0] == pytest.approx(0.0, abs=1e-9)  # mean removed
    assert dominant_frequency_hz(t, x) == pytest.approx(2.0)
    assert dominant_frequency_hz(t[:1], x[:1]) is None


def test_markdown_and_html():
    md = "# T\n\n" + table(["a", "b"], [[1, "x"]]) + "\n\n- item `code`\n\n![f](f.png)\n"
    assert table(["a"], []).endswith("| (none) |")
    html = to_html(md, "T")
    assert "<h1>T</h1>" in html and "<td>1</td>" in html and "<th>a</th>" in html
    assert '<img alt="f" src="f.png"' in html and "<code>code</code>" in html
    wrapped = to_html("one\ntwo\n\n- *a*: x\n  y\n- b\n", "T")
    assert "<p>one two</p>" in wrapped and "<li><i>a</i>: x y</li><li>b</li>" in wrapped


def test_exploit_flag_and_ranking():
    """A walker faster than EXPLOIT_SPEED_M_S is ranked after plausible ones and not counted in Table 10."""
    from ppdw_evolve.report.data import EXPLOIT_SPEED_M_S, Walker
    from ppdw_evolve.report.exp2 import fig12_points, table10
    from ppdw_evolve.report.selection import best_overall
    from ppdw_evolve.report.tables import ranked, table_walkers
    from ppdw_sim.description.families import decode
    from ppdw_sim.description.genome import genome_length

    loci = [0.0] * genome_length("biped_single_actuator")  # actuated_set choice 2 -> knee
    spec = decode("biped_single_actuator", loci)

    def walker(seed, distance, terminated=None, eff=100.0):
        r = {"fitness": -1.0 if terminated else distance, "distance_m": distance, "sim_time_s": 6.0,
             "terminated": terminated, "efficiency_paper_j_per_m": eff, "energy_paper_j": 1000.0,
             "walking_cycle_s": 1.0}  # fmt: skip
        return Walker(seed, 0, 0, loci, r, spec)

    fast = walker(0, 6.0 * EXPLOIT_SPEED_M_S + 0.1, eff=1.0)
    ok1, ok2 = walker(1, 3.0, eff=500.0), walker(2, 1.0, eff=200.0)
    fell = walker(3, 0.4, terminated="fell")
    ws = [fast, ok1, ok2, fell]
    assert fast.exploit and fast.status == "exploit" and not fast.plausible_walker
    assert not ok1.exploit and ok1.status == "completed" and fell.status == "fell"
    assert [w.seed for w in ranked(ws)] == [2, 1, 0, 3]
    assert [w.seed for w in table_walkers(ws, 9)] == [2, 1]
    assert best_overall(ws) is ok1
    t10 = table10(ws)
    assert t10["knee"]["seeds"] == 4 and t10["knee"]["exploits"] == [0] and t10["knee"]["seed"] == 1
    assert t10["knee"]["walked"] == 2
    assert t10["knee"]["efficiency_kj_per_m"] == pytest.approx(6.0 / 3.0)  # 6 cycles x 1 kJ / 3 m
    assert {p["seed"] for p in fig12_points(ws)} == {1, 2, 3}
    # a robust run: fitness is the worst perturbed world, so the fittest can have fallen nominally
    robust_fell = Walker(4, 0, 0, loci, {**fell.result, "fitness": 9.0}, spec)
    assert table10([robust_fell, ok2])["knee"]["seed"] == 2  # the completed walker, though less fit
    only_fell = table10([robust_fell])["knee"]
    assert only_fell["seed"] == 4 and only_fell["fell"] and only_fell["efficiency_kj_per_m"] is None
    assert only_fell["ended"] == "fell" and t10["knee"]["ended"] is None
    crawled = Walker(5, 0, 0, loci, {**fell.result, "terminated": "crawled", "fitness": 9.0}, spec)
    assert table10([crawled])["knee"]["ended"] == "crawled"  # Table 10 says how, not always "fell"


def test_damper_shortfall_counts_the_steps_a_damper_delivers_less_than_half_of_c_v():
    from ppdw_evolve.report.damper_check import damper_shortfall

    v = np.array([0.0, 0.2, 1.0, -2.0, 3.0])  # rad/s: the first two are not moving
    q = np.array([0.1, 0.1, 0.2, -0.1, 0.3])
    k, c = 50.0, 20.0
    exact = -(k * q + c * v)  # a spring-damper at the step's end state
    s = damper_shortfall(q, v, exact, k, c)
    assert (s.moving, s.weak) == (3, 0) and s.median_ratio == pytest.approx(1.0)
    slipping = exact.copy()
    slipping[3:] = -k * q[3:] - 0.2 * c * v[3:]  # a brake at its cap: 20 % of c v in two steps
    s = damper_shortfall(q, v, slipping, k, c)
    assert (s.moving, s.weak) == (3, 2) and s.median_ratio == pytest.approx(0.2)
    assert damper_shortfall(q, v, exact, k, 1.0).moving == 0  # c |v| below MIN_DAMPER_NM everywhere


def test_report_sections_share_one_re_simulation_of_a_walker(monkeypatch):
    """record_trajectory (Figs. 6-7, passive swing) and the damper check read one cached walk, equal
    to a direct re-simulation; another config object is another walk."""
    from pathlib import Path

    from ppdw_evolve.report import sim
    from ppdw_sim.description.families import decode_for
    from ppdw_sim.description.genome import random_loci
    from ppdw_sim.experiment.config import load_config
    from ppdw_sim.simulation import Episode

    repo = Path(__file__).resolve().parents[2]
    config = load_config(repo / "configs" / "exp1_biped.yaml").with_overrides(duration_s=0.5)
    spec = decode_for(config, random_loci(config.body, np.random.default_rng(3)).tolist())
    direct: list[tuple] = []
    result = Episode(spec, config).run(on_frame=lambda t, w, q, dq, tau: direct.append((t, q, dq, tau)))
    runs = []
    real_run = Episode.run
    monkeypatch.setattr(Episode, "run", lambda self, *a, **k: runs.append(1) or real_run(self, *a, **k))
    traj = sim.record_trajectory(spec, config, "a")
    rec = sim.joint_record(spec, config)
    again = sim.record_trajectory(spec, config, "b")
    assert len(runs) == 1 and again.label == "b" and again.result == traj.result == result.to_dict()
    assert np.array_equal(rec.t_s, [d[0] for d in direct])
    for k, arr in enumerate((rec.q_rad, rec.v_rad_s, rec.tau_nm), start=1):
        assert np.array_equal(arr, np.array([d[k] for d in direct]))
    for name, angles in traj.angles_rad.items():
        assert np.array_equal(angles, rec.q_rad[:, rec.names.index(name)])
    sim.joint_record(spec, config.with_overrides(duration_s=0.3))
    assert len(runs) == 2
