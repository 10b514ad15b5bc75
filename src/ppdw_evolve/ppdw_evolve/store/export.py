"""The best genome of each seed as a genome file (``export`` CLI and the evolve node's ``export_dir``).

Writes ``DIR/best_seed<N>.json`` per seed: the best individual over all generations of that seed
(ties: earliest generation, lowest index) as::

    {"config": <config source path>, "config_data": <the run's effective config>, "config_name": ...,
     "body": ..., "seed": N, "generation": g, "index": i, "loci": [...],
     <every result key of that individual at top level>}

This is the genome format ``evaluate --genome``, ``sim`` and the gait player read (``loci`` and
``config_data``, else ``config``). ``config_data`` is the config the run actually used (with the
node's overrides of seeds, generations, population, duration), so re-evaluating the genome
reproduces its stored result even when the YAML file differs. The folder belongs to the run
(``ppdw_export.json``) and each seed's files are replaced as a whole:
:mod:`ppdw_evolve.store.export_folder`. No ROS needed.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from pathlib import Path

from ppdw_evolve.store.export_folder import export_set, run_identity
from ppdw_evolve.store.results import ResultsStore, StoreError

RESERVED_KEYS = ("config", "config_data", "config_name", "body", "seed", "generation", "index", "loci")


def genome_document(run_info: dict, best: dict) -> dict:
    """The genome JSON document of one best individual (see the module docstring)."""
    doc = {
        "config": run_info["config_source"],
        "config_data": {k: v for k, v in run_info["config"].items() if k != "source_path"},
        "config_name": run_info["config_name"],
        "body": run_info["body"],
        "seed": best["seed"],
        "generation": best["generation"],
        "index": best["index"],
        "loci": best["loci"],
    }
    clash = sorted(set(best["result"]) & set(RESERVED_KEYS))
    if clash:
        raise StoreError(f"result keys {clash} clash with genome file keys")
    doc.update(best["result"])
    return doc


def export_run(
    db: str | Path,
    out: str | Path,
    seeds: Sequence[int] | None = None,
    extras: Callable[[Path, dict], list[Path]] | None = None,
    option: str = "--out DIR",
) -> dict[Path, list[Path]]:
    """Write ``best_seed<N>.json`` for each seed (default: every seed in the db) as one export of
    the run into ``out`` (:mod:`ppdw_evolve.store.export_folder`: a folder of another run is
    refused with ExportFolderError, nothing written); ``extras(genome_path, doc)`` writes more
    files of that walker beside its genome and returns them. Returns genome path -> its extras,
    all in ``out``. ``option`` names the setting that picks another folder, for the error."""
    out = Path(out)
    with ResultsStore.open_readonly(db) as store:
        info = store.run_info()
        stored = store.seeds()
        wanted = list(stored) if seeds is None else [int(s) for s in seeds]
        missing = [s for s in wanted if s not in stored]
        if missing:
            raise StoreError(f"{db} has no committed generation for seeds {missing} (it has {stored})")
        docs = {s: genome_document(info, store.best_individual(s)) for s in wanted}
    written: dict[Path, list[Path]] = {}
    with export_set(out, run_identity(info, db), wanted, option) as staging:
        for seed, doc in docs.items():
            path = staging / f"best_seed{seed}.json"
            path.write_text(json.dumps(doc, indent=2) + "\n")
            more = extras(path, doc) if extras is not None else []
            written[out / path.name] = [out / p.name for p in more]
    return written


def export_best(
    db: str | Path, out: str | Path, seeds: Sequence[int] | None = None, option: str = "--out DIR"
) -> list[Path]:
    """:func:`export_run` without extras: the genome files' paths."""
    return list(export_run(db, out, seeds, option=option))
