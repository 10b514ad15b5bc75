"""Build ``report.md`` (+ ``report.html``, PNGs, GIF, URDF) for one results database.

Which parts appear depends on the run's body family: Fig. 4 and Tables 6-8 for every run, Figs. 6-7
for bodies with a hip joint, Table 10, Fig. 12 and the share of each actuated type per generation
for single-actuator runs. A run still in progress
is reported as far as it got (every read is of committed generations only).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path

from ppdw_sim.engines import other_engine

from ppdw_evolve.report import (
    actuation_count,
    class_share,
    damper_check,
    data,
    figs67,
    goals,
    paper_sections,
    passive_swing,
    robust_fitness,
    selection,
    selection_conditions,
    trials,
    type_share,
)
from ppdw_evolve.report import convergence as conv
from ppdw_evolve.report import figures as figs
from ppdw_evolve.report import markdown as md
from ppdw_evolve.report.robustness import (
    OTHER_ENGINE,
    ROBUST_MIN_KEPT,
    VARIANT_NAMES,
    RobustnessReport,
    markdown_table,
    run_robustness,
)
from ppdw_evolve.report.sim import render_best, write_urdf
from ppdw_evolve.store.results import code_version

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class ReportOptions:
    """What to include: ``top`` walkers in Table 6, robustness checks (and the convergence summary
    from them; ``convergence_sweep`` adds dt/4 and dt/10 in every engine), rendering, worker
    processes, and a hand-written Markdown file (``notes``) placed after the run's header."""

    top: int = 9
    robustness: bool = True
    convergence_sweep: bool = True
    render: bool = True
    workers: int = 1
    notes: str | None = None


def _status(run: data.RunData) -> str:
    done = run.last_generations()
    if run.complete:
        return "complete"
    return (f"**in progress or stopped early**: {len(done)} of {run.config.ga.seeds} seeds started, "
            f"{sum(done.values())} of {run.config.ga.seeds * run.config.ga.generations} seed-generations committed")  # fmt: skip


def _header(run: data.RunData, reproduced: bool | None) -> list[str]:
    """Title, run facts, scale table; a code-version note unless the nominal re-runs reproduced the run."""
    i = run.info
    lines = [f"# Report: {i['config_name']}", "",
             f"- database: `{run.path}`", f"- body: `{run.body}`; config description: \"{run.config.description}\"",
             f"- physics engine: `{run.config.physics.engine}`; {run.config.physics_summary()}",
             f"- code version: `{i['code_version']}`; started {i['started_at']}", f"- status: {_status(run)}",
             "", "## Scale (ours vs the paper's)", "",
             md.table(["", "ours", "paper"], data.scale_rows(run)), ""]  # fmt: skip
    if data.paper_scale(run.body) is None:
        lines += ["The paper gives no GA scale for this body family.", ""]
    lines += _pins(run)
    now = code_version()
    if now.removesuffix("-dirty") == str(i["code_version"]).removesuffix("-dirty"):
        return lines
    if reproduced:
        lines += [f"Re-simulations (Figs. 5-7, robustness) ran with code version `{now}`; every nominal re-run "
                  "reproduced its stored result, so the simulator is unchanged for these walkers.", ""]  # fmt: skip
    else:
        lines += [f"**Note:** this report re-simulates walkers (Figs. 5-7, robustness) with code version `{now}`; "
                  f"the run was made with `{i['code_version']}`. If the simulator changed in between, re-simulated "
                  "walkers may not reproduce their stored results (the robustness table flags it).", ""]  # fmt: skip
    return lines


def _pins(run: data.RunData) -> list[str]:
    """A line for a run whose GA held loci fixed (ga.actuated_type / ga.fixed_loci), else nothing."""
    ga = run.config.ga
    parts = (
        [f"`ga.actuated_type: {ga.actuated_type}` (every genome has that joint type)"]
        if ga.actuated_type
        else []
    )
    parts += [f"`{name}` = {value:g}" for name, value in ga.fixed_loci]
    return [f"**Pinned loci** (held by every genome, not evolved): {'; '.join(parts)}.", ""] if parts else []


def _pictures(run: data.RunData, out: Path, render: bool) -> list[str]:
    best = selection.best_overall(run.walkers)
    head = ["## Figs. 5 / 14: the best walker", ""]
    if best is None:
        return head + ["No generation committed yet.", ""]
    shown = [(best, "best_walker")]
    exploits = selection.exploits(run.walkers)
    if exploits and exploits[0] is not best:
        shown.append((exploits[0], "exploit_walker"))
    lines: list[str] = []
    for w, stem in shown:
        write_urdf(w.spec, out / f"{stem}.urdf", f"{run.info['config_name']}_seed{w.seed}")
        what = "The best plausible walker" if stem == "best_walker" else "The best exploit (for comparison)"
        lines += [f"{what}: seed {w.seed}, generation {w.generation}, {w.actuated_type} actuated, fitness "
                  f"{w.fitness:.3f} m ({w.status}). Body: [{stem}.urdf]({stem}.urdf).", ""]  # fmt: skip
        if render:
            render_best(w.spec, run.config, out, stem)
            lines += [
                md.image(f"{stem}_filmstrip.png", "filmstrip"),
                "",
                f"Animation: [{stem}.gif]({stem}.gif)",
                "",
            ]
    return head + lines


def _robustness(run: data.RunData, out: Path, rep: RobustnessReport) -> list[str]:
    lines = ["## Robustness of the best walkers", "",
             "Each seed's best re-evaluated with one change at a time; cells: distance kept (perturbed / nominal "
             "forward distance), with the termination if the perturbed run ended early. Slope runs test the COG "
             f"height above the inclined ground. Robust: no fall and >= {ROBUST_MIN_KEPT:.0%} kept everywhere. "
             "(`robustness --db DB` prints the same table.)", "", markdown_table(rep), ""]  # fmt: skip
    if rep.rows:
        figs.robustness_heatmap(
            [r.seed for r in rep.rows],
            list(VARIANT_NAMES),
            rep.kept_matrix(),
            rep.ended_matrix(),
            out / "robustness.png",
        )
        lines += [md.image("robustness.png", "robustness"), ""]
    robust = [r.seed for r in rep.rows if r.robust]
    lines += [f"Robust walkers (the ones worth building): seeds {robust or 'none'}.", ""]
    return lines


def _convergence(
    run: data.RunData, out: Path, rep: RobustnessReport, opt: ReportOptions
) -> tuple[list[str], list[conv.WalkerConvergence]]:
    """The convergence section and its study: the robustness checks' nominal, dt/2 and other-engine
    episodes (not re-simulated), plus the dt/4 and dt/10 sweep in every engine if ``opt.convergence_sweep``."""
    cfg = {k: v for k, v in run.config.to_dict().items() if k != "source_path"}
    own, walkers, known = run.config.physics.engine, [], {}
    loci = {w.seed: tuple(w.loci) for w in run.walkers}
    for r in rep.rows:
        w = conv.StudyWalker(f"seed {r.seed}", cfg, loci[r.seed])
        walkers.append(w)
        known[(w.name, own, 1.0)], known[(w.name, own, conv.HALF)] = r.nominal, r.variants["dt/2"]
        if r.variants[OTHER_ENGINE].get("distance_m") is not None:
            known[(w.name, other_engine(own), 1.0)] = r.variants[OTHER_ENGINE]
    if opt.convergence_sweep:
        results = conv.run_study(walkers, conv.DT_FACTORS, workers=opt.workers, known=known)
    else:
        results = conv.run_study(walkers, (1.0, conv.HALF), engines=(), known=known)
    skipped = [f"seed {s}" for s in rep.skipped]
    lines = ["## Convergence: time step and engine", "", conv.definition_text(), "",
             conv.summary_table(results, skipped), "",
             f"**{conv.summary_line(results, len(skipped))}**" + (" (a seed whose stored best did not complete "
             "counts as not converged)." if skipped else "."), ""]  # fmt: skip
    notes = [f"- {wc.walker.name}: {wc.note}" for wc in results if wc.note]
    lines += notes + ([""] if notes else [])
    if opt.convergence_sweep and results:
        conv.write_plot(results, out / "convergence.png")
        (out / "convergence.md").write_text(f"# Convergence: every episode\n\n{conv.sweep_table(results)}\n")
        lines += [md.image("convergence.png", "convergence"), "",
                  f"Distance vs time step ({', '.join(conv.dt_label(f) for f in conv.DT_FACTORS)}) in every engine; "
                  "every episode (distance, mean speed, termination): [convergence.md](convergence.md) "
                  "(`convergence --db DB` prints the same).", ""]  # fmt: skip
    else:
        lines += [
            "`convergence --db DB` adds dt/4 and dt/10 in every engine (a table of every episode and a plot).",
            "",
        ]
    return lines, results


def build_report(
    db: str, out: str | Path, active_db: str | None = None, options: ReportOptions | None = None
) -> Path:
    """Write the report for ``db`` into ``out``; returns the path of ``report.md``.

    Raises StoreError/ReportError (a message for the user) for a missing, foreign or old-schema
    database, or an ``active_db`` that is not an active-only (``biped_active``) run.
    """
    opt = options or ReportOptions()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    run = data.load_run(db)
    active = None
    if active_db:
        active = data.load_run(active_db)
        if active.body != "biped_active":
            raise data.ReportError(f"--active-db {active_db} is a `{active.body}` run; it must be an active-only "
                                   "run (body biped_active, e.g. configs/exp1b_active_only.yaml)")  # fmt: skip
    rep = None
    if opt.robustness:
        bests = [{"seed": w.seed, "loci": w.loci, "result": w.result} for w in run.walkers]
        rep = run_robustness(run.config, bests, run.info["config_name"], workers=opt.workers)
    lines = _header(run, None if rep is None or not rep.rows else all(r.reproduced for r in rep.rows))
    if opt.notes:
        try:
            lines += [Path(opt.notes).read_text().rstrip(), ""]
        except OSError as exc:
            raise data.ReportError(f"cannot read --notes {opt.notes}: {exc}") from None
    head_end = len(lines)
    lines += (
        paper_sections.fig4_section(run, out)
        + robust_fitness.section(run)
        + robust_fitness.nominal_lines(run)
        + paper_sections.tables678_section(run, opt.top)
        + figs67.section(run, active, out)
        + passive_swing.section(run)
        + passive_swing.hip_section(run)
    )
    lines += damper_check.section(run)
    lines += (
        paper_sections.table10_section(run, out)
        + type_share.section(run, out)
        + actuation_count.section(run, out)
    )
    lines += class_share.section(run)
    lines += _pictures(run, out, opt.render)
    results = None
    if rep is not None:
        conv_lines, results = _convergence(run, out, rep, opt)
        lines += _robustness(run, out, rep) + conv_lines + selection_conditions.section(run, results)
    lines += trials.section(db)
    summary = goals.summary(run, results)
    goals.write(summary, out)
    lines[head_end:head_end] = goals.section(summary)  # right after the header: the run in a few numbers
    text = "\n".join(lines) + "\n"
    path = out / "report.md"
    path.write_text(text)
    (out / "report.html").write_text(md.to_html(text, f"Report: {run.info['config_name']}"))
    log.info("report written to %s", path)
    return path
