"""Share of each actuated type per generation, from a tiny hand-made exp2 database (known counts)."""

from __future__ import annotations

import csv

import numpy as np
import pytest
from ppdw_evolve.report import type_share
from ppdw_evolve.report.data import ReportError, load_run
from ppdw_evolve.store.results import ResultsStore, StoreError
from ppdw_sim.description.families import decode_for
from ppdw_sim.description.genome import gene_table, random_loci
from ppdw_sim.experiment.config import config_from_dict

BODY = "biped_single_actuator"
SELECTOR = [g.name for g in gene_table(BODY)].index("actuated_set")
VALUE = {"torso": -0.75, "hip": -0.25, "knee": 0.25, "ankle": 1.0}  # ankle at the edge of its choice
CONFIG = config_from_dict({"name": "tiny", "body": BODY, "duration_s": 1.0,
                           "ga": {"seeds": 2, "generations": 3, "population": 4}})  # fmt: skip
# (seed, generation): [(type, termination)] per genome; seed 1 stopped after generation 1
POPS = {
    (0, 0): [("torso", "fell"), ("torso", None), ("hip", "crawled"), ("knee", "stuck")],
    (0, 1): [("torso", "crawled"), ("hip", None), ("hip", None), ("ankle", "fell")],
    (0, 2): [("hip", None), ("hip", None), ("hip", "stuck"), ("ankle", None)],
    (1, 0): [("torso", "stuck"), ("knee", None), ("knee", None), ("ankle", "unstable")],
    (1, 1): [("knee", None), ("knee", None), ("knee", "fell"), ("ankle", None)],
}


@pytest.fixture(scope="module")
def db(tmp_path_factory):
    path = tmp_path_factory.mktemp("ts") / "tiny.sqlite"
    rng = np.random.default_rng(0)
    with ResultsStore.create(path, CONFIG) as store:
        for (seed, gen), pop in POPS.items():
            loci = np.array([random_loci(BODY, rng) for _ in pop])
            loci[:, SELECTOR] = [VALUE[t] for t, _ in pop]
            results = [  # a completed genome's fitness: 1 + its index; -1 otherwise
                {"fitness": -1.0 if end else 1.0 + i, "distance_m": 0.5, "terminated": end}
                for i, (_, end) in enumerate(pop)
            ]
            store.commit_generation(seed, gen, loci, results)
    return path


def test_the_selector_values_decode_to_the_types_the_fixture_means():
    rng = np.random.default_rng(1)
    for kind, value in VALUE.items():
        loci = random_loci(BODY, rng)
        loci[SELECTOR] = value
        assert type_share.type_of_loci(loci.tolist(), SELECTOR) == kind
        assert decode_for(CONFIG, loci.tolist()).parameters["actuated_set"] == type_share.TYPES.index(kind)


def test_counts_shares_and_endings_per_seed_and_generation(db):
    s = type_share.read_type_shares(db)
    assert s.seeds == [0, 1] and s.generations == 3
    assert s.committed.tolist() == [[True, True, True], [True, True, False]]
    t = {k: i for i, k in enumerate(type_share.TYPES)}
    e = {k: i for i, k in enumerate(type_share.ENDS)}
    assert s.counts[0, 0].tolist() == [2, 1, 1, 0]  # torso, hip, knee, ankle
    assert s.counts[1, 2].tolist() == [0, 0, 0, 0]
    share = s.share()
    assert share[0, 1, t["hip"]] == 0.5 and np.isnan(share[1, 2]).all()
    mean = s.mean_share()
    assert mean[0, t["torso"]] == pytest.approx((0.5 + 0.25) / 2)
    assert mean[2, t["hip"]] == pytest.approx(0.75)  # only seed 0 committed generation 2
    ended = s.end_share()
    assert ended[0, t["torso"], e["completed"]] == pytest.approx(1 / 3)  # 1 of 3 torso genomes in gen 0
    assert ended[0, t["torso"], e["fell"]] == pytest.approx(1 / 3)
    assert ended[0, t["torso"], e["stuck"]] == pytest.approx(1 / 3)
    assert ended[0, t["ankle"], e["unstable"]] == 1.0
    assert np.isnan(ended[2, t["torso"]]).all()  # no torso genome in generation 2
    med, present = s.median_best()  # torso, hip, knee, ankle
    assert med[0].tolist() == [0.5, -1.0, 1.0, -1.0] and present[0].tolist() == [
        2,
        1,
        2,
        1,
    ]  # (2, -1), (-1, 3)
    assert present[2].tolist() == [0, 1, 0, 1] and med[2, 1:].tolist()[::2] == [2.0, 4.0]
    assert np.isnan(med[2, 0]) and np.isnan(med[2, 2])
    assert s.first_partial() == 2  # seed 1 stopped after generation 1
    assert s.first_absent("torso") == {0: 2, 1: 1}
    assert s.first_absent("knee") == {0: 1, 1: None}


def test_section_writes_the_figure_csv_and_table(db, tmp_path):
    lines = type_share.section(load_run(str(db)), tmp_path)
    text = "\n".join(lines)
    assert "## Share of each actuated type per generation" in text
    assert (tmp_path / "type_share.png").stat().st_size > 10_000
    assert "| 0 | 2 | 38 % (33 %) | 12 % (0 %) | 38 % (67 %) | 12 % (0 %) |" in text
    assert "| 2 | 1 | 0 % (-) | 75 % (67 %) | 0 % (-) | 25 % (100 %) |" in text
    assert "Generation 2 is not yet committed by every seed (a run in progress)" in text
    assert "in 2 of 2 seeds (median generation 1.5); per seed: 0: 2, 1: 1." in text
    assert "| 0 | 0.50 (2) | -1.00 (1) | 1.00 (2) | -1.00 (1) |" in text  # median best fitness per type
    assert "| 2 | - (0) | 2.00 (1) | - (0) | 4.00 (1) |" in text
    rows = list(csv.DictReader((tmp_path / "type_share.csv").open()))
    assert len(rows) == 5 * 4
    first = rows[0]
    assert (first["seed"], first["generation"], first["type"], first["genomes"]) == ("0", "0", "torso", "2")
    assert (first["completed"], first["fell"], first["crawled"]) == ("1", "1", "0")


def test_only_a_run_in_progress_gets_the_partial_generations_note():
    def shares(committed: list[list[bool]]) -> type_share.TypeShares:
        c = np.array(committed)
        n = len(type_share.TYPES)
        return type_share.TypeShares(list(range(c.shape[0])), np.ones((*c.shape, n), dtype=np.int64),
                                     np.zeros((*c.shape, n, len(type_share.ENDS)), dtype=np.int64), c,
                                     np.zeros((*c.shape, n)))  # fmt: skip

    done = shares([[True, True, True], [True, True, True]])
    assert done.first_partial() is None and type_share.partial_note(done) == ""
    running = shares([[True, True, True, True], [True, True, False, False]])
    assert running.first_partial() == 2
    assert type_share.partial_note(running).startswith(" Generations 2-3 are not yet committed by every seed")


def test_other_bodies_have_no_section_and_a_clear_error(tmp_path):
    cfg = config_from_dict(
        {"name": "b", "body": "biped", "ga": {"seeds": 1, "generations": 1, "population": 2}}
    )
    path = tmp_path / "biped.sqlite"
    with ResultsStore.create(path, cfg) as store:
        rng = np.random.default_rng(0)
        loci = np.array([random_loci("biped", rng) for _ in range(2)])
        store.commit_generation(0, 0, loci, [{"fitness": 1.0, "terminated": None}] * 2)
    assert type_share.section(load_run(str(path)), tmp_path) == []
    with pytest.raises(ReportError, match="no joint-type selector"):
        type_share.read_type_shares(path)
    with ResultsStore.open_readonly(path) as store, pytest.raises(StoreError, match="unknown column"):
        list(store.individual_columns(("loci; DROP TABLE run",)))


def test_a_pinned_run_says_so_in_the_report_header():
    from ppdw_evolve.report import build
    from ppdw_evolve.report.data import RunData

    pinned = config_from_dict(
        {"name": "p", "body": BODY, "ga": {"actuated_type": "torso", "fixed_loci": {"cycle": 0.5}}}
    )
    line = build._pins(RunData("x", {}, pinned, [], {}))
    assert line[0] == ("**Pinned loci** (held by every genome, not evolved): `ga.actuated_type: torso` (every genome "
                       "has that joint type); `cycle` = 0.5.")  # fmt: skip
    assert build._pins(RunData("x", {}, CONFIG, [], {})) == []


def test_interim_reading_of_the_tiny_run(db):
    from ppdw_evolve.report import interim

    s = type_share.read_type_shares(db)
    # seed 0's best: the ankle genome of generation 2 (index 3: 4.0); seed 1's: its generation-1 ankle
    assert interim.best_so_far(s) == [(0, "ankle", 4.0, 2), (1, "ankle", 4.0, 1)]
    lines = interim.interim_lines(s)
    assert lines[0] == "2 seeds at generations 0-1..2 (20 genomes)"
    rows = [line for line in lines if line[:4] in ("0 | ", "1 | ", "2 | ")]
    assert [r.split(" | ")[0] for r in rows] == ["0", "1"]  # only generations every seed committed
    assert rows[0] == "0 | 38 % | 12 % | 38 % | 12 % | 33 % | 0 % | 67 % | 0 % | 0.50 | -1.00 | 1.00 | -1.00"
    i = lines.index("how episodes ended in generation 1 (pooled over seeds):")
    # generation 1: the torso genome crawled; both hip genomes completed; knee 2 of 3; ankle 1 of 2
    assert lines[i + 1 : i + 5] == [
        "torso: completed 0 %, fall 0 %, crawl 100 %, stuck 0 %, unstable 0 %",
        "hip: completed 100 %, fall 0 %, crawl 0 %, stuck 0 %, unstable 0 %",
        "knee: completed 67 %, fall 33 %, crawl 0 %, stuck 0 %, unstable 0 %",
        "ankle: completed 50 %, fall 50 %, crawl 0 %, stuck 0 %, unstable 0 %",
    ]
    assert (
        "torso genomes vanished (first generation without one) from 2 of 2 seeds (median generation 1.5)"
        in lines
    )
    assert not any(line.startswith("seed ") for line in lines)  # no seed is >= 50 % torso at its latest
    assert "best walkers so far by type: torso 0 / hip 0 / knee 0 / ankle 2 of 2" in lines
    assert "their fitness: median 4.00 m, range 4.00-4.00 m" in lines
    assert lines[-1] == "best torso genome of any seed: 2.00 m (seed 0, generation 0)"


def test_interim_reading_names_the_seeds_torso_genomes_took_over():
    from ppdw_evolve.report import interim

    counts = np.zeros((2, 3, 4), dtype=np.int64)
    counts[0] = [[1, 1, 1, 1], [3, 1, 0, 0], [4, 0, 0, 0]]  # seed 0: torso takes over from generation 1
    counts[1] = [[1, 1, 1, 1], [0, 2, 1, 1], [1, 1, 1, 1]]  # seed 1: torso gone at 1, one back at 2
    ends = np.zeros((2, 3, 4, len(type_share.ENDS)), dtype=np.int64)
    ends[..., 0] = counts
    best = np.where(counts > 0, 0.1 * np.arange(1, 5)[None, None, :], np.nan)
    best[0, :, 0] = [0.2, 0.3, 0.5]
    s = type_share.TypeShares([7, 8], counts, ends, np.ones((2, 3), dtype=bool), best)
    lines = interim.interim_lines(s)
    assert ("torso genomes vanished (first generation without one) from 1 of 2 seeds (median generation 1); "
            "back in the latest generation of 1 of them (1-1 genomes)") in lines  # fmt: skip
    assert ("seed 7: torso 100 % of generation 2 (>= 50 % in 2 generations from 1); "
            "its best torso genome 0.50 m") in lines  # fmt: skip
    assert interim.best_so_far(s) == [(7, "torso", 0.5, 2), (8, "ankle", 0.4, 0)]
    assert "best walkers so far by type: torso 1 / hip 0 / knee 0 / ankle 1 of 2" in lines
    # seed 7: best of any type per generation 0.4 / 0.3 / 0.5 -> so far 0.4, 0.4, 0.5;
    # seed 8: 0.4 each generation (ankle); generation 1 has no torso genome, and that is no -inf
    np.testing.assert_allclose(interim.seed_best_so_far(s), [[0.4, 0.4, 0.5], [0.4, 0.4, 0.4]])
    i = lines.index("each seed's best genome so far (any type): median [range] over the seeds (m)")
    assert lines[i + 1 : i + 4] == ["0: 0.40 [0.40-0.40]", "2: 0.45 [0.40-0.50]", ""]  # every STEP-th + last
    assert interim.interim_lines(
        type_share.TypeShares([], counts[:0], ends[:0], np.ones((0, 3), bool), best[:0])
    ) == ["no generation committed yet"]


def test_interim_script_reads_a_live_database_and_its_archive(db, tmp_path):
    import subprocess
    import sys
    from pathlib import Path

    from ppdw_evolve.store import archive

    script = Path(__file__).resolve().parents[2] / "scripts" / "interim_reading.py"
    live = subprocess.run([sys.executable, str(script), "--db", str(db)], capture_output=True, text=True)
    assert live.returncode == 0, live.stderr
    archive.append(db, tmp_path / "archive")
    restored = subprocess.run(
        [sys.executable, str(script), "--archive", str(tmp_path / "archive")], capture_output=True, text=True
    )
    assert restored.returncode == 0, restored.stderr
    assert live.stdout == restored.stdout and live.stdout.startswith("2 seeds at generations 0-1..2")
    missing = subprocess.run(
        [sys.executable, str(script), "--db", str(tmp_path / "none.sqlite")], capture_output=True, text=True
    )
    assert missing.returncode == 1 and "none.sqlite: no such database" in missing.stderr
    assert not (tmp_path / "none.sqlite").exists()


def test_the_per_generation_tables_print_the_milestones_and_the_last_generation():
    from ppdw_evolve.report.markdown import milestone_generations

    assert milestone_generations(0) == []
    assert milestone_generations(1) == [0]
    assert milestone_generations(7) == [0, 1, 2, 5, 6]
    assert milestone_generations(11) == [0, 1, 2, 5, 10]  # the last one is a milestone: printed once
    assert milestone_generations(100) == [0, 1, 2, 5, 10, 20, 50, 99]
