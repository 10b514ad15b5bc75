"""Convergence study: is an evolved walk a property of the robot, or of the time step and the engine?

Each walker is re-simulated nominally (no perturbation, no latency, no push) at its config's time step
dt scaled by every factor of :data:`DT_FACTORS` (dt, dt/2, dt/4, dt/10), in every registered engine
(``ppdw_sim.engines.ENGINE_NAMES``); each episode gives its forward distance (m), its termination and
its mean speed (distance / simulated time, m/s).

**Converged** (issue 22): the nominal episode (own engine, own dt) completes (no termination) with a
forward distance > 0, and both the run at dt/2 (same engine) and the run in the other engine (at the
walker's own dt) complete, go forward and keep between :data:`KEPT_MIN` and :data:`KEPT_MAX` (70-143 %,
i.e. within a factor 1/0.7 either way) of the nominal distance. The dt/4 and dt/10 runs are shown, not
judged. :func:`converged` is the whole rule, on plain numbers.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

from ppdw_sim.engines import ENGINE_NAMES, other_engine
from ppdw_sim.experiment.config import ConfigError, config_from_dict

from ppdw_evolve.report import markdown as md
from ppdw_evolve.report.robustness import run_variants

KEPT_MIN = 0.70
"""Smallest fraction of the nominal distance a converged walker keeps at dt/2 and in the other engine."""
KEPT_MAX = 1.43
"""Largest such fraction (about 1 / KEPT_MIN: the same factor up as down)."""
DT_FACTORS: tuple[float, ...] = (1.0, 0.5, 0.25, 0.1)
"""Time-step factors of the sweep (x the config's physics.timestep_s): dt, dt/2, dt/4, dt/10."""
HALF = 0.5
"""The factor the definition judges (dt/2); 1.0 and HALF are always part of a study."""

Key = tuple[str, str, float]
"""(walker name, engine, dt factor) of one episode."""


def dt_label(factor: float) -> str:
    """'dt', 'dt/2', 'dt/10' for 1, 0.5, 0.1; 'dt x0.3' for a factor that is not 1/n."""
    if factor == 1.0:
        return "dt"
    n = 1.0 / factor
    return f"dt/{round(n)}" if abs(n - round(n)) < 1e-9 else f"dt x{factor:g}"


def study_factors(factors: Sequence[float]) -> tuple[float, ...]:
    """The factors to run: the given ones plus 1 and HALF, largest first; ValueError outside (0, 1]."""
    for f in factors:
        if not (isinstance(f, (int, float)) and math.isfinite(f) and 0.0 < f <= 1.0):
            raise ValueError(f"time-step factor {f!r} not in (0, 1]")
    return tuple(sorted({float(f) for f in factors} | {1.0, HALF}, reverse=True))


def kept(nominal: Mapping, run: Mapping | None) -> float | None:
    """run's distance / nominal's; None if the nominal did not complete going forward or run is missing."""
    d0 = nominal.get("distance_m")
    if nominal.get("terminated") is not None or d0 is None or d0 <= 0 or run is None:
        return None
    d = run.get("distance_m")
    return None if d is None else float(d) / float(d0)


def keeps(nominal: Mapping, run: Mapping | None) -> bool | None:
    """run completes, goes forward and keeps KEPT_MIN..KEPT_MAX of nominal (None: run missing)."""
    if run is None or run.get("distance_m") is None:
        return None
    k = kept(nominal, run)
    return (k is not None and run.get("terminated") is None and float(run["distance_m"]) > 0
            and KEPT_MIN <= k <= KEPT_MAX)  # fmt: skip


def converged(nominal: Mapping, half: Mapping | None, other: Mapping | None) -> bool | None:
    """The definition on episode dicts ({distance_m, terminated}): False if the nominal did not complete
    going forward or either check fails; None if a check could not run (missing) and none failed."""
    if nominal.get("terminated") is not None or not (nominal.get("distance_m") or 0.0) > 0:
        return False
    checks = [keeps(nominal, half), keeps(nominal, other)]
    if False in checks:
        return False
    return None if None in checks else True


@dataclass(frozen=True)
class StudyWalker:
    """A walker to study: a name (e.g. 'seed 3'), its run's config dict and its genome."""

    name: str
    config: dict
    loci: tuple[float, ...]

    @property
    def engine(self) -> str:
        """Its own engine (the config's physics.engine)."""
        return str(self.config["physics"]["engine"])

    @property
    def timestep_s(self) -> float:
        """Its own time step dt (s)."""
        return float(self.config["physics"]["timestep_s"])


@dataclass
class WalkerConvergence:
    """One walker's episodes, ``runs[(engine, factor)]`` = {distance_m, terminated, sim_time_s, ...}."""

    walker: StudyWalker
    runs: dict[tuple[str, float], dict] = field(default_factory=dict)
    note: str = ""  # e.g. why an engine is missing

    def run(self, engine: str, factor: float) -> dict | None:
        """The episode at (engine, factor), None if it was not run."""
        return self.runs.get((engine, factor))

    @property
    def nominal(self) -> dict:
        """Own engine at own dt (an empty dict if not run)."""
        return self.run(self.walker.engine, 1.0) or {}

    @property
    def other(self) -> str:
        """The other engine's name."""
        return other_engine(self.walker.engine)

    def kept(self, engine: str, factor: float) -> float | None:
        """Distance at (engine, factor) / nominal distance."""
        return kept(self.nominal, self.run(engine, factor))

    @property
    def converged(self) -> bool | None:
        """The module's definition (None: the other engine could not take the config)."""
        return converged(self.nominal, self.run(self.walker.engine, HALF), self.run(self.other, 1.0))

    def to_dict(self) -> dict:
        """JSON-safe: walker, own engine and dt, every episode with its speed, kept ratios, verdict."""
        runs = [{"engine": e, "factor": f, "label": dt_label(f), "timestep_s": timestep(self.walker, f),
                 **r, "mean_speed_m_s": mean_speed(r), "kept": self.kept(e, f)}
                for (e, f), r in sorted(self.runs.items(), key=lambda kv: (kv[0][0], -kv[0][1]))]  # fmt: skip
        return {"walker": self.walker.name, "engine": self.walker.engine, "timestep_s": self.walker.timestep_s,
                "loci": list(self.walker.loci), "runs": runs, "kept_half": self.kept(self.walker.engine, HALF),
                "kept_other_engine": self.kept(self.other, 1.0), "converged": self.converged,
                "note": self.note}  # fmt: skip


def mean_speed(run: Mapping) -> float | None:
    """distance_m / sim_time_s (m/s), None if either is missing or the time is 0."""
    d, t = run.get("distance_m"), run.get("sim_time_s")
    return None if d is None or not t else float(d) / float(t)


def timestep(walker: StudyWalker, factor: float) -> float:
    """dt x factor (s), rounded to 12 decimals (0.01 x 0.1 = 0.001, not 0.0010000000000000002)."""
    return round(walker.timestep_s * factor, 12)


def episode_config(walker: StudyWalker, engine: str, factor: float) -> dict:
    """The walker's config dict in ``engine`` at dt x factor, validated (ConfigError if it cannot be)."""
    d = {k: v for k, v in walker.config.items() if k != "source_path"}
    d["physics"] = dict(d["physics"], engine=engine)
    if factor != 1.0:
        d["physics"]["timestep_s"] = timestep(walker, factor)
    config_from_dict(d)
    return d


def run_study(
    walkers: Sequence[StudyWalker],
    factors: Sequence[float] = DT_FACTORS,
    engines: Sequence[str] | None = None,
    workers: int = 1,
    known: Mapping[Key, dict] | None = None,
) -> list[WalkerConvergence]:
    """Run the study: every walker at every factor in every engine of ``engines`` (default: all
    registered), plus the definition's three episodes whatever ``engines`` says. Episodes in ``known``
    (e.g. the robustness checks' nominal, dt/2 and other-engine runs) are taken, not re-simulated.
    An engine that cannot take a walker's config is left out and noted. The result does not depend
    on ``workers``. ValueError for a bad factor or an unknown engine."""
    fs = study_factors(factors)
    engines = tuple(ENGINE_NAMES if engines is None else engines)
    for e in engines:
        if e not in ENGINE_NAMES:
            raise ValueError(f"unknown physics engine {e!r}; known: {list(ENGINE_NAMES)}")
    known = known or {}
    out = [WalkerConvergence(w) for w in walkers]
    jobs: list[tuple[dict, tuple[float, ...]]] = []
    where: list[tuple[WalkerConvergence, tuple[str, float]]] = []
    for wc in out:
        w = wc.walker
        wanted = [(e, f) for e in engines for f in fs]
        for must in ((w.engine, 1.0), (w.engine, HALF), (wc.other, 1.0)):
            if must not in wanted:
                wanted.append(must)
        for e, f in wanted:
            if (w.name, e, f) in known:
                wc.runs[(e, f)] = dict(known[(w.name, e, f)])
                continue
            try:
                cfg = episode_config(w, e, f)
            except ConfigError as exc:
                if e == w.engine:
                    raise
                wc.note = f"no {e} episodes: {exc}"
                continue
            jobs.append((cfg, w.loci))
            where.append((wc, (e, f)))
    for (wc, key), result in zip(where, run_variants(jobs, workers), strict=True):
        wc.runs[key] = result
    for wc in out:  # a stable order: engines as registered, factors largest first
        wc.runs = dict(sorted(wc.runs.items(), key=lambda kv: (ENGINE_NAMES.index(kv[0][0]), -kv[0][1])))
    return out


def summary_line(results: Sequence[WalkerConvergence], extra_not_converged: int = 0) -> str:
    """'converged: N of M best walkers' (``extra_not_converged``: walkers counted as not converged
    without a study, e.g. seeds whose stored best fell)."""
    n = sum(r.converged is True for r in results)
    return f"converged: {n} of {len(results) + extra_not_converged} best walkers"


def kept_cell(kept: float | None, terminated: str | None) -> str:
    """A kept fraction as a table cell: '98 %', '100 % (crawled)' for an episode that ended early, '-'."""
    text = md.pct(kept)
    return f"{text} ({terminated})" if terminated else text


def _pct(wc: WalkerConvergence, engine: str, factor: float) -> str:
    run = wc.run(engine, factor)
    return "-" if run is None else kept_cell(wc.kept(engine, factor), run.get("terminated"))


def verdict(v: bool | None) -> str:
    """'yes', 'no' or '-' (could not be judged)."""
    return {True: "yes", False: "no", None: "-"}[v]


def summary_table(results: Sequence[WalkerConvergence], skipped: Sequence[str] = ()) -> str:
    """Markdown: walker, engine, dt, its distance there, dt/2 and other-engine kept %, converged;
    ``skipped``: walkers not re-run (their stored best did not complete), one 'no' row each."""
    head = ["walker", "engine", "dt (s)", "distance at dt (m)", "dt/2 kept", "other engine kept", "converged"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for wc in results:
        w, d = wc.walker, wc.nominal.get("distance_m")
        dist = (
            "-"
            if d is None
            else f"{d:.3f}" + (f" ({wc.nominal['terminated']})" if wc.nominal.get("terminated") else "")
        )
        cells = [w.name, w.engine, f"{w.timestep_s:g}", dist, _pct(wc, w.engine, HALF),
                 f"{_pct(wc, wc.other, 1.0)} ({wc.other})", verdict(wc.converged)]  # fmt: skip
        lines.append("| " + " | ".join(cells) + " |")
    for name in skipped:
        lines.append(f"| {name} | - | - | stored best did not complete | - | - | no |")
    if not results and not skipped:
        lines.append("| (no walkers) |" + " |" * (len(head) - 1))
    return "\n".join(lines)


def sweep_table(results: Sequence[WalkerConvergence]) -> str:
    """Markdown: one row per (walker, engine, dt) with distance, mean speed, termination, kept."""
    head = ["walker", "engine", "dt", "dt (s)", "distance (m)", "mean speed (m/s)", "terminated", "kept"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for wc in results:
        for (e, f), r in wc.runs.items():
            v, k = mean_speed(r), wc.kept(e, f)
            cells = [wc.walker.name, e, dt_label(f), f"{timestep(wc.walker, f):g}",
                     "-" if r.get("distance_m") is None else f"{r['distance_m']:.3f}",
                     "-" if v is None else f"{v:.4f}", r.get("terminated") or "-",
                     md.pct(k)]  # fmt: skip
            lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def definition_text() -> str:
    """One paragraph: what 'converged' means (for the report and the CLI's Markdown)."""
    return (f"Converged: the nominal episode completes going forward, and at dt/2 (same engine) and in the other "
            f"engine (at the walker's own dt) the episode also completes, goes forward and keeps "
            f"{KEPT_MIN:.0%}-{KEPT_MAX:.0%} of the nominal distance (`convergence` CLI, docs/model.md).")  # fmt: skip


def write_plot(results: Sequence[WalkerConvergence], path) -> None:
    """convergence.png: distance vs dt per walker, one line per engine (figures.convergence_plot)."""
    from ppdw_evolve.report.figures import convergence_plot  # matplotlib only when plotting

    data = []
    for wc in results:
        lines: dict[str, list[tuple[float, float, bool]]] = {}
        for (e, f), r in wc.runs.items():
            if r.get("distance_m") is not None:
                lines.setdefault(e, []).append(
                    (timestep(wc.walker, f), float(r["distance_m"]), not r.get("terminated"))
                )
        data.append(
            (f"{wc.walker.name} ({wc.walker.engine})", float(wc.nominal.get("distance_m") or math.nan), lines)
        )
    convergence_plot(data, (KEPT_MIN, KEPT_MAX), path)
