"""This code computes, bit for bit, what the committed long runs computed (results/archive/<run>/).

A paper-budget run resumes on fresh clones over many sessions, each with the code main then holds. If a
change altered any episode's result, the resumed generations would come from another physics than the
earlier ones in the same database, silently. So a few stored genomes of every archived run (the best of
its first and of its last chunk that hold genomes, and two of its first generation) are evaluated again here, under the
conditions their generation drew, and must give the stored result JSON exactly. A change that is meant to
alter results must wait until the archived runs finish (or start them again)."""

from __future__ import annotations

import json
import lzma
from pathlib import Path

import pytest
from ppdw_sim.evaluate import evaluate_loci, evaluate_robust
from ppdw_sim.experiment.config import config_from_dict
from ppdw_sim.experiment.perturbation import generation_conditions

REPO = Path(__file__).resolve().parents[2]
MANIFESTS = sorted((REPO / "results/archive").glob("*/manifest.json"))


def _individuals(folder: Path, chunk: dict) -> list[dict]:
    block = json.loads(lzma.decompress((folder / chunk["file"]).read_bytes()))["tables"]["individual"]
    return [dict(zip(block["columns"], row, strict=True)) for row in block["rows"]]


def _picked(manifest: Path) -> list[tuple[str, dict]]:
    data = json.loads(manifest.read_text())
    # a chunk may hold only a session row (a complete run resumed with nothing left to evaluate)
    with_genomes = [c for c in data["chunks"] if c["rows"].get("individual", 0) > 0]
    first, last = with_genomes[0], with_genomes[-1]
    head = _individuals(manifest.parent, first)
    tail = head if last is first else _individuals(manifest.parent, last)
    seed0 = min(r["seed"] for r in head)
    opening = [r for r in head if r["seed"] == seed0 and r["generation"] == 0][:2]
    best = [max(head, key=lambda r: r["fitness"]), max(tail, key=lambda r: r["fitness"])]
    out = []
    for r in opening + best:
        if all(
            (r["seed"], r["generation"], r["idx"]) != (o["seed"], o["generation"], o["idx"]) for _, o in out
        ):
            out.append((f"{manifest.parent.name} seed {r['seed']} gen {r['generation']} idx {r['idx']}", r))
    return out


def _config(manifest: Path):
    data = json.loads(manifest.read_text())
    run = dict(zip(data["run"]["columns"], data["run"]["rows"][0], strict=True))
    stored = json.loads(run["config_json"])
    return config_from_dict({k: v for k, v in stored.items() if k != "source_path"})


CASES = [(m, row) for m in MANIFESTS for _, row in _picked(m)]


@pytest.mark.parametrize(("manifest", "row"), CASES, ids=[name for m in MANIFESTS for name, _ in _picked(m)])
def test_a_stored_genome_evaluates_to_its_stored_result(manifest, row):
    config, loci = _config(manifest), json.loads(row["loci"])
    if config.perturbations is None:  # nominal fitness: one episode
        fresh = evaluate_loci(config, loci)
    else:  # robust fitness: nominal + the generation's conditions, as the run loop submits them
        fresh = evaluate_robust(config, loci, generation_conditions(config, row["seed"], row["generation"]))
    assert json.dumps(fresh, sort_keys=True) == row["result"]


def test_every_archive_is_checked():
    """Each committed archive contributes its cases (an archive without a first generation would not)."""
    assert {m for m, _ in CASES} == set(MANIFESTS) and len(MANIFESTS) >= 1
