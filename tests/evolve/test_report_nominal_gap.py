"""How often robust selection leaves the nominal episode behind: generation bests from a hand-made
database (known fitnesses, ties, a nominal episode that crawled), counted and written as the report's line."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from conftest import REPO
from ppdw_evolve.report import robust_fitness as rf
from ppdw_evolve.store.results import ResultsStore
from ppdw_sim.description.genome import random_loci
from ppdw_sim.experiment.config import config_from_dict, load_config

CONFIG = load_config(REPO / "configs" / "replicate_exp2_converged.yaml").with_overrides(
    seeds=2, generations=2, population=3, duration_s=1.0
)


def robust(fitness: float, nominal: float, ended: str | None = None) -> dict:
    """A stored robust result: selected (worst-case) fitness, the nominal episode's fitness and end."""
    return {"fitness": fitness, "nominal_fitness": nominal, "distance_m": nominal, "terminated": ended}


# (seed, generation): the population's results; the comment names the best
POPS = {
    (0, 0): [robust(1.0, 1.0), robust(2.0, 1.0), robust(0.5, 0.5)],  # best idx 1: nominal at 50 %
    (0, 1): [robust(3.0, 3.0), robust(3.0, -1.0, "crawled"), robust(-1.0, -1.0, "stuck")],  # tie: idx 0
    (1, 0): [robust(-1.0, 2.0), robust(-0.5, 2.0), robust(-2.0, 0.1)],  # best -0.5: not counted
    (1, 1): [robust(0.2, -1.0, "crawled"), robust(4.0, -1.0, "fell"), robust(1.0, 1.0)],  # idx 1: ended
}


@pytest.fixture(scope="module")
def db(tmp_path_factory):
    path = tmp_path_factory.mktemp("gap") / "gap.sqlite"
    rng = np.random.default_rng(0)
    with ResultsStore.create(path, CONFIG) as store:
        for (seed, gen), results in POPS.items():
            loci = np.array([random_loci(CONFIG.body, rng) for _ in results])
            store.commit_generation(seed, gen, loci, results)
    return path


def test_generation_bests_are_the_highest_fitness_first_index_on_ties(db):
    with ResultsStore.open_readonly(db) as store:
        bests = list(store.generation_best_results())
    assert [(s, g) for s, g, _ in bests] == [(0, 0), (0, 1), (1, 0), (1, 1)]
    assert [r["fitness"] for _, _, r in bests] == [2.0, 3.0, -0.5, 4.0]
    assert bests[1][2]["terminated"] is None  # idx 0 of the tie, not the crawling idx 1


def test_the_gap_counts_ended_and_left_behind_nominal_episodes(db):
    g = rf.read_nominal_gap(str(db))
    # counted: (0,0) nominal 1.0 of 2.0 -> below 70 %; (0,1) 3.0 of 3.0; (1,1) fell -> ended
    assert g == rf.NominalGap(bests=3, nominal_ended=1, nominal_below=1, median_ratio=pytest.approx(0.75))


def test_the_boundary_is_70_percent_of_the_selected_fitness():
    g = rf.nominal_gap([robust(1.0, 0.70), robust(1.0, 0.6999)])
    assert (g.bests, g.nominal_ended, g.nominal_below) == (2, 0, 1)
    assert rf.nominal_gap([]) == rf.NominalGap(0, 0, 0, None)


def test_the_report_line_says_it_and_is_absent_where_it_does_not_apply(db):
    run = SimpleNamespace(config=CONFIG, path=str(db))
    text = "\n".join(rf.nominal_lines(run))
    assert "is not part of the worst_case fitness" in text
    assert "(3 with a positive selected fitness), it ended early in 1 (33 %)" in text
    assert "less than 70 % as far as the selected fitness in 1 more (33 %)" in text
    assert "the ones that completed: 0.75." in text
    d = CONFIG.to_dict()
    d.pop("source_path", None)
    d["ga"]["fitness"] = "nominal"
    assert rf.nominal_lines(SimpleNamespace(config=config_from_dict(d), path=str(db))) == []
    plain = load_config(REPO / "configs" / "exp2_single_actuator.yaml")
    assert rf.nominal_lines(SimpleNamespace(config=plain, path=str(db))) == []


def test_ended_by_rank_sets_apart_each_seeds_fittest_and_last_generation_bests(db):
    with ResultsStore.open_readonly(db) as store:
        bests = list(store.generation_best_results())
    # seed 0: 3.0 (gen 1, last, completed) is its fittest, 2.0 (gen 0) the rest; seed 1: 4.0 (gen 1, last,
    # fell) is its only positive best (-0.5 in gen 0 is not counted)
    assert rf.ended_by_rank(bests, top_k=1) == rf.EndedByRank(top=(1, 2), rest=(0, 1), last=(1, 2))
    assert rf.ended_by_rank(bests, top_k=5) == rf.EndedByRank(top=(1, 3), rest=(0, 0), last=(1, 2))


def test_ended_by_rank_breaks_fitness_ties_by_the_earlier_generation():
    rows = [(0, 0, robust(2.0, -1.0, "fell")), (0, 1, robust(2.0, 2.0)), (0, 2, robust(-1.0, -1.0, "stuck"))]
    # the tie at 2.0: generation 0 (fell) is the fittest; the last generation (2) has no positive best
    assert rf.ended_by_rank(rows, top_k=1) == rf.EndedByRank(top=(1, 1), rest=(0, 1), last=(0, 0))


def test_the_report_line_counts_the_fittest_apart(db):
    text = "\n".join(rf.nominal_lines(SimpleNamespace(config=CONFIG, path=str(db))))
    assert "ended early in 1 of 3 (33 %) of each seed's 5 fittest generation bests" in text
    assert "in 0 of 0 (-) of the others and in 1 of 2 (50 %) of each seed's last generation's best." in text
