"""The model-choice sensitivity study (pure summaries + one simulation helper): what each setting
(fall rule, crawl rule, torque limit, motor gain) does to random genomes and to evolution.

Per setting (one exp2 results database each): the completion rate of random genomes by actuated
type, the best-type counts over seeds, the best distance per type, and the Table 8 classes of the
best walkers' compliant joints.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from ppdw_sim.description.body import WalkerSpec
from ppdw_sim.description.families import decode_for
from ppdw_sim.description.genome import SINGLE_ACTUATOR_CHOICES, random_loci
from ppdw_sim.experiment.config import ExperimentConfig
from ppdw_sim.simulation import Episode

from ppdw_evolve.report import paper
from ppdw_evolve.report.data import (
    CLASSES,
    RunData,
    classify_compliance,
    compliant_sets,
    finite,
)
from ppdw_evolve.report.exp2 import single_actuator_type
from ppdw_evolve.report.tables import random_class_shares

TYPES = paper.TABLE10_TYPES
BODY = "biped_single_actuator"


@dataclass
class RandomCompletion:
    """Random genomes of one setting: per actuated type, how many there were, completed, went forward."""

    total: Counter = field(default_factory=Counter)
    completed: Counter = field(default_factory=Counter)
    forward: Counter = field(default_factory=Counter)  # completed and distance > FORWARD_M
    terminations: Counter = field(default_factory=Counter)
    classes: Counter = field(default_factory=Counter)  # Table 8 classes of their compliant joint sets


FORWARD_M = 0.1


def random_completion(config: ExperimentConfig, n: int, seed: int) -> RandomCompletion:
    """Evaluate n random genomes (numpy Generator from seed) under config."""
    rng = np.random.default_rng(seed)
    out = RandomCompletion()
    for _ in range(n):
        loci = random_loci(config.body, rng).tolist()
        spec = decode_for(config, loci)
        r = Episode(spec, config).run().to_dict()  # what evaluate_loci does, without decoding twice
        t = SINGLE_ACTUATOR_CHOICES[int(spec.parameters["actuated_set"])]
        for c in compliant_sets(spec).values():
            out.classes[classify_compliance(c.elasticity, c.viscosity)] += 1
        out.total[t] += 1
        out.terminations[r["terminated"] or "completed"] += 1
        if r["terminated"] is None:
            out.completed[t] += 1
            if (finite(r.get("distance_m")) or 0.0) > FORWARD_M:
                out.forward[t] += 1
    return out


def trunk_contact_share(spec: WalkerSpec, config: ExperimentConfig) -> float:
    """Share of the episode's steps (re-simulated under config) in which a trunk link touches the ground."""
    touching: list[bool] = []

    def frame(_t, world, *_rest) -> None:
        touching.append(world.trunk_touches_ground())

    Episode(spec, config).run(on_frame=frame)
    return sum(touching) / len(touching) if touching else 0.0


@dataclass
class SettingSummary:
    """One setting's evolution results (best walker per seed)."""

    name: str
    description: str
    seeds: int
    best_types: Counter
    best_completed: Counter  # best walkers that completed their episode, by type
    best_distance: dict[str, float | None]  # best completed (plausible) distance per type (m)
    classes: Counter  # Table 8 classes of the completed best walkers' compliant joint sets
    mean_best_m: float | None
    crawlers: int = 0  # completed best walkers whose trunk touches the ground in > 10 % of the steps

    @property
    def free_or_suspension_share(self) -> float | None:
        """(free + suspension) / all compliant sets of the completed best walkers."""
        n = sum(self.classes.values())
        return (self.classes["free"] + self.classes["suspension"]) / n if n else None

    @property
    def torso_seed_share(self) -> float:
        """Share of seeds whose best walker is torso-actuated."""
        return self.best_types["torso"] / self.seeds if self.seeds else 0.0


CRAWL_SHARE = 0.1


def summarize(run: RunData, check_crawling: bool = True) -> SettingSummary:
    """A setting's summary from its (single-actuator) run; check_crawling re-simulates the best walkers."""
    types: Counter = Counter()
    completed: Counter = Counter()
    classes: Counter = Counter()
    best: dict[str, float | None] = {t: None for t in TYPES}
    crawlers = 0
    for w in run.walkers:
        t = single_actuator_type(w)
        types[t] += 1
        if w.plausible_walker:
            completed[t] += 1
            d = finite(w.result.get("distance_m"))
            if d is not None and (best[t] is None or d > best[t]):
                best[t] = d
            for c in compliant_sets(w.spec).values():
                classes[classify_compliance(c.elasticity, c.viscosity)] += 1
            if check_crawling and trunk_contact_share(w.spec, run.config) > CRAWL_SHARE:
                crawlers += 1
    fits = [w.fitness for w in run.walkers]
    return SettingSummary(
        name=run.config.name,
        description=run.config.description,
        seeds=len(run.walkers),
        best_types=types,
        best_completed=completed,
        best_distance=best,
        classes=classes,
        mean_best_m=float(np.mean(fits)) if fits else None,
        crawlers=crawlers,
    )


def _f(x: float | None, digits: int = 2) -> str:
    return "-" if x is None else f"{x:.{digits}f}"


def fixed_share_lines(summaries: Sequence[SettingSummary], randoms: dict[str, RandomCompletion]) -> list[str]:
    """How many random compliant joint sets are already "fixed": the decoder's exact share, and the
    counts over these random genomes' compliant sets (per setting: the same genomes, so the same counts)."""
    exact = random_class_shares(BODY)
    lines = [
        "Table 8 classes of random compliant joint sets. Decoder (exact over the 201 x 201 uniform locus pairs): "
        + ", ".join(f"{100 * exact[c]:.1f} % {c}" for c in CLASSES) + ".",
    ]  # fmt: skip
    r = next((randoms[s.name] for s in summaries if s.name in randoms), None)
    n = sum(r.classes.values()) if r is not None else 0
    if n:  # every setting draws the same random genomes (same seed, same body): one count
        counts = " / ".join(str(r.classes[c]) for c in CLASSES)
        lines.append(f"Sampled: the {sum(r.total.values())} random genomes' {n} compliant joint sets are free / "
                     f"suspension / fixed {counts} ({100 * r.classes['fixed'] / n:.0f} % fixed).")  # fmt: skip
    return lines


def markdown_tables(
    summaries: Sequence[SettingSummary], randoms: dict[str, RandomCompletion], n_random: int
) -> str:
    """The study's tables (Markdown)."""
    lines = [
        f"### Random genomes ({n_random} per setting, same seed): completed the episode / went forward "
        f"> {FORWARD_M} m, by actuated type",
        "",
        "| setting | " + " | ".join(TYPES) + " | all completed | terminations |",
        "|---" * (len(TYPES) + 3) + "|",
    ]
    for s in summaries:
        r = randoms.get(s.name)
        if r is None:
            continue
        cells = [f"{r.completed[t]}/{r.total[t]} ({r.forward[t]})" for t in TYPES]
        term = ", ".join(f"{k} {v}" for k, v in sorted(r.terminations.items()))
        lines.append(f"| {s.name} | " + " | ".join(cells) + f" | {sum(r.completed.values())} | {term} |")
    lines += ["", *fixed_share_lines(summaries, randoms)]
    lines += [
        "",
        "### Evolution: best walker of each seed",
        "",
        f"'completed': best walkers that ran the whole episode; 'trunk on the ground': of those, how many drag "
        f"a trunk link (torso / hip) on the ground in more than {100 * CRAWL_SHARE:.0f} % of their steps (re-simulated).",
        "",
        "| setting | seeds | best type: " + " / ".join(TYPES) + " | completed | best distance (m): "
        + " / ".join(TYPES) + " | mean best fitness (m) | trunk on the ground | Table 8 free / susp. / fixed | free+susp. |",
        "|---|---|---|---|---|---|---|---|---|",
    ]  # fmt: skip
    for s in summaries:
        types = " / ".join(str(s.best_types[t]) for t in TYPES)
        done = sum(s.best_completed.values())
        dist = " / ".join(_f(s.best_distance[t]) for t in TYPES)
        cls = " / ".join(str(s.classes[c]) for c in ("free", "suspension", "fixed"))
        share = s.free_or_suspension_share
        lines.append(
            f"| {s.name} | {s.seeds} | {types} | {done} | {dist} | {_f(s.mean_best_m)} | {s.crawlers}/{done} | {cls} | "
            f"{'-' if share is None else f'{100 * share:.0f} %'} |"
        )
    return "\n".join(lines) + "\n"
