"""The sensitivity study's summaries: type counts, best distances, Table 8 classes, crawl detection,
25 N m energy in Table 10, and the random-genome completion counts."""

from __future__ import annotations

import pytest
from ppdw_evolve.report.data import RunData, Walker
from ppdw_evolve.report.exp2 import table10
from ppdw_evolve.report.sensitivity import markdown_tables, random_completion, summarize, trunk_contact_share
from ppdw_sim.description.families import decode
from ppdw_sim.description.genome import gene_table, genome_length
from ppdw_sim.experiment.config import config_from_dict
from sim_fixtures import named_loci

BODY = "biped_single_actuator"


def _config(**termination):
    return config_from_dict(
        {"name": "sens_test", "body": BODY, "duration_s": 2.0, "termination": termination}
    )


def _walker(seed, choice_locus, distance, terminated=None, elasticity=-1.0, viscosity=-1.0):
    """A single-actuator walker whose actuated type comes from the Table 9 selector locus."""
    loci = named_loci(BODY, exact={"actuated_set": choice_locus}, suffix={"elasticity": elasticity,
                                                                          "viscosity": viscosity})  # fmt: skip
    spec = decode(BODY, loci)
    r = {"fitness": -1.0 if terminated else distance, "distance_m": distance, "sim_time_s": 6.0,
         "terminated": terminated, "energy_paper_j": 1000.0, "energy_paper_25nm_j": 500.0,
         "walking_cycle_s": 1.0}  # fmt: skip
    return Walker(seed, 3, 0, loci, r, spec)


def test_summary_counts_types_distances_and_classes():
    assert "actuated_set" in [g.name for g in gene_table(BODY)]
    ws = [_walker(0, -1.0, 1.5), _walker(1, -1.0, 2.5), _walker(2, 0.9, 0.7), _walker(3, 0.9, 0.4, "fell")]
    run = RunData("x.sqlite", {}, _config(), [0, 1, 2, 3], {}, ws)
    s = summarize(run, check_crawling=False)
    assert s.seeds == 4
    assert s.best_types["torso"] == 2 and s.best_types["ankle"] == 2 and s.torso_seed_share == 0.5
    assert sum(s.best_completed.values()) == 3
    assert (
        s.best_distance["torso"] == 2.5 and s.best_distance["ankle"] == 0.7 and s.best_distance["hip"] is None
    )
    # elasticity and viscosity loci -1 decode to 1e-2: every compliant set is "free"
    assert s.classes["free"] > 0 and s.classes["fixed"] == 0 and s.free_or_suspension_share == 1.0
    md = markdown_tables([s], {}, 0)
    assert "| sens_test | 4 | 0 / 0 / 2 / 2 | 3 |" in md


def test_table10_has_the_25_nm_energy():
    ws = [_walker(0, -1.0, 3.0)]
    row = table10(ws)["torso"]
    assert row["energy_25nm_kj"] == pytest.approx(6 * 0.5)  # 6 cycles x 500 J
    assert row["efficiency_25nm_kj_per_m"] == pytest.approx(3.0 / 3.0)


def test_random_completion_is_deterministic_and_counts_every_genome():
    config = _config(fall_height_ratio=0.1, crawl_contact=True)
    a, b = random_completion(config, 6, 3), random_completion(config, 6, 3)
    assert a == b
    assert sum(a.total.values()) == 6 == sum(a.terminations.values())
    assert all(a.completed[t] <= a.total[t] and a.forward[t] <= a.completed[t] for t in a.total)


def test_trunk_contact_share_sees_a_body_lying_on_the_ground():
    """A limp biped collapses: with the crawl rule off it lies on its trunk for most of the episode."""
    loci = named_loci(BODY, exact={"actuated_set": -1.0}, suffix={"amplitude": -1.0, "elasticity": -1.0,
                                                                  "viscosity": -1.0})  # fmt: skip
    assert len(loci) == genome_length(BODY)
    lying = trunk_contact_share(decode(BODY, loci), _config(fall_height_ratio=0.01, crawl_contact=False))
    assert lying > 0.3
