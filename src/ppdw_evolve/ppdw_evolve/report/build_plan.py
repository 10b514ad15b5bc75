"""A bottle walker's build plan (``export``, issue 11 section 4): front and side views from its model.

One PNG per exported walker of a bottle body: the zero pose (servo at 0 rad) seen from the front
(y-z) and from the side (x-z), every part outlined as the simulator has it, with

- every length: bottle diameter and length, leg length and pitch, sole size, hip spacing, the
  battery's height (biped) or distance (quadruped) from the servo axis;
- every part's mass (g) at its centre of mass, and the whole walker's centre of mass;
- the hip spring's stiffness and damping at the hip joints;
- the servo: its axis, its zero (the torso upright / the bodies level), its usable travel and the
  evolved amplitude as wedges (front view for the biped, whose torso rolls in y-z; the
  quadruped's rear body rolls about x, drawn in its own front view too).

Pure drawing from the WalkerSpec and the config (matplotlib, Agg); no simulation.
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Circle, Polygon, Wedge  # noqa: E402
from ppdw_sim.description.body import WalkerSpec  # noqa: E402
from ppdw_sim.experiment.config import BOTTLE_BODIES, ExperimentConfig  # noqa: E402

COLOURS = {"leg": "#9ecae1", "foot": "#bcbddc", "battery": "#fdae6b", "torso": "#c7e9c0"}


def _colour(name: str) -> str:
    for key, c in COLOURS.items():
        if name.startswith(key):
            return c
    return "#d9d9d9"


def _hull(points: np.ndarray) -> np.ndarray:
    """Convex hull (monotone chain) of 2D points, counter-clockwise."""
    pts = sorted(set(map(tuple, np.round(points, 9))))
    if len(pts) <= 2:
        return np.array(pts)

    def turn(o, a, b) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    def half(seq):
        out: list = []
        for p in seq:
            while len(out) >= 2 and turn(out[-2], out[-1], p) <= 0:
                out.pop()
            out.append(p)
        return out[:-1]

    return np.array(half(pts) + half(pts[::-1]))


def _dim(ax, a, b, text: str, offset=(0.0, 0.0), colour: str = "k") -> None:
    """A dimension line between points a and b (m), labelled, shifted by offset (m)."""
    a, b = np.add(a, offset), np.add(b, offset)
    ax.annotate("", a, b, arrowprops={"arrowstyle": "<->", "color": colour, "lw": 0.8})
    ax.plot([a[0], b[0]], [a[1], b[1]], alpha=0.0)  # so the axes' limits include the line
    mid = (a + b) / 2
    vertical = abs(b[1] - a[1]) > abs(b[0] - a[0])
    ax.annotate(text, mid, xytext=(4, 0) if vertical else (0, -4), textcoords="offset points", fontsize=7,
                color=colour, ha="left" if vertical else "center", va="center" if vertical else "top",
                bbox={"fc": "white", "ec": "none", "alpha": 0.8, "pad": 0.5})  # fmt: skip


def _draw_view(ax, spec: WalkerSpec, axes: tuple[int, int], title: str) -> None:
    masses = np.array([lk.mass_kg for lk in spec.links])
    for lk in spec.links:
        if lk.shape == "cylinder" and axes == (0, 2):  # a bottle lying across: a circle from the side
            ax.add_patch(
                Circle((lk.center_m[0], lk.center_m[2]), lk.size_m[0], fc=_colour(lk.name), ec="k", lw=0.7)
            )
        else:
            ax.add_patch(
                Polygon(_hull(lk.corners()[:, list(axes)]), fc=_colour(lk.name), ec="k", lw=0.7, alpha=0.85)
            )
        c = np.array(lk.center_m)[list(axes)]
        ax.plot(*c, "k.", ms=3)
        ax.text(c[0], c[1], f" {lk.mass_kg * 1000:.0f} g", fontsize=6, va="bottom")
    com = masses @ np.array([lk.center_m for lk in spec.links]) / masses.sum()
    ax.plot(com[axes[0]], com[axes[1]], marker="$\\oplus$", ms=10, color="tab:red")
    ax.text(
        com[axes[0]], com[axes[1]], f"  COM {com[2] * 100:.1f} cm up", fontsize=6, color="tab:red", va="top"
    )
    ax.axhline(0.0, color="0.4", lw=1.0)
    ax.set_title(title, fontsize=9)
    ax.set_aspect("equal")
    ax.set_xlabel(("x (forward)", "y (left)")[axes[0]] + " [m]", fontsize=7)
    ax.set_ylabel("z [m]", fontsize=7)
    ax.tick_params(labelsize=6)
    ax.autoscale_view()


def _servo(ax, spec: WalkerSpec, config: ExperimentConfig, horizontal: int) -> None:
    """Servo axis, zero, usable travel and evolved amplitude as wedges about the torso joint."""
    joint = next(j for j in spec.joints if j.name == "torso")
    a, amp = config.actuator, float(spec.parameters["torso.amplitude"])
    centre = (joint.point_m[horizontal], joint.point_m[2])
    r = 0.6 * config.kit.bottle_length_m
    zero = 90.0  # the torso upright (biped) / the rear body level seen end-on (quadruped): straight up
    ax.add_patch(Wedge(centre, r, zero - math.degrees(a.travel_rad), zero + math.degrees(a.travel_rad),
                       fc="tab:orange", alpha=0.12, ec="tab:orange", lw=0.6))  # fmt: skip
    ax.add_patch(Wedge(centre, 0.8 * r, zero - math.degrees(amp), zero + math.degrees(amp),
                       fc="tab:red", alpha=0.15, ec="tab:red", lw=0.6))  # fmt: skip
    ax.plot([centre[0], centre[0]], [centre[1], centre[1] + r], "--", color="tab:red", lw=0.8)
    ax.plot(*centre, "o", ms=6, mfc="white", mec="tab:red")
    ax.text(centre[0], centre[1] + r, f"servo zero ({a.center_us:.0f} us)\n"
            f"travel +-{math.degrees(a.travel_rad):.0f} deg, amplitude +-{math.degrees(amp):.0f} deg", fontsize=6,
            color="tab:red", ha="center", va="bottom")  # fmt: skip


def draw_build_plan(spec: WalkerSpec, config: ExperimentConfig, path: Path, title: str) -> list[str]:
    """Write the build plan PNG of a bottle walker (module doc); returns every label drawn on it."""
    if spec.family not in BOTTLE_BODIES:
        raise ValueError(
            f"build plans are drawn for the bottle kit's bodies {BOTTLE_BODIES}, not {spec.family!r}"
        )
    p, k = spec.parameters, config.kit
    fig, (front, side) = plt.subplots(1, 2, figsize=(12, 6.5))
    _draw_view(front, spec, (1, 2), "front (looking back along -x)")
    _draw_view(side, spec, (0, 2), "side (left side, x forward)")
    _servo(front, spec, config, 1)
    legs = [lk for lk in spec.links if lk.name.startswith("leg_")]
    feet = [lk for lk in spec.links if lk.name.startswith("foot_")]
    hips = [j for j in spec.joints if j.child.startswith("leg_")]
    leg, foot = legs[0], feet[0]
    length = float(p["leg.length_m"])
    top = next(np.array(j.point_m) for j in hips if j.child == leg.name)
    bottom = top + np.array([math.sin(float(p["leg.pitch"])), 0, -math.cos(float(p["leg.pitch"]))]) * length
    d = k.bottle_diameter_m
    _dim(
        side,
        (top[0], top[2]),
        (bottom[0], bottom[2]),
        f"leg {length * 100:.1f} cm\npitch {math.degrees(float(p['leg.pitch'])):+.0f} deg",
        (-d, 0),
    )
    fx = np.array(foot.center_m)
    _dim(
        side,
        (fx[0] - foot.size_m[0] / 2, -0.01),
        (fx[0] + foot.size_m[0] / 2, -0.01),
        f"sole {foot.size_m[0] * 100:.1f} cm",
    )
    _dim(
        front,
        (fx[1] - foot.size_m[1] / 2, -0.01),
        (fx[1] + foot.size_m[1] / 2, -0.01),
        f"sole {foot.size_m[1] * 100:.1f} cm",
    )
    ys = sorted({round(j.point_m[1], 9) for j in hips})
    _dim(
        front,
        (ys[0], top[2]),
        (ys[-1], top[2]),
        f"hips {abs(ys[-1] - ys[0]) * 100:.1f} cm apart",
        (0, -0.25 * length),
    )
    battery = spec.link("battery")
    torso = next(j for j in spec.joints if j.name == "torso")
    pos = float(p["battery.position_m"])
    if spec.family == "bottle_ppdw":
        _dim(front, (battery.center_m[1], torso.point_m[2]), (battery.center_m[1], battery.center_m[2]),
             f"battery centre\n{pos * 100:.1f} cm above servo axis", (1.2 * d, 0))  # fmt: skip
    else:
        _dim(side, (torso.point_m[0], battery.center_m[2]), (battery.center_m[0], battery.center_m[2]),
             f"battery centre {pos * 100:.1f} cm behind servo axis", (0, -0.9 * d))  # fmt: skip
    top_z = max(float(lk.corners()[:, 2].max()) for lk in spec.links) + 0.02
    x0 = -k.bottle_length_m / 2 if spec.family == "bottle_ppdw" else 0.0
    _dim(
        side,
        (x0, top_z),
        (x0 + k.bottle_length_m, top_z),
        f"bottle {k.bottle_length_m * 100:.1f} cm x {d * 100:.1f} cm",
    )
    for view, h in ((front, 1), (side, 0)):
        for j in hips:
            view.plot(j.point_m[h], j.point_m[2], "s", ms=5, mfc="tab:blue", mec="k")
    j = hips[0]
    side.text(j.point_m[0], j.point_m[2], f"  hip spring {p['hip.elasticity']:.3g} N m/rad\n"
              f"  damping {p['hip.viscosity']:.2g} N m s/rad", fontsize=7, color="tab:blue", va="top")  # fmt: skip
    cycle = float(p["cycle"])
    fig.suptitle(f"{title}: {spec.family}, {spec.total_mass_kg * 1000:.0f} g, servo {config.actuator.model} "
                 f"amplitude {math.degrees(float(p['torso.amplitude'])):.0f} deg, cycle {cycle:.2f} s", fontsize=10)  # fmt: skip
    for ax in (front, side):
        ax.relim()
        ax.autoscale_view()
        ax.margins(0.15)
    labels = [t.get_text() for ax in fig.axes for t in ax.texts] + [fig._suptitle.get_text()]
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return labels
