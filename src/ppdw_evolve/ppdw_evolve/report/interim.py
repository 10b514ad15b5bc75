"""An interim reading of a run still in progress (exp2's single-actuator runs and exp1's free joint
types): the numbers the replication README's "interim reading" paragraphs quote, from the database
(or its archive) alone.

Not a report: no re-simulation, no convergence check. Each seed's best walker *so far* is the genome
with the highest fitness in any of its committed generations, and its type is the actuated type that
genome decodes to.
"""

from __future__ import annotations

import numpy as np
from ppdw_sim.description.genome import BIPED_SETS

from ppdw_evolve.report.actuation_count import TYPES as PAPER_TYPES
from ppdw_evolve.report.actuation_count import ActuationCounts, paper_type_counts, type_count
from ppdw_evolve.report.data import paper_types
from ppdw_evolve.report.markdown import pct
from ppdw_evolve.report.type_share import END_LABELS, ENDS, TYPES, TypeShares

STEP = 5
"""Generations between the rows of the interim tables (plus generation 0 and the latest)."""


def _gens(shares: TypeShares) -> list[int]:
    """Generation 0, every STEP-th and the last generation every seed has committed."""
    common = int(shares.committed.all(axis=0).sum()) if shares.seeds else 0
    last = max(common - 1, 0)
    return sorted({*range(0, last + 1, STEP), last})


def best_so_far(shares: TypeShares) -> list[tuple[int, str, float, int]]:
    """Per seed: (seed, actuated type, fitness in m, generation) of its best genome so far (the first
    generation and type in TYPES order on a tie); seeds with no committed generation are left out."""
    out = []
    for i, seed in enumerate(shares.seeds):
        best = _unset_lowest(shares.best[i])  # (generations, types)
        if not np.isfinite(best).any():
            continue
        g, t = np.unravel_index(int(np.argmax(best)), best.shape)
        out.append((seed, TYPES[t], float(best[g, t]), int(g)))
    return out


def seed_best_so_far(shares: TypeShares) -> np.ndarray:
    """(seeds, generations): each seed's best fitness (m) of any type up to and including each
    generation (what its fitness curve's best-so-far is); NaN before its first committed generation
    and after its last. Comparable across runs, pinned or not, where a type's median best is not."""
    best = _unset_lowest(shares.best).max(axis=2)
    so_far = np.maximum.accumulate(best, axis=1)
    return np.where(shares.committed & np.isfinite(so_far), so_far, np.nan)


def _m(x: float) -> str:
    return "-" if not np.isfinite(x) else f"{x:.2f}"


def _unset_lowest(best: np.ndarray) -> np.ndarray:
    """``best`` with NaN (no genome of that type) as -inf, so argmax skips it."""
    return np.where(np.isfinite(best), best, -np.inf)


def interim_lines(shares: TypeShares) -> list[str]:
    """Plain-text lines: the population's composition, completion and best fitness per type at every
    STEP-th generation, how each type's episodes ended in the last of them, when torso genomes
    vanished, and the seeds' best walkers so far by type."""
    if not shares.seeds or not shares.committed.any():
        return ["no generation committed yet"]
    latest = [int(np.flatnonzero(c)[-1]) for c in shares.committed]
    genomes = int(shares.counts.sum())
    lines = [
        f"{len(shares.seeds)} seeds at generations 0-{min(latest)}..{max(latest)} ({genomes:,} genomes)",
        "",
        "generation | " + " | ".join(f"{t} share" for t in TYPES) + " | "
        + " | ".join(f"{t} completed" for t in TYPES) + " | "
        + " | ".join(f"{t} median best (m)" for t in TYPES),
    ]  # fmt: skip
    mean, ended = shares.mean_share(), shares.end_share()
    med, _present = shares.median_best()
    gens = _gens(shares)
    for g in gens:
        cells = [pct(mean[g, t]) for t in range(len(TYPES))]
        cells += [pct(ended[g, t, 0]) for t in range(len(TYPES))]
        cells += [_m(med[g, t]) for t in range(len(TYPES))]
        lines.append(f"{g} | " + " | ".join(cells))
    g = gens[-1]
    lines += ["", f"how episodes ended in generation {g} (pooled over seeds):"]
    for t, kind in enumerate(TYPES):
        ends = ", ".join(f"{END_LABELS[e]} {pct(ended[g, t, j])}" for j, e in enumerate(ENDS))
        lines.append(f"{kind}: {ends}")
    so_far = seed_best_so_far(shares)
    lines += ["", "each seed's best genome so far (any type): median [range] over the seeds (m)"]
    lines += [
        f"{g}: {_m(float(np.median(so_far[:, g])))} [{_m(float(so_far[:, g].min()))}-{_m(float(so_far[:, g].max()))}]"
        for g in gens
    ]
    torso = TYPES.index("torso")
    gone = shares.first_absent("torso")
    lost = sorted(g for g in gone.values() if g is not None)
    rows = range(len(shares.seeds))
    back = [int(shares.counts[i, latest[i], torso]) for i in rows if gone[shares.seeds[i]] is not None]
    back = [n for n in back if n > 0]
    lines += [
        "",
        f"torso genomes vanished (first generation without one) from {len(lost)} of {len(shares.seeds)} seeds"
        + (f" (median generation {np.median(lost):g})" if lost else "")
        + (f"; back in the latest generation of {len(back)} of them ({min(back)}-{max(back)} genomes)" if back else ""),
    ]  # fmt: skip
    share = shares.share()
    trapped = [i for i in rows if share[i, latest[i], torso] >= 0.5]
    for i in trapped:
        seed = shares.seeds[i]
        run = np.flatnonzero(shares.committed[i] & (share[i, :, torso] >= 0.5))
        lines.append(
            f"seed {seed}: torso {pct(share[i, latest[i], torso])} of generation {latest[i]} (>= 50 % in "
            f"{run.size} generations from {int(run[0])}); its best torso genome {_m(shares.best[i, latest[i], torso])} m"
        )
    best = best_so_far(shares)
    counts = {t: sum(1 for b in best if b[1] == t) for t in TYPES}
    fitness = np.array([b[2] for b in best])
    lines += [
        "",
        "best walkers so far by type: " + " / ".join(f"{t} {counts[t]}" for t in TYPES) + f" of {len(best)}",
        f"their fitness: median {_m(float(np.median(fitness)))} m, range {_m(fitness.min())}-{_m(fitness.max())} m",
    ]
    t_best = _unset_lowest(shares.best[:, :, torso])
    if np.isfinite(t_best).any():
        i, g = np.unravel_index(int(np.argmax(t_best)), t_best.shape)
        lines.append(
            f"best torso genome of any seed: {_m(float(t_best[i, g]))} m (seed {shares.seeds[i]}, generation {g})"
        )
    return lines


def exp1_lines(counts: ActuationCounts) -> list[str]:
    """Plain-text lines of an exp1 run (each joint set's type free) in progress: the actuated types
    of the population and of the seeds' generation bests, each set's actuated share and each seed's
    best fitness so far at every STEP-th generation, and the seeds' best walkers so far."""
    committed = counts.genomes > 0
    if not counts.seeds or not committed.any():
        return ["no generation committed yet"]
    latest = [int(np.flatnonzero(c)[-1]) for c in committed]
    common = int(committed.all(axis=0).sum())
    gens = sorted({*range(0, max(common - 1, 0) + 1, STEP), max(common - 1, 0)})
    mean, share = counts.mean_types(), counts.set_share()
    best = np.where(committed, counts.best_fitness, -np.inf)
    so_far = np.maximum.accumulate(best, axis=1)
    lines = [
        f"{len(counts.seeds)} seeds at generations 0-{min(latest)}..{max(latest)} ({int(counts.genomes.sum()):,} genomes)",
        "",
        "generation | actuated types: population mean | generation bests' mean | "
        + " | ".join(f"{s} actuated" for s in BIPED_SETS) + " | each seed's best so far (m): median [range]",
    ]  # fmt: skip
    for g in gens:
        cells = [_m(float(np.nanmean(mean[:, g]))), _m(counts.best_mean(g)), *(pct(x) for x in share[g])]
        cells.append(
            f"{_m(float(np.median(so_far[:, g])))} [{_m(so_far[:, g].min())}-{_m(so_far[:, g].max())}]"
        )
        lines.append(f"{g} | " + " | ".join(cells))
    walkers = []  # per seed: its best genome over the committed generations (the first on a tie)
    for i in range(len(counts.seeds)):
        g = int(np.argmax(best[i]))
        walkers.append((float(best[i, g]), counts.best_sets[i, g]))
    n_types = [type_count(sets) for _, sets in walkers]
    fitness = np.array([f for f, _ in walkers])
    hip = sum(1 for _, sets in walkers if "hip" in paper_types(sets))
    torso = sum(1 for _, sets in walkers if "torso" in sets)
    paper = paper_type_counts()
    return lines + [
        "",
        f"best walkers so far ({len(walkers)} seeds): hip (upper or lower) actuated in {hip}, torso in {torso}",
        "their actuated types: " + ", ".join(f"{k}: {n_types.count(k)}" for k in range(len(PAPER_TYPES) + 1))
        + f" (mean {np.mean(n_types):.2f}; the paper's best 9: "
        + ", ".join(f"{k}: {paper.count(k)}" for k in range(len(PAPER_TYPES) + 1)) + f", mean {np.mean(paper):.2f})",
        f"their fitness: median {_m(float(np.median(fitness)))} m, range {_m(fitness.min())}-{_m(fitness.max())} m",
    ]  # fmt: skip
