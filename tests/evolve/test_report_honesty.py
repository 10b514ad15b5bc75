"""Issue 24's "reading them honestly" fixes: the energy orderings (measured torques first), Table 8 with
and without the torso, Figs. 6-7's compliant walker with a compliant knee, the random "fixed" share."""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest
from ppdw_evolve.report import figs67, ordering
from ppdw_evolve.report.data import RunData, Walker, classify_compliance, compliant_sets
from ppdw_evolve.report.markdown import table8
from ppdw_evolve.report.selection import best_compliant_knee, knee_class
from ppdw_evolve.report.sensitivity import RandomCompletion, SettingSummary, fixed_share_lines
from ppdw_evolve.report.tables import random_class_shares, table8_counts
from ppdw_sim.description.families import decode
from ppdw_sim.description.genome import random_loci
from ppdw_sim.experiment.config import config_from_dict
from sim_fixtures import named_loci


def test_spearman_matches_hand_computed_values_with_ties():
    assert ordering.spearman([1, 2, 3, 4], [1, 3, 2, 4]) == pytest.approx(0.8)
    assert ordering.spearman([1, 1, 2, 3], [1, 2, 3, 4]) == pytest.approx(4.5 / np.sqrt(4.5 * 5))
    assert ordering.spearman([4, 3, 2, 1], [1, 2, 3, 4]) == pytest.approx(-1.0)
    assert ordering.spearman([1, 1, 1], [1, 2, 3]) is None  # constant: undefined
    assert ordering.spearman([1, 2], [2, 1]) is None
    assert ordering.ranks([5, 1, 5, 2]).tolist() == [3.5, 1.0, 3.5, 2.0]


def _row(dofs, measured, at25, status="completed"):
    return {
        "actuated_dofs": dofs,
        "efficiency_j_per_m": measured,
        "efficiency_25nm_j_per_m": at25,
        "status": status,
    }


def test_embodiment_ordering_puts_the_measured_torques_first_and_the_25nm_convention_beside():
    # 25 N m rises with the DOFs by construction; the measured efficiencies do not
    rows = [_row(1, 900.0, 100.0), _row(2, 500.0, 200.0), _row(3, 300.0, 300.0), _row(4, 700.0, 400.0),
            _row(1, 1.0, 1.0, status="exploit"), _row(2, None, 50.0), _row(4, 5.0, 5.0, status="fell")]  # fmt: skip
    o = ordering.embodiment_ordering(rows)
    assert o["n"] == 4 and o["dofs"] == [1, 2, 3, 4]
    assert o["efficiency_25nm_j_per_m"]["rho"] == pytest.approx(1.0)
    assert o["efficiency_j_per_m"]["rho"] == pytest.approx(-0.4)
    assert o["efficiency_j_per_m"]["median_by_dofs"] == {1: 900.0, 2: 500.0, 3: 300.0, 4: 700.0}
    text = "\n".join(ordering.embodiment_lines(rows))
    measured_at, conv_at = (
        text.index("| measured torques | -0.40 |"),
        text.index("| 25 N m convention | +1.00 |"),
    )
    assert measured_at < conv_at
    assert "Not testable" in "\n".join(ordering.embodiment_lines(rows[:2]))


def test_type_ordering_ranks_our_types_beside_the_papers():
    t10 = {"hip": {"efficiency_kj_per_m": 1.0, "efficiency_25nm_kj_per_m": 3.0},
           "knee": {"efficiency_kj_per_m": 2.0, "efficiency_25nm_kj_per_m": None},
           "ankle": {"efficiency_kj_per_m": 0.5, "efficiency_25nm_kj_per_m": 2.0},
           "torso": {"efficiency_kj_per_m": 4.0, "efficiency_25nm_kj_per_m": 1.0}}  # fmt: skip
    o = ordering.type_ordering(t10)
    assert o["paper"] == ["torso", "ankle", "hip"]  # 13.1 < 15.4 < 39.4 kJ/m
    assert o["measured"] == ["ankle", "hip", "knee", "torso"]
    assert o["measured_n"] == 3 and o["measured_rho"] == pytest.approx(-0.5)  # torso least efficient here
    assert o["25nm"] == ["torso", "ankle", "hip"] and o["25nm_rho"] == pytest.approx(1.0)
    text = "\n".join(ordering.type_ordering_lines(t10))
    assert "| ours, measured torques | ankle < hip < knee < torso | -0.50 | 3 |" in text


def test_table8_counts_with_and_without_the_torso():
    details = [{"set": s, "class": c} for s, c in
               (("torso", "free"), ("torso", "fixed"), ("knee", "fixed"), ("ankle", "suspension"), ("knee", "free"))]  # fmt: skip
    everything, no_torso = table8_counts(details), table8_counts(details, without=("torso",))
    assert everything == {"free": 2, "suspension": 1, "fixed": 2}
    assert no_torso == {"free": 1, "suspension": 1, "fixed": 1}
    text = table8(everything, no_torso)
    assert "ours (every compliant set) | ours (without the torso) | paper (no torso joint)" in text
    assert "| free + suspension |  | 60 % | 67 % | 57 % |" in text


def test_random_fixed_share_is_the_decoders_and_matches_a_sample():
    shares = random_class_shares("biped")
    # Ce = 10 ** (1 + 3 g) > 100 for 67 of the 201 loci (g >= 0.34), Cv >= 10 for 101 (g >= 0)
    assert shares["fixed"] == pytest.approx(1 - (134 / 201) * (100 / 201))
    assert shares["free"] == pytest.approx(100 * 100 / 201**2)
    assert shares["suspension"] == pytest.approx(34 * 100 / 201**2)
    rng, seen = np.random.default_rng(5), Counter()
    for _ in range(300):
        for c in compliant_sets(decode("biped", random_loci("biped", rng).tolist())).values():
            seen[classify_compliance(c.elasticity, c.viscosity)] += 1
    n = sum(seen.values())
    assert n > 500 and abs(seen["fixed"] / n - shares["fixed"]) < 0.05
    with pytest.raises(ValueError, match="no compliant joint genes"):
        random_class_shares("biped_active")


def test_sensitivity_prints_the_decoders_fixed_share_and_the_sampled_one():
    s = SettingSummary("sens_x", "", 1, Counter(), Counter(), {}, Counter(), None)
    r = RandomCompletion(total=Counter(hip=3), classes=Counter(free=2, suspension=1, fixed=7))
    text = "\n".join(fixed_share_lines([s], {"sens_x": r}))
    assert "24.8 % free, 8.4 % suspension, 66.8 % fixed" in text
    assert (
        "the 3 random genomes' 10 compliant joint sets are free / suspension / fixed 2 / 1 / 7 (70 % fixed)"
        in text
    )


def _biped_walker(seed, fitness, knee_actuated, knee_loci=None, sim_time_s=0.3, terminated=None):
    """A biped walker with its upper hip actuated; ``knee_loci``: the knee's elasticity / viscosity genes."""
    exact = {"knee.actuated": 1.0 if knee_actuated else -1.0, "upper_hip.actuated": 1.0, **(knee_loci or {})}
    loci = named_loci("biped", exact=exact, suffix={"actuated": -1.0})
    spec = decode("biped", loci)
    assert ("knee" in compliant_sets(spec)) == (not knee_actuated)
    result = {"fitness": fitness, "distance_m": fitness, "sim_time_s": sim_time_s, "terminated": terminated}
    return Walker(seed, 0, 0, loci, result, spec)


def test_figs67_compliant_walker_is_one_whose_knee_is_compliant(tmp_path):
    knee_driven, knee_free = (
        _biped_walker(0, 5.0, knee_actuated=True),
        _biped_walker(1, 2.0, knee_actuated=False),
    )
    assert best_compliant_knee([knee_driven, knee_free]) == (knee_free, True)
    assert best_compliant_knee([knee_driven]) == (knee_driven, False)
    # a robust run: the best worst-case fitness can belong to a walker whose nominal episode crawled
    slow = _biped_walker(3, 2.0, knee_actuated=False)
    slow.result = slow.result | {"sim_time_s": 6.0}  # 2 m in 6 s: completed, plausible
    crawled = _biped_walker(2, 9.0, knee_actuated=False)
    crawled.result = crawled.result | {"terminated": "crawled", "sim_time_s": 6.0}
    assert slow.plausible_walker and not crawled.plausible_walker
    assert best_compliant_knee([knee_driven, slow, crawled]) == (slow, True)
    assert best_compliant_knee([knee_driven, crawled]) == (crawled, True)  # none completed: the best of them
    config = config_from_dict({"name": "figs67", "body": "biped", "duration_s": 0.3})
    run = RunData("x.sqlite", {"config_name": "figs67"}, config, [0, 1], {}, [knee_driven, knee_free])
    text = "\n".join(figs67.section(run, None, tmp_path))
    assert "compliant walker: seed 1 " in text and "is the best walker whose knee is compliant" in text
    run.walkers = [knee_driven]
    text = "\n".join(figs67.section(run, None, tmp_path))
    assert "**No walker of this run has a compliant knee**" in text and "(seed 0) drives its knee" in text


def test_figs67_prefer_a_knee_that_can_swing_free_or_suspension_to_a_fixed_one(tmp_path):
    """A fixed compliant knee (Ce > 100 or Cv >= 10) is stiff or heavily damped: it swings less than a free one."""

    def walker(seed, fitness, knee_locus, terminated=None):
        knee = {"knee.elasticity": knee_locus, "knee.viscosity": -0.5}
        return _biped_walker(seed, fitness, False, knee, sim_time_s=6.0, terminated=terminated)

    fixed, free = walker(4, 6.0, knee_locus=0.9), walker(5, 3.0, knee_locus=-0.5)
    crawled_free = walker(6, 8.0, knee_locus=-0.5, terminated="crawled")
    assert [knee_class(w) for w in (fixed, free)] == ["fixed", "free"]
    assert best_compliant_knee([fixed, free, crawled_free]) == (free, True)
    assert best_compliant_knee([fixed, crawled_free]) == (fixed, True)  # completing the episode comes first
    assert best_compliant_knee([crawled_free]) == (crawled_free, True)
    assert best_compliant_knee([fixed]) == (fixed, True)
    config = config_from_dict({"name": "figs67", "body": "biped", "duration_s": 0.3})
    run = RunData("x.sqlite", {"config_name": "figs67"}, config, [4, 5], {}, [fixed, free])
    text = "\n".join(figs67.section(run, None, tmp_path))
    assert "compliant walker: seed 5 " in text and "Its knee is free (Table 8: Ce 0.316 N m/rad" in text
    run.walkers = [fixed]
    text = "\n".join(figs67.section(run, None, tmp_path))
    assert "Its knee is fixed" in text and "no walker of this run has a free or suspension knee" in text


def test_hip_passive_swing_rows_for_single_actuator_walkers_with_compliant_hips():
    from ppdw_evolve.report import passive_swing

    body = "biped_single_actuator"
    config = config_from_dict({"name": "hips", "body": body, "duration_s": 1.5})

    def walker(seed, selector):
        loci = named_loci(body, exact={"actuated_set": selector, "lower_hip.axis_y": 1.0, "upper_hip.axis_x": 1.0},
                          suffix={"elasticity": -0.5, "viscosity": -0.5})  # fmt: skip
        result = {"fitness": 0.5, "distance_m": 0.5, "sim_time_s": 1.5, "terminated": None}
        return Walker(seed, 0, 0, loci, result, decode(body, loci))

    torso, hip = walker(0, -0.75), walker(1, -0.25)
    run = RunData("x.sqlite", {"config_name": "hips"}, config, [0, 1], {}, [torso, hip])
    rows = passive_swing.hip_rows(passive_swing.hip_swings(run))
    assert [(r[0], r[1], r[3]) for r in rows] == [("0", "torso", "upper_hip"), ("0", "torso", "lower_hip")]
    assert [r[7] for r in rows] == [
        "0.00",
        "1.00",
    ]  # upper hip axis along x (roll), lower hip along y (pitch)
    assert all(r[6] == "free" for r in rows)  # Ce = Cv = 10 ** -0.5
    assert all(float(r[8]) >= 0.0 for r in rows)
    text = "\n".join(passive_swing.hip_section(run))
    assert "## Compliant hips: passive swing (section 4.1)" in text
    run.walkers = [hip]
    assert "None of this run's best walkers has a compliant hip." in "\n".join(passive_swing.hip_section(run))
    run.config = config_from_dict({"name": "b", "body": "biped", "duration_s": 1.0})
    assert passive_swing.hip_section(run) == []


def test_the_paper_torso_pattern_needs_a_swinging_sagittal_compliant_hip_and_stiff_knee_and_ankle():
    """Section 4.1's feature 3, walker by walker: the verdict follows each criterion."""
    from ppdw_evolve.report import passive_swing as ps
    from ppdw_sim.description.control import Compliance

    body = "biped_single_actuator"
    config = config_from_dict({"name": "hips", "body": body, "duration_s": 1.0})

    def walker(seed, stiff_legs):
        exact = {"actuated_set": -0.75}  # torso
        if stiff_legs:
            exact |= {"knee.elasticity": 1.0, "ankle.elasticity": 1.0}  # Ce 1e4: fixed
        loci = named_loci(body, exact=exact, suffix={"elasticity": -0.5, "viscosity": -0.5})
        result = {"fitness": 0.5, "distance_m": 0.5, "sim_time_s": 1.0, "terminated": None}
        return Walker(seed, 0, 0, loci, result, decode(body, loci))

    free = Compliance(elasticity=1.0, viscosity=1.0)

    def swing(seed, **kw):
        base = dict(seed=seed, actuated="torso", fitness=0.5, hip_set="lower_hip", compliance=free,
                    sagittal_share=0.9, swing_deg=12.0, dominant_hz=1.0, walk_hz=1.0, dft_at_walk_deg=8.0)  # fmt: skip
        return ps.HipSwing(**(base | kw))

    assert ps._paper_hip(swing(0))
    assert not ps._paper_hip(swing(0, sagittal_share=0.3))  # a roll or yaw hip
    assert not ps._paper_hip(swing(0, swing_deg=2.0))  # barely moves
    assert not ps._paper_hip(swing(0, dominant_hz=2.0))  # twice the walking frequency
    assert not ps._paper_hip(swing(0, compliance=Compliance(elasticity=500.0, viscosity=1.0)))  # fixed
    run = RunData("x.sqlite", {"config_name": "hips"}, config, [0, 1, 2], {},
                  [walker(0, True), walker(1, False), walker(2, True)])  # fmt: skip
    rows = ps.torso_pattern_rows(run, [swing(0), swing(1), swing(2, sagittal_share=0.1)])
    assert [(r[0], r[2], r[3], r[4], r[5]) for r in rows] == [
        ("0", "lower_hip", "fixed", "fixed", "yes"),
        ("1", "lower_hip", "free", "free", "no"),  # knee and ankle compliant: not the paper's
        ("2", "none", "fixed", "fixed", "no"),
    ]
