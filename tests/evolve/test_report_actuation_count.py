"""Actuated joint sets per generation (exp1), from a tiny hand-made biped database (known counts)."""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest
from ppdw_evolve.report import actuation_count as ac
from ppdw_evolve.report.data import ReportError, load_run
from ppdw_evolve.store.results import ResultsStore
from ppdw_sim.description.families import decode_for
from ppdw_sim.description.genome import BIPED_SETS, gene_table, random_loci
from ppdw_sim.experiment.config import config_from_dict, load_config

BODY = "biped"
SWITCH = {s: [g.name for g in gene_table(BODY)].index(f"{s}.actuated") for s in BIPED_SETS}
CONFIG = config_from_dict({"name": "tiny", "body": BODY, "duration_s": 1.0,
                           "ga": {"seeds": 2, "generations": 2, "population": 3}})  # fmt: skip
# (seed, generation): [(actuated sets, fitness)] per genome; seed 1 stopped after generation 0
POPS = {
    (0, 0): [(("torso", "knee"), 0.5), (("upper_hip", "lower_hip", "knee", "ankle"), 2.0), ((), -1.0)],
    (0, 1): [(("upper_hip",), 1.0), (("upper_hip", "knee"), 3.0), (("upper_hip", "knee"), 3.0)],
    (1, 0): [(("lower_hip", "ankle"), 0.25), (("torso",), 0.75), (("torso", "upper_hip"), -1.0)],
}


def loci_with(sets: tuple[str, ...], rng: np.random.Generator) -> np.ndarray:
    loci = random_loci(BODY, rng)
    for s, i in SWITCH.items():
        loci[i] = 0.0 if s in sets else -0.01  # either side of the switch's edge (g >= 0 is on)
    return loci


@pytest.fixture(scope="module")
def db(tmp_path_factory):
    path = tmp_path_factory.mktemp("ac") / "tiny.sqlite"
    rng = np.random.default_rng(0)
    with ResultsStore.create(path, CONFIG) as store:
        for (seed, gen), pop in POPS.items():
            loci = np.array([loci_with(sets, rng) for sets, _ in pop])
            results = [{"fitness": f, "distance_m": max(f, 0.0), "terminated": None if f > 0 else "fell"}
                       for _, f in pop]  # fmt: skip
            store.commit_generation(seed, gen, loci, results)
    return path


def test_the_count_reads_the_switches_as_the_walker_decoder_does():
    config = load_config("configs/replicate_exp1_converged.yaml")
    rng = np.random.default_rng(3)
    for _ in range(40):
        loci = random_loci(BODY, rng).tolist()
        assert set(ac.actuated_sets_of(loci)) == set(
            decode_for(config, loci).actuated_sets
        )  # body order there


def test_random_prior_counts_the_hip_once_for_two_switches():
    on, dist = ac.random_prior()
    p = 101 / 201  # grid values 0.00..1.00 of -1.00..1.00 switch on
    assert all(v == pytest.approx(p) for v in on.values()) and set(on) == set(BIPED_SETS)
    hip = 1 - (1 - p) ** 2  # upper or lower hip actuated: the hip type
    three = [math.comb(3, k) * p**k * (1 - p) ** (3 - k) for k in range(4)]  # torso, knee, ankle
    np.testing.assert_allclose(dist, np.convolve(three, [1 - hip, hip]))
    assert ac.type_count(("upper_hip", "lower_hip", "knee")) == 2 and ac.type_count(()) == 0
    assert ac.paper_type_counts() == [2, 1, 2, 3, 2, 3, 3, 3, 3]  # Table 6's "Number of Actuated DOFs"


def test_counts_per_seed_generation_and_set(db):
    c = ac.read_actuation_counts(db)
    assert c.seeds == [0, 1] and c.generations == 2 and c.first_partial() == 1
    assert c.genomes.tolist() == [[3, 3], [3, 0]]
    col = {s: i for i, s in enumerate(BIPED_SETS)}
    assert c.per_set[0, 0, col["knee"]] == 2 and c.per_set[0, 1, col["upper_hip"]] == 3
    assert c.per_set[1, 0, col["torso"]] == 2 and c.per_set[1, 0].sum() == 5
    assert c.types[0, 0].tolist() == [1, 0, 1, 1, 0]  # 2, 3 (upper + lower hip: one type) and 0 types
    assert c.types[1, 0].tolist() == [0, 1, 2, 0, 0]
    assert c.best_types.tolist() == [[3, 2], [1, -1]]  # ties (3.0, 3.0): the lowest index, same count
    mean = c.mean_types()
    assert (
        mean[0].tolist() == pytest.approx([5 / 3, 5 / 3])
        and mean[1, 0] == pytest.approx(5 / 3)
        and np.isnan(mean[1, 1])
    )
    share = c.set_share()
    assert share[0, col["torso"]] == pytest.approx((1 / 3 + 2 / 3) / 2)
    assert share[1, col["knee"]] == pytest.approx(2 / 3)  # only seed 0 committed generation 1
    assert c.count_share(0).tolist() == pytest.approx([1 / 6, 1 / 6, 3 / 6, 1 / 6, 0])
    assert c.best_mean(0) == 2.0 and c.best_mean(1) == 2.0
    assert (
        c.fitness[(0, 0)] == [-1.0]
        and sorted(c.fitness[(0, 2)]) == [-1.0, 0.25, 0.5]
        and c.fitness[(1, 2)] == [3.0, 3.0]
    )


def test_section_writes_the_figure_csv_and_tables(db, tmp_path):
    text = "\n".join(ac.section(load_run(str(db)), tmp_path))
    assert "## Actuated joint sets per generation" in text
    assert (tmp_path / "actuation_count.png").stat().st_size > 10_000
    assert "Generation 1 is not yet committed by every seed" in text
    assert (
        "| 0 | 2 | 1.67 | 2.00 | 50 % | 33 % | 33 % | 33 % | 33 % | 17 % | 17 % | 50 % | 17 % | 0 % |" in text
    )
    assert "| 1 | 1 | 1.67 | 2.00 | 0 % | 100 % | 0 % | 67 % | 0 % | 0 % | 33 % | 67 % | 0 % | 0 % |" in text
    assert "| paper's best 9 (Table 6) | - | - | 2.44 |" in text
    assert "| random genome (decoder, exact) | - | 2.26 | - | 50 % |" in text  # hip: 75 %
    assert "| 0 | -1.00 (1) | 0.75 (1) | 0.25 (3) | 2.00 (1) | - |" in text  # median fitness by types
    rows = list(csv.DictReader((tmp_path / "actuation_count.csv").open()))
    assert len(rows) == 3 and rows[0]["best_types"] == "3" and rows[2]["types_2"] == "2"


def test_other_bodies_have_no_section_and_a_clear_error(tmp_path):
    cfg = config_from_dict({"name": "s", "body": "biped_single_actuator",
                            "ga": {"seeds": 1, "generations": 1, "population": 2}})  # fmt: skip
    path = tmp_path / "single.sqlite"
    with ResultsStore.create(path, cfg) as store:
        rng = np.random.default_rng(0)
        loci = np.array([random_loci("biped_single_actuator", rng) for _ in range(2)])
        store.commit_generation(0, 0, loci, [{"fitness": 1.0, "terminated": None}] * 2)
    assert ac.section(load_run(str(path)), tmp_path) == []
    with pytest.raises(ReportError, match="no actuation switch per joint set"):
        ac.read_actuation_counts(path)


def test_interim_reading_of_the_tiny_exp1_run(db):
    from ppdw_evolve.report import interim

    lines = interim.exp1_lines(ac.read_actuation_counts(db))
    assert lines[0] == "2 seeds at generations 0-0..1 (9 genomes)"
    rows = [line for line in lines if line.startswith(("0 | ", "1 | "))]
    # only generation 0 is committed by both seeds: 5/3 types per genome in each; bests 3 and 1 types;
    # best so far 2.0 (seed 0) and 0.75 (seed 1)
    assert rows == ["0 | 1.67 | 2.00 | 50 % | 33 % | 33 % | 33 % | 33 % | 1.38 [0.75-2.00]"]
    # each seed's best over its generations: seed 0's generation 1 (3.0, upper hip + knee), seed 1's torso
    assert "best walkers so far (2 seeds): hip (upper or lower) actuated in 1, torso in 1" in lines
    assert ("their actuated types: 0: 0, 1: 1, 2: 1, 3: 0, 4: 0 (mean 1.50; the paper's best 9: 0: 0, 1: 1, "
            "2: 3, 3: 5, 4: 0, mean 2.44)") in lines  # fmt: skip
    assert lines[-1] == "their fitness: median 1.88 m, range 0.75-3.00 m"


def test_interim_script_reads_an_exp1_database(db):
    import subprocess
    import sys
    from pathlib import Path

    script = Path(__file__).resolve().parents[2] / "scripts" / "interim_reading.py"
    out = subprocess.run([sys.executable, str(script), "--db", str(db)], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith("2 seeds at generations 0-0..1 (9 genomes)")
    assert "actuated types: population mean" in out.stdout
