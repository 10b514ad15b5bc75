"""Markdown pieces of the report: number formatting, tables, the paper's side of each table, and a
small Markdown -> HTML converter for the copy written beside ``report.md``.
"""

from __future__ import annotations

import html
import re
from collections.abc import Sequence

from ppdw_evolve.report import paper
from ppdw_evolve.report.data import CLASSES

CLASS_CONDITIONS = {
    "free": "Ce < 10 and Cv < 10",
    "suspension": "10 <= Ce <= 100 and Cv < 10",
    "fixed": "Ce > 100 or Cv >= 10",
}


def fmt(x: float | int | None, digits: int = 2) -> str:
    """A number with ``digits`` decimals; '-' for None."""
    if x is None:
        return "-"
    if isinstance(x, int):
        return str(x)
    return f"{x:.{digits}f}"


def pct(x: float | None) -> str:
    """A share as a whole percentage ('45 %'); '-' for None or NaN."""
    return "-" if x is None or x != x else f"{100 * x:.0f} %"


def sci(x: float) -> str:
    """A coefficient in compact scientific notation (e.g. 3.2e+02)."""
    return f"{x:.2g}" if 0.1 <= abs(x) < 1000 else f"{x:.1e}"


MILESTONES = (0, 1, 2, 5, 10, 20, 50, 99, 199)
"""The generations a per-generation table prints (with the last one committed)."""


def milestone_generations(generations: int) -> list[int]:
    """The :data:`MILESTONES` below ``generations`` and the last one (``generations - 1``), in order;
    [] for no generation."""
    if generations <= 0:
        return []
    return sorted({g for g in MILESTONES if g < generations} | {generations - 1})


def partial_generations(first: int | None, generations: int) -> str:
    """ " Generation(s) ... not yet committed by every seed (a run in progress)" for a run whose
    generations from ``first`` on some seed lacks (of ``generations`` columns), "" if ``first`` is None."""
    if first is None:
        return ""
    last = generations - 1
    which = f"Generation {first} is" if first == last else f"Generations {first}-{last} are"
    return f" {which} not yet committed by every seed (a run in progress)"


def table(headers: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    """A Markdown table; an empty ``rows`` gives a single '(none)' row."""
    lines = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
    for r in rows:
        lines.append("| " + " | ".join(str(c) for c in r) + " |")
    if not rows:
        lines.append("| (none) |" + " |" * (len(headers) - 1))
    return "\n".join(lines)


def table6_ours(rows: Sequence[dict]) -> str:
    """Our Table 6 (rows of :func:`tables.table6_rows`)."""
    head = ["rank", "seed", "gen", "distance (m)", "cycle (s)", "angular velocity (rad/s)",
            "efficiency (J/m, eq. 3)", "efficiency at 25 N m (J/m)", "cost of transport", "actuated sets",
            "actuated DOFs", "status"]  # fmt: skip
    out = []
    for i, r in enumerate(rows, 1):
        out.append([i, r["seed"], r["generation"], fmt(r["distance_m"]), fmt(r["cycle_s"]),
                    fmt(r["angular_velocity_rad_s"]), fmt(r["efficiency_j_per_m"], 1),
                    fmt(r.get("efficiency_25nm_j_per_m"), 1), fmt(r["cost_of_transport"], 3),
                    "+".join(r["actuated_sets"]) or "none", r["actuated_dofs"], r["status"]])  # fmt: skip
    return table(head, out)


def table6_paper() -> str:
    """The paper's Table 6."""
    head = [
        "seed",
        "distance (m, 10 s)",
        "cycle (s)",
        "angular velocity (rad/s)",
        "efficiency (J/m, at 25 N m)",
        "actuated DOFs",
    ]
    return table(
        head, [[s, f"{d:.1f}", f"{c:.2f}", f"{w:.2f}", f"{e:.1f}", n] for s, d, c, w, e, n in paper.TABLE6]
    )


def table7(ours: dict[str, int], n_walkers: int, biped: bool = True) -> str:
    """Table 7: compliant joints per set, ours beside the paper's (bipeds only: the paper's body)."""
    rows = [[s, ours[s], fmt(paper.TABLE7.get(s)) if biped else "-"] for s in ours]
    rows.append(["total", sum(ours.values()), sum(v for v in paper.TABLE7.values() if v) if biped else "-"])
    return table(["joint set", f"ours (of {n_walkers} walkers)", "paper (of 9)"], rows)


def table8(ours: dict[str, int], without_torso: dict[str, int] | None = None) -> str:
    """Table 8: compliant joint classes, ours (all sets, and without the torso as the paper counts) beside
    the paper's, with the free + suspension share of each column."""
    cols = [ours] + ([without_torso] if without_torso is not None else [])
    rows = []
    for c in CLASSES:
        ref = f"{paper.TABLE8[c]}" + (" (inferred)" if c == "free" and paper.TABLE8_FREE_INFERRED else "")
        rows.append([c, CLASS_CONDITIONS[c], *[col[c] for col in cols], ref])
    rows.append(["free + suspension", "", *[_soft_share(col) for col in cols], _soft_share(paper.TABLE8)])
    head = ["class", "condition (Ce N m/rad, Cv N m s/rad)", "ours (every compliant set)"]
    if without_torso is not None:
        head.append("ours (without the torso)")
    return table([*head, "paper (no torso joint)"], rows)


def _soft_share(counts: dict[str, int]) -> str:
    n = sum(counts[c] for c in CLASSES)
    return "-" if not n else f"{100 * (counts['free'] + counts['suspension']) / n:.0f} %"


def table8_details(details: Sequence[dict]) -> str:
    """Every compliant joint set of the Table 7/8 walkers."""
    rows = [[d["seed"], d["set"], sci(d["elasticity"]), sci(d["viscosity"]), d["class"]] for d in details]
    return table(["seed", "joint set", "Ce", "Cv", "class"], rows)


def table10(ours: dict[str, dict], duration_s: float) -> str:
    """Table 10: per actuated type, ours beside the paper's."""
    head = ["actuated joint", "seeds (ours)", "seeds (paper, of 100)", "best seed", f"max distance (m, {duration_s:g} s)",
            "paper (m, 6 s)", "energy (kJ, episode)", "energy at 25 N m (kJ)", "paper (kJ, 6 s)", "efficiency (kJ/m)",
            "efficiency at 25 N m (kJ/m)", "paper (kJ/m)"]  # fmt: skip
    rows = []
    for t in paper.TABLE10_TYPES:
        r, p = ours[t], paper.TABLE10[t]
        dist = fmt(r["distance_m"]) + (f" ({r.get('ended') or 'ended early'})" if r["fell"] else "")
        pdist = fmt(p["distance_m"]) + (" (fall)" if p["fell"] else "")
        ex = f", exploit: seed {', '.join(map(str, r['exploits']))}" if r["exploits"] else ""
        rows.append([t, f"{r['seeds']} ({r['walked']} completed{ex})", p["seeds"], fmt(r["seed"]), dist, pdist,
                     fmt(r["energy_kj"], 1), fmt(r.get("energy_25nm_kj"), 1), fmt(p["energy_kj"], 0),
                     fmt(r["efficiency_kj_per_m"], 1), fmt(r.get("efficiency_25nm_kj_per_m"), 1),
                     fmt(p["efficiency_kj_per_m"], 1)])  # fmt: skip
    return table(head, rows)


def image(path: str, alt: str) -> str:
    """A Markdown image link."""
    return f"![{alt}]({path})"


_INLINE = [
    (re.compile(r"!\[([^\]]*)\]\(([^)]+)\)"), r'<img alt="\1" src="\2" style="max-width:100%">'),
    (re.compile(r"\[([^\]]+)\]\(([^)]+)\)"), r'<a href="\2">\1</a>'),
    (re.compile(r"`([^`]+)`"), r"<code>\1</code>"),
    (re.compile(r"\*\*([^*]+)\*\*"), r"<b>\1</b>"),
    (re.compile(r"\*([^*\s][^*]*)\*"), r"<i>\1</i>"),
]


def _inline(text: str) -> str:
    out = html.escape(text, quote=False)
    for pat, rep in _INLINE:
        out = pat.sub(rep, out)
    return out


def to_html(markdown: str, title: str) -> str:
    """HTML of the report's Markdown subset: headings, paragraphs, bullet lists, tables, images."""
    body: list[str] = []
    lines = markdown.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i]
        if line.startswith("#"):
            level = len(line) - len(line.lstrip("#"))
            body.append(f"<h{level}>{_inline(line[level:].strip())}</h{level}>")
        elif line.startswith("|"):
            rows = []
            while i < len(lines) and lines[i].startswith("|"):
                if not re.fullmatch(r"\|(---\|)+", lines[i]):
                    rows.append([c.strip() for c in lines[i].strip("|").split("|")])
                i += 1
            cells = [f"<tr>{''.join(f'<th>{_inline(c)}</th>' for c in rows[0])}</tr>"]
            cells += [f"<tr>{''.join(f'<td>{_inline(c)}</td>' for c in r)}</tr>" for r in rows[1:]]
            body.append("<table>" + "".join(cells) + "</table>")
            continue
        elif line.startswith("- "):
            items = []
            while i < len(lines) and lines[i].startswith("- "):
                text = lines[i][2:]
                i += 1
                while i < len(lines) and lines[i].startswith("  ") and lines[i].strip():
                    text += " " + lines[i].strip()
                    i += 1
                items.append(f"<li>{_inline(text)}</li>")
            body.append("<ul>" + "".join(items) + "</ul>")
            continue
        elif line.strip():
            para = [line]
            i += 1
            while i < len(lines) and lines[i].strip() and not lines[i].startswith(("#", "|", "- ")):
                para.append(lines[i])
                i += 1
            body.append(f"<p>{_inline(' '.join(para))}</p>")
            continue
        i += 1
    style = "body{font-family:sans-serif;max-width:1100px;margin:auto}table{border-collapse:collapse}" \
            "td,th{border:1px solid #bbb;padding:2px 6px;font-size:90%}"  # fmt: skip
    return f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>" \
           f"<style>{style}</style></head><body>\n" + "\n".join(body) + "\n</body></html>\n"  # fmt: skip
