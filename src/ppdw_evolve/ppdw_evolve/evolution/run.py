"""The run loop: for each seed, ask -> evaluate -> tell -> commit, resuming from the store; the
generations of several seeds are in flight at once (``concurrent_seeds``).

Pure (no ROS): the evolve node builds a config, an :class:`~ppdw_evolve.evaluation.base.Evaluator` and a
:class:`~ppdw_evolve.store.results.ResultsStore` and calls :func:`run_evolution`.

Resume: a seed whose last committed generation is ``g`` is continued by rebuilding the GA from the
stored population and fitnesses of ``g`` (the GA's randomness depends only on seed and generation,
see :mod:`ppdw_evolve.evolution.ga`); the rebuilt next population is checked against the digest stored with
``g``. A seed with all its generations committed is skipped.
"""

from __future__ import annotations

import dataclasses
import logging
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from ppdw_sim.experiment.perturbation import generation_conditions

from ppdw_evolve.evaluation.base import Evaluator, check_results
from ppdw_evolve.evaluation.batch import Batch
from ppdw_evolve.evolution.ga import ElitistGA, population_digest, to_levels
from ppdw_evolve.evolution.progress import GenerationProgress, format_progress
from ppdw_evolve.store.results import ResultsStore, StoreError

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class GenerationRecord:
    """Passed to ``on_generation`` after a generation is committed."""

    seed: int
    generation: int
    loci: np.ndarray
    """Population of this generation, shape (population, n_loci)."""
    results: list[dict]
    """Result dicts by index."""
    best_loci: list[float]
    """Best genome of this seed so far (over all generations, ties: earliest)."""
    best_result: dict
    best_generation: int
    best_index: int


def generation_record(store: ResultsStore, seed: int, generation: int) -> GenerationRecord:
    """The :class:`GenerationRecord` of a committed generation, rebuilt from the store (what
    ``on_generation`` got when it was committed: same loci, results and best so far)."""
    loci, results = store.population(seed, generation)
    best = store.best_individual(seed, up_to_generation=generation)
    assert best is not None  # the generation itself is committed
    return GenerationRecord(seed, generation, loci, results, best["loci"], best["result"], best["generation"],
                            best["index"])  # fmt: skip


@dataclass(frozen=True)
class EvolutionOutcome:
    """What :func:`run_evolution` returns."""

    best: dict[int, dict | None]
    """Per requested seed: ``store.best_individual(seed)`` (None if nothing committed)."""
    stopped: bool
    """True if ``stop_flag`` ended the run before every seed finished."""
    generations_run: int
    """Generations evaluated and committed in this call."""


def _is_set(stop_flag: Any) -> bool:
    if stop_flag is None:
        return False
    if hasattr(stop_flag, "is_set"):
        return bool(stop_flag.is_set())
    return bool(stop_flag())


def _resume_ga(
    store: ResultsStore, seed: int, last: int, n_loci: int, ga_cfg: Any, fixed: dict[int, float]
) -> tuple[ElitistGA, list[dict]]:
    """The GA at generation ``last + 1`` rebuilt from the stored generation ``last``."""
    loci, results = store.population(seed, last)
    if loci.shape != (ga_cfg.population, n_loci):
        raise StoreError(
            f"seed {seed} generation {last} in {store.path} has loci of shape {loci.shape}, "
            f"expected ({ga_cfg.population}, {n_loci})"
        )
    try:
        ga = ElitistGA.from_population(loci, last, ga_cfg.crossover_rate, ga_cfg.mutation_rate, seed, fixed)
    except ValueError as exc:
        raise StoreError(
            f"cannot resume seed {seed} after generation {last} in {store.path}: {exc}"
        ) from None
    ga.ask()
    ga.tell([float(r["fitness"]) for r in results])
    state = store.ga_state(seed, last)
    if state is not None and state.get("next_population_sha256") != population_digest(ga.population):
        raise StoreError(
            f"cannot resume seed {seed} after generation {last}: the rebuilt population differs from the "
            "stored digest (was the GA code changed since the run started?)"
        )
    return ga, results


@dataclass
class _SeedRun:
    """One seed in the run loop: its GA, best so far, result cache and the generation in flight."""

    seed: int
    seed_index: int
    ga: ElitistGA
    best: dict | None
    cache: dict[bytes, dict] | None
    loci: np.ndarray | None = None
    parents: np.ndarray | None = None
    copied: np.ndarray | None = None
    keys: list[bytes] | None = None
    todo: list[bytes] | None = None
    t0: float = 0.0


def _submit(evaluator: Evaluator, run: _SeedRun, config: Any = None) -> Batch:
    """Ask the seed's GA for its generation and submit what must be evaluated (cache: unseen genomes).

    ``config`` (robust fitness, a config with ``perturbations``): the batch is evaluated under the
    generation's conditions, drawn from (seed, generation); None: nominal.
    """
    run.t0 = time.perf_counter()
    conditions = None if config is None else generation_conditions(config, run.seed, run.ga.generation)
    run.loci = run.ga.ask()
    run.parents, run.copied = run.ga.parents, run.ga.copied
    if conditions is not None:
        batch = evaluator.submit(run.loci, conditions)  # every genome under this generation's conditions
    elif run.cache is None:
        batch = evaluator.submit(run.loci)
    else:
        run.keys = [row.tobytes() for row in to_levels(run.loci)]
        todo: dict[bytes, int] = {}
        for i, k in enumerate(run.keys):
            if k not in run.cache and k not in todo:
                todo[k] = i
        run.todo = list(todo)
        batch = evaluator.submit(run.loci[list(todo.values())]) if todo else Batch(run.loci[:0])
    batch.tag = run
    return batch


def _results(run: _SeedRun, batch: Batch) -> tuple[list[dict], int]:
    """Results by index of the finished generation and the number of evaluations run."""
    assert run.loci is not None and batch.results is not None
    fresh = check_results(batch.results, len(batch.genomes))
    if run.cache is None:
        return fresh, len(fresh)
    assert run.keys is not None and run.todo is not None
    run.cache.update(zip(run.todo, fresh, strict=True))
    results = [run.cache[k] for k in run.keys]
    keep = set(run.keys)
    for k in [k for k in run.cache if k not in keep]:
        del run.cache[k]
    return results, len(run.todo)


def _start(store: ResultsStore, seed: int, seed_index: int, last: int | None, n_loci: int, ga_cfg: Any,
           reuse: bool, fixed: dict[int, float]) -> _SeedRun:  # fmt: skip
    """The seed's run state: a new GA, or the one rebuilt from its last committed generation."""
    cache: dict[bytes, dict] | None = {} if reuse else None
    if last is None:
        ga = ElitistGA(n_loci, ga_cfg.population, ga_cfg.crossover_rate, ga_cfg.mutation_rate, seed, fixed)
        return _SeedRun(seed, seed_index, ga, None, cache)
    ga, prev = _resume_ga(store, seed, last, n_loci, ga_cfg, fixed)
    if cache is not None:
        prev_loci, _ = store.population(seed, last)
        cache.update(zip((r.tobytes() for r in to_levels(prev_loci)), prev, strict=True))
    log.info("seed %d: resuming after generation %d", seed, last)
    return _SeedRun(seed, seed_index, ga, store.best_individual(seed), cache)


def run_evolution(
    config: Any,
    evaluator: Evaluator,
    store: ResultsStore,
    seeds: Sequence[int],
    progress: Callable[[GenerationProgress], None] | None = None,
    on_generation: Callable[[GenerationRecord], None] | None = None,
    stop_flag: Any = None,
    *,
    n_loci: int | None = None,
    reuse_elite_results: bool = False,
    concurrent_seeds: int = 0,
) -> EvolutionOutcome:
    """Evolve every seed in ``seeds`` for ``config.ga.generations`` generations, committing each one.

    ``concurrent_seeds`` (0 = all): how many seeds have a generation in flight at once. Each seed's
    next generation is submitted as soon as its previous one is committed, so generations of
    different seeds complete interleaved; each seed's results, and so the database, are the same
    as one seed after another (``concurrent_seeds=1``).
    ``progress`` gets a :class:`GenerationProgress` per generation (default: log the formatted line).
    ``stop_flag`` (an ``Event``-like with ``is_set()`` or a callable) is checked before each
    generation is submitted; once set, generations in flight are cancelled (not committed).
    ``n_loci`` defaults to ``ppdw_sim.description.genome.genome_length(config.body)``.
    ``reuse_elite_results`` evaluates only genomes not seen in the previous generation (the kept half
    and unchanged copies reuse their results; valid because evaluation is deterministic).
    ``config.pinned_loci()`` (``ga.fixed_loci`` / ``ga.actuated_type``) are held by every genome.
    With ``config.perturbations`` every generation is evaluated under its own conditions, drawn from
    (seed, generation) (``ppdw_sim.experiment.perturbation.generation_conditions``), so nothing is reused.
    """
    ga_cfg = config.ga
    seeds = [int(s) for s in seeds]
    if len(set(seeds)) != len(seeds) or any(s < 0 for s in seeds):
        raise ValueError(f"seeds must be distinct non-negative integers, got {seeds}")
    if int(concurrent_seeds) != concurrent_seeds or concurrent_seeds < 0:
        raise ValueError(f"concurrent_seeds must be an integer >= 0 (0 = all), got {concurrent_seeds!r}")
    if n_loci is None:
        from ppdw_sim.description.genome import genome_length

        n_loci = genome_length(config.body)
    pins = getattr(config, "pinned_loci", None)  # ga.fixed_loci / ga.actuated_type (ExperimentConfig)
    fixed: dict[int, float] = pins() if callable(pins) else {}
    total_gens = int(ga_cfg.generations)
    if total_gens < 1:
        raise ValueError(f"generations must be >= 1, got {total_gens}")
    done_before = {s: store.last_generation(s) for s in seeds}
    remaining = sum(
        total_gens - (0 if g is None else g + 1) for g in done_before.values() if g is None or g < total_gens
    )
    perturbed = getattr(config, "perturbations", None) is not None
    reuse = reuse_elite_results and not perturbed  # other conditions each generation: nothing reusable
    waiting: list[tuple[int, int]] = []
    for seed_index, seed in enumerate(seeds):
        last = done_before[seed]
        if last is not None and last >= total_gens - 1:
            log.info("seed %d: all %d generations already committed", seed, total_gens)
        else:
            waiting.append((seed_index, seed))
    limit = len(waiting) if concurrent_seeds == 0 else int(concurrent_seeds)
    session_evals, gens_run, started = 0, 0, time.perf_counter()
    stopped = False
    in_flight: list[Batch] = []

    def submit_next(run: _SeedRun) -> None:
        nonlocal stopped
        if _is_set(stop_flag):
            stopped = True
        else:
            in_flight.append(_submit(evaluator, run, config if perturbed else None))

    try:
        while True:
            while not stopped and waiting and len(in_flight) < limit:
                seed_index, seed = waiting.pop(0)
                run = _start(store, seed, seed_index, done_before[seed], n_loci, ga_cfg, reuse, fixed)
                submit_next(run)
            if stopped or not in_flight:
                break
            batch = next((b for b in in_flight if b.done), None) or evaluator.wait_first(in_flight)
            in_flight.remove(batch)
            run = batch.tag
            results, evals = _results(run, batch)
            info, record = _commit(store, run, results, evals, total_gens)
            gens_run += 1
            remaining -= 1
            session_evals += evals
            elapsed = time.perf_counter() - started
            info = dataclasses.replace(
                info,
                evals_per_s=session_evals / elapsed if elapsed > 0 else math.inf,
                eta_s=remaining * elapsed / gens_run,
                n_seeds=len(seeds),
            )
            if progress is None:
                log.info("%s", format_progress(info))
            else:
                progress(info)
            if on_generation is not None:
                on_generation(record)
            if run.ga.generation < total_gens:
                submit_next(run)
    finally:
        if in_flight:
            evaluator.cancel(in_flight)
    return EvolutionOutcome({s: store.best_individual(s) for s in seeds}, stopped, gens_run)


def _commit(
    store: ResultsStore, run: _SeedRun, results: list[dict], evals: int, total_gens: int
) -> tuple[GenerationProgress, GenerationRecord]:
    """Tell the GA, commit the generation, update the best so far; its progress line and record."""
    assert run.loci is not None
    generation, loci = run.ga.generation, run.loci
    fitness = [float(r["fitness"]) for r in results]
    run.ga.tell(fitness)
    store.commit_generation(
        run.seed, generation, loci, results, parents=run.parents, copied=run.copied, evals=evals,
        wall_time_s=time.perf_counter() - run.t0,
        ga_state={"generation": run.ga.generation, "next_population_sha256": population_digest(run.ga.population)},
    )  # fmt: skip
    i_best = int(np.argmax(fitness))
    if run.best is None or fitness[i_best] > float(run.best["result"]["fitness"]):
        run.best = {"seed": run.seed, "generation": generation, "index": i_best, "loci": loci[i_best].tolist(),
                    "result": results[i_best]}  # fmt: skip
    best = run.best
    info = GenerationProgress(
        seed=run.seed, generation=generation, generations=total_gens, best=max(fitness),
        mean=float(np.mean(fitness)), worst=min(fitness), best_so_far=float(best["result"]["fitness"]),
        evals=evals, evals_per_s=math.inf, eta_s=0.0, seed_index=run.seed_index, n_seeds=1,
    )  # fmt: skip
    record = GenerationRecord(run.seed, generation, loci, results, best["loci"], best["result"],
                              best["generation"], best["index"])  # fmt: skip
    return info, record
