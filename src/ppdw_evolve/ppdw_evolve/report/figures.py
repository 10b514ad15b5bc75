"""The report's figures (matplotlib, Agg backend): Figs. 4, 6, 7 and 12 of the paper, robustness, and
the share of each actuated type per generation (exp2) and the actuated joint sets per generation (exp1).

Every function writes one PNG and returns its path; inputs are plain data from
:mod:`ppdw_evolve.report.data`, :mod:`ppdw_evolve.report.sim` and :mod:`ppdw_evolve.report.robustness`.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

from ppdw_evolve.report import paper  # noqa: E402
from ppdw_evolve.report.sim import Trajectory, spectrum  # noqa: E402

MARKERS = {"hip": "o", "knee": "X", "ankle": "^", "torso": "s"}
COLOURS = {"hip": "tab:blue", "knee": "tab:red", "ankle": "tab:green", "torso": "tab:orange"}
DPI = 110


def _save(fig, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def fig4_fitness(
    generations: dict[int, list[dict]], path: Path, title: str, cap_m: float | None = None
) -> Path:
    """Fig. 4: best fitness (m) per generation, one line per seed.

    Seeds whose best exceeds ``cap_m`` (simulator exploits) are drawn dashed and the y axis is cut at
    the largest value below the cap, so they do not flatten the other curves.
    """
    fig, ax = plt.subplots(figsize=(7, 4))
    below: list[float] = []
    off: list[str] = []
    for seed, rows in sorted(generations.items()):
        g = [r["generation"] + 1 for r in rows]
        y = [r["best_fitness"] for r in rows]
        over = cap_m is not None and max(y, default=0.0) > cap_m
        below += [v for v in y if cap_m is None or v <= cap_m]
        if over:
            off.append(f"seed {seed} ({max(y):.0f} m)")
        ax.plot(g, y, lw=1, ls="--" if over else "-", label=f"seed {seed}")
    if off and below:
        top = max(below)
        ax.set_ylim(min(below) - 0.3, top + 0.1 * (top + 1.0) + 0.1)
        title += "\noff scale (exploits): " + ", ".join(off)
    ax.axhline(-1.0, color="grey", lw=0.6, ls=":")
    ax.set_xlabel("generation")
    ax.set_ylabel("best fitness = distance (m); -1 = fell/stuck")
    ax.set_title(title, fontsize=8)
    if 0 < len(generations) <= 12:
        ax.legend(fontsize=7, ncol=2)
    return _save(fig, path)


def fig6_angles(trajs: Sequence[Trajectory], path: Path) -> Path:
    """Fig. 6: hip and knee angle trajectories (deg) of each walker, one panel per joint role."""
    roles = sorted({r for t in trajs for r in t.angles_rad}, key=lambda j: ("knee" in j, j))
    fig, axes = plt.subplots(len(roles) or 1, 1, figsize=(7, 2.4 * max(1, len(roles))), squeeze=False)
    for ax, joint in zip(axes[:, 0], roles, strict=False):
        for t in trajs:
            if joint in t.angles_rad:
                ax.plot(t.t_s, np.degrees(t.angles_rad[joint]), lw=1, label=t.label)
        ax.set_ylabel(f"{joint} (deg)")
    axes[0, 0].legend(fontsize=7, loc="upper right")
    axes[-1, 0].set_xlabel("time (s)")
    return _save(fig, path)


def fig7_spectra(trajs: Sequence[Trajectory], path: Path, f_max_hz: float = 5.0) -> Path:
    """Fig. 7: DFT amplitude spectra (deg) of the hip and knee angles; the paper's 2 Hz knee peak marked."""
    roles = sorted({r for t in trajs for r in t.angles_rad}, key=lambda j: ("knee" in j, j))
    fig, axes = plt.subplots(len(roles) or 1, 1, figsize=(7, 2.4 * max(1, len(roles))), squeeze=False)
    for ax, joint in zip(axes[:, 0], roles, strict=False):
        for t in trajs:
            if joint in t.angles_rad:
                f, a = spectrum(t.t_s, np.degrees(t.angles_rad[joint]))
                keep = f <= f_max_hz
                (line,) = ax.plot(f[keep], a[keep], lw=1, label=t.label)
                if t.cycle_s:
                    ax.axvline(1.0 / t.cycle_s, color=line.get_color(), lw=0.6, ls="--")
        ax.axvline(paper.FIG7_KNEE_PEAK_HZ, color="grey", lw=0.8, ls=":", label="paper: knee peak 2 Hz")
        ax.set_ylabel(f"|DFT| {joint} (deg)")
    axes[0, 0].legend(fontsize=7, loc="upper right")
    axes[-1, 0].set_xlabel("frequency (Hz); dashed: oscillator frequency 1/T")
    return _save(fig, path)


def fig12_scatter(points: Sequence[dict], path: Path) -> Path:
    """Fig. 12: energy (kJ, equation 2 over the episode) vs distance (m), one marker per actuated type.

    Filled: completed episodes; hollow: fell/stuck (energy until the fall). Grey stars: the paper's
    Table 10 best walker of each type.
    """
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for t in paper.TABLE10_TYPES:
        for walked in (True, False):
            pts = [p for p in points if p["type"] == t and p["walked"] == walked]
            if not pts:
                continue
            face = COLOURS[t] if walked else "none"
            ax.scatter([p["distance_m"] for p in pts], [p["energy_kj"] for p in pts], marker=MARKERS[t],
                       facecolors=face, edgecolors=COLOURS[t], s=40,
                       label=f"{t}" + ("" if walked else " (ended early)"))  # fmt: skip
        ref = paper.TABLE10[t]
        if ref["energy_kj"] is not None:
            ax.scatter([ref["distance_m"]], [ref["energy_kj"]], marker="*", s=120, color="grey")
            ax.annotate(f"paper {t}", (ref["distance_m"], ref["energy_kj"]), fontsize=7,
                        xytext=(4, 4), textcoords="offset points")  # fmt: skip
    ax.set_xlabel("distance travelled (m)")
    ax.set_ylabel("energy consumption (kJ, eq. 2 over the episode)")
    if points and all(p["energy_kj"] > 0 for p in points):
        ax.set_yscale("log")
    elif points:
        ax.set_yscale("symlog", linthresh=0.1)
    ax.legend(fontsize=7)
    return _save(fig, path)


END_COLOURS = {"completed": "tab:green", "fell": "tab:red", "crawled": "tab:purple", "stuck": "tab:grey",
               "unstable": "black"}  # fmt: skip


def type_share_figure(shares, path: Path) -> Path:
    """Each actuated type's share of the population per generation (mean over seeds thick, seeds thin),
    and per type how its episodes ended (stacked shares, pooled over seeds): a
    :class:`~ppdw_evolve.report.type_share.TypeShares`."""
    from ppdw_evolve.report.type_share import END_LABELS, ENDS, TYPES

    fig = plt.figure(figsize=(9, 6.5))
    grid = fig.add_gridspec(2, len(TYPES), height_ratios=(1.3, 1.0))
    top = fig.add_subplot(grid[0, :])
    g = np.arange(shares.generations)
    share, mean, ended = shares.share(), shares.mean_share(), shares.end_share()
    first = shares.first_partial()  # a run in progress: from here on some seeds have not committed
    end = shares.generations if first is None else first
    whole, some = np.where(g < end, 1.0, np.nan), np.where(g >= end - 1, 1.0, np.nan)  # joined at end - 1
    for t, kind in enumerate(TYPES):
        for i in range(len(shares.seeds)):
            top.plot(g, share[i, :, t], color=COLOURS[kind], lw=0.4, alpha=0.35)
        top.plot(g, mean[:, t] * whole, color=COLOURS[kind], lw=2, label=kind)
        if first is not None:
            top.plot(g, mean[:, t] * some, color=COLOURS[kind], lw=1.2, ls="--")
    top.set_ylim(0, 1)
    top.xaxis.set_major_locator(MaxNLocator(integer=True))
    top.set_xlabel("generation")
    top.set_ylabel("share of the population")
    top.set_title(f"share of each actuated type per generation ({len(shares.seeds)} seeds)", fontsize=9)
    top.legend(fontsize=7, ncol=len(TYPES))
    axes = [top]
    for t, kind in enumerate(TYPES):
        ax = fig.add_subplot(grid[1, t])
        axes.append(ax)
        parts = np.nan_to_num(ended[:, t, :])
        ax.stackplot(g, parts.T, colors=[END_COLOURS[e] for e in ENDS], labels=[END_LABELS[e] for e in ENDS])
        ax.set_ylim(0, 1)
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        ax.set_title(f"{kind}: how episodes ended", fontsize=8)
        ax.set_xlabel("generation", fontsize=7)
        ax.tick_params(labelsize=7)
        if t == 0:
            ax.set_ylabel("share of the type's episodes", fontsize=7)
    fig.axes[-1].legend(fontsize=6, loc="lower right")
    # shade the generations not every seed has committed (their means are of fewer seeds): behind the
    # lines on top, over the filled end shares below
    if first is not None:
        for ax in axes:
            z = 0 if ax is top else 3
            ax.axvspan(first - 0.5, shares.generations - 1, color="0.85", alpha=0.6, lw=0, zorder=z)
        top.set_title(top.get_title() + f"; shaded: generations {first}-{shares.generations - 1}, not every "
                      "seed yet (dashed: mean of fewer seeds)", fontsize=8)  # fmt: skip
    return _save(fig, path)


SET_COLOURS = {"torso": "tab:orange", "upper_hip": "tab:blue", "lower_hip": "tab:cyan", "knee": "tab:red",
               "ankle": "tab:green"}  # fmt: skip


def actuation_count_figure(counts, path: Path) -> Path:
    """Actuated types per generation (each seed thin, mean over seeds thick, the seeds' generation
    bests dashed, the paper's best 9 dotted) and each joint set's actuated share (mean over seeds): an
    :class:`~ppdw_evolve.report.actuation_count.ActuationCounts`."""
    from ppdw_evolve.report.actuation_count import BIPED_SETS, mean_of, paper_type_counts, random_prior

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    g = np.arange(counts.generations)
    mean = counts.mean_types()
    for row in mean:
        top.plot(g, row, color="0.6", lw=0.4, alpha=0.5)
    top.plot(g, np.nanmean(mean, axis=0), color="black", lw=2, label="population (mean over seeds)")
    top.plot(
        g, [counts.best_mean(i) for i in g], color="tab:purple", lw=1.2, ls="--", label="generation bests"
    )
    top.axhline(
        float(np.mean(paper_type_counts())), color="tab:brown", ls=":", label="paper's best 9 (Table 6)"
    )
    _, prior = random_prior()
    top.axhline(mean_of(prior), color="0.4", ls="-.", lw=0.8, label="random genome")
    top.set_ylim(0, 4)
    top.set_ylabel("actuated types (of 4: torso, hip, knee, ankle)")
    top.set_title(f"actuated joint sets per generation ({len(counts.seeds)} seeds)", fontsize=9)
    top.legend(fontsize=7, ncol=2)
    for name, share in zip(BIPED_SETS, counts.set_share().T, strict=True):
        bottom.plot(
            g, share, color=SET_COLOURS[name], lw=1.5, label=name, ls="--" if name == "torso" else "-"
        )
    bottom.set_ylim(0, 1)
    bottom.set_ylabel("share actuated")
    bottom.set_xlabel("generation")
    bottom.xaxis.set_major_locator(MaxNLocator(integer=True))
    bottom.legend(fontsize=7, ncol=5)
    return _save(fig, path)


def robustness_heatmap(
    seeds: Sequence[int], variants: Sequence[str], kept: np.ndarray, ended: np.ndarray, path: Path
) -> Path:
    """Distance kept (variant / nominal) per seed (rows) and perturbation (columns); NaN blank, * ended early."""
    fig, ax = plt.subplots(figsize=(2.5 + 0.9 * len(variants), 1.6 + 0.35 * max(1, len(seeds))))
    im = ax.imshow(np.clip(kept, 0.0, 1.5), vmin=0.0, vmax=1.5, cmap="RdYlGn", aspect="auto")
    ax.set_xticks(range(len(variants)), variants, rotation=45, ha="right", fontsize=7)
    ax.set_yticks(range(len(seeds)), [f"seed {s}" for s in seeds], fontsize=7)
    for (i, j), v in np.ndenumerate(kept):
        if np.isfinite(v):
            ax.text(j, i, f"{v:.2f}" + ("*" if ended[i, j] else ""), ha="center", va="center", fontsize=6)
    fig.colorbar(im, ax=ax, label="distance kept (x nominal)")
    ax.set_title("* = fell or stuck before the end", fontsize=8)
    return _save(fig, path)


def convergence_plot(
    walkers: Sequence[tuple[str, float, dict[str, list[tuple[float, float, bool]]]]],
    band: tuple[float, float],
    path: Path,
) -> Path:
    """Distance (m) vs time step (s, log x) per walker, one line per engine: ``walkers`` =
    (name, nominal distance or NaN, {engine: [(dt_s, distance_m, completed)]}). Hollow markers: the
    episode ended early; shaded: ``band`` (kept fractions, e.g. 0.7-1.43) of the nominal distance."""
    n = max(1, len(walkers))
    cols = min(n, 4)
    rows = -(-n // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 2.6 * rows), squeeze=False)
    for ax in axes.flat[len(walkers) :]:
        ax.set_visible(False)
    for ax, (name, d0, lines) in zip(axes.flat, walkers, strict=False):
        if np.isfinite(d0) and d0 > 0:
            ax.axhspan(band[0] * d0, band[1] * d0, color="tab:green", alpha=0.12, lw=0)
        for engine, pts in lines.items():
            pts = sorted(pts)
            (line,) = ax.plot([p[0] for p in pts], [p[1] for p in pts], lw=1, label=engine)
            for dt, d, ok in pts:
                ax.scatter(
                    [dt],
                    [d],
                    s=22,
                    edgecolors=line.get_color(),
                    facecolors=line.get_color() if ok else "none",
                )
        ax.axhline(0.0, color="grey", lw=0.6, ls=":")
        ax.set_xscale("log")
        ax.set_title(name, fontsize=8)
        ax.tick_params(labelsize=7)
        ax.set_xlabel("time step (s)", fontsize=7)
        ax.set_ylabel("distance (m)", fontsize=7)
        ax.legend(fontsize=6)
    fig.suptitle("hollow: ended early; shaded: converged band of the nominal distance", fontsize=8)
    return _save(fig, path)
