"""Table 8's classes over the whole population (report/class_share.py), on hand-made genomes."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import numpy as np
from ppdw_evolve.report import class_share
from ppdw_evolve.report.data import load_run
from ppdw_evolve.store.results import ResultsStore
from ppdw_sim.experiment.config import config_from_dict
from sim_fixtures import named_loci

SETS = ("upper_hip", "lower_hip", "knee", "ankle")


def biped(compliant: dict[str, tuple[float, float]]) -> list[float]:
    """A biped genome: the named sets compliant with (elasticity, viscosity) loci, the rest actuated."""
    exact = {f"{s}.actuated": -1.0 if s in compliant else 1.0 for s in SETS}
    for s, (e, v) in compliant.items():
        exact |= {f"{s}.elasticity": e, f"{s}.viscosity": v}
    return named_loci("biped", exact=exact)


FREE, SUSPENSION, FIXED = (-1.0, -1.0), (0.3, -1.0), (1.0, 0.0)  # Ce 0.01 / 79 / 1e4 N m/rad


def test_each_compliant_set_is_counted_once_in_its_class():
    assert class_counts([biped({"knee": SUSPENSION})]) == Counter(suspension=1)
    genomes = [biped({"knee": FREE, "ankle": FIXED}), biped({}), biped(dict.fromkeys(SETS, FIXED))]
    assert class_counts(genomes) == Counter(free=1, fixed=5)


def class_counts(genomes):
    return class_share.class_counts(config_from_dict({"name": "c", "body": "biped"}), genomes)


def test_milestone_generations_of_a_run_and_its_last_are_counted(tmp_path):
    cfg = config_from_dict(
        {"name": "c", "body": "biped", "ga": {"seeds": 2, "generations": 4, "population": 2}}
    )
    path = tmp_path / "c.sqlite"
    pops = {0: [{"knee": FREE}, {"knee": FREE}], 1: [{"knee": FREE}, {"knee": FIXED}],
            2: [{"knee": SUSPENSION}, {}], 3: [{"ankle": FIXED}, {"ankle": FIXED}]}  # fmt: skip
    with ResultsStore.create(path, cfg) as store:
        for seed in (0, 1):
            for gen, pop in pops.items():
                if seed == 1 and gen == 3:
                    continue  # seed 1 is a generation behind
                loci = np.array([biped(c) for c in pop])
                store.commit_generation(seed, gen, loci, [{"fitness": 1.0, "terminated": None}] * 2)
    counts = class_share.read_class_counts(path, cfg)
    assert sorted(counts) == [0, 1, 2, 3]  # milestones 0, 1, 2 and the last committed, 3
    assert counts[0] == (4, Counter(free=4)) and counts[1] == (4, Counter(free=2, fixed=2))
    assert counts[2] == (4, Counter(suspension=2)) and counts[3] == (2, Counter(fixed=2))
    text = "\n".join(class_share.section(load_run(str(path))))
    assert "| 0 | 4 | 4 | 4 | 0 | 0 | 100 % | 100 % |" in text
    assert "| 2 | 4 | 2 | 0 | 2 | 0 | 0 % | 100 % |" in text
    assert "| random genome (decoder, exact) | - | - | 25 % | 8 % | 67 % | 25 % | 33 % |" in text


def test_a_body_without_compliant_genes_has_no_section(tmp_path):
    cfg = config_from_dict(
        {"name": "a", "body": "biped_active", "ga": {"seeds": 1, "generations": 1, "population": 2}}
    )
    path = tmp_path / "a.sqlite"
    with ResultsStore.create(path, cfg) as store:
        loci = np.zeros((2, len(named_loci("biped_active"))))
        store.commit_generation(0, 0, loci, [{"fitness": 1.0, "terminated": None}] * 2)
    assert class_share.section(load_run(str(path))) == []


def test_a_kit_run_is_decoded_with_its_config_as_the_run_was(tmp_path):
    """The bottle kit's body needs its config's kit and actuator blocks (families.decode_for); the demo's
    report counts its population too."""
    from ppdw_sim.description.genome import genome_length
    from ppdw_sim.experiment.config import load_config

    cfg = load_config(Path(__file__).resolve().parents[2] / "configs" / "bottle_ppdw.yaml")
    rng = np.random.default_rng(0)
    genomes = [rng.integers(-100, 101, size=genome_length(cfg.body)) / 100.0 for _ in range(20)]
    counts = class_share.class_counts(cfg, genomes)
    assert sum(counts.values()) > 0 and set(counts) <= {"free", "suspension", "fixed"}
