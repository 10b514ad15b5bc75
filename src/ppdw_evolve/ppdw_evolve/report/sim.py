"""Re-simulation for the report: joint-angle trajectories (Figs. 6-7), pictures (Figs. 5/14), URDF.

The walkers are rebuilt from their loci (:func:`ppdw_sim.description.families.decode`) and run in
:class:`ppdw_sim.simulation.Episode` with the run's own config, so the trajectories are those of the
stored evaluation (the simulation is deterministic).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from ppdw_sim.description.body import WalkerSpec
from ppdw_sim.description.urdf import to_urdf
from ppdw_sim.experiment.config import ExperimentConfig
from ppdw_sim.render import render_walk
from ppdw_sim.simulation import Episode

log = logging.getLogger(__name__)

HIP_JOINTS = ("lower_hip_l", "hip_l", "rear_hip_l")
"""The paper's "hip" joint of Fig. 6: the left leg's hip (biped, PPDW, quadruped)."""
KNEE_JOINTS = ("knee_l",)
"""The paper's "knee" joint of Fig. 6: the left knee."""


@dataclass
class Trajectory:
    """Joint angles of one re-simulated walker: t (s), angles_rad[joint] (rad), the episode result."""

    label: str
    t_s: np.ndarray
    angles_rad: dict[str, np.ndarray]
    result: dict
    cycle_s: float | None


def plotted_joints(spec: WalkerSpec) -> dict[str, str]:
    """{'hip': joint name, 'knee': joint name} for the joints this body has."""
    names = {j.name for j in spec.movable_joints}
    out = {}
    for role, candidates in (("hip", HIP_JOINTS), ("knee", KNEE_JOINTS)):
        for c in candidates:
            if c in names:
                out[role] = c
                break
    return out


@dataclass(frozen=True)
class JointRecord:
    """Every movable joint of one re-simulated walker, each time step (row 0 is t = 0): angles (rad),
    velocities (rad/s), torques (N m, episode.Episode.run's on_frame), and the episode result."""

    names: tuple[str, ...]
    t_s: np.ndarray
    q_rad: np.ndarray
    v_rad_s: np.ndarray
    tau_nm: np.ndarray
    result: dict


_RECORDS: dict[tuple[int, int], tuple[WalkerSpec, ExperimentConfig, JointRecord]] = {}
_MAX_RECORDS = 64  # walkers kept per process (a report re-simulates each seed's best)


def joint_record(spec: WalkerSpec, config: ExperimentConfig) -> JointRecord:
    """Re-simulate the walker with every joint recorded; once per (spec, config) objects in a process,
    so the report's sections that look at the same walker (Figs. 6-7, passive swing, dampers) share
    one simulation (it is deterministic: a second run would give the same numbers)."""
    key = (id(spec), id(config))
    hit = _RECORDS.get(key)
    if hit is not None and hit[0] is spec and hit[1] is config:
        return hit[2]
    ts: list[float] = []
    rows: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []

    def on_frame(t_s, world, q, dq, tau) -> None:
        ts.append(t_s)
        rows.append((np.array(q), np.array(dq), np.array(tau)))

    result = Episode(spec, config).run(on_frame=on_frame).to_dict()
    n = len(spec.movable_joints)
    q, v, tau = (np.array([r[k] for r in rows]) if rows else np.zeros((0, n)) for k in range(3))
    record = JointRecord(tuple(j.name for j in spec.movable_joints), np.array(ts), q, v, tau, result)
    if len(_RECORDS) >= _MAX_RECORDS:
        _RECORDS.pop(next(iter(_RECORDS)))
    _RECORDS[key] = (spec, config, record)
    return record


def record_trajectory(spec: WalkerSpec, config: ExperimentConfig, label: str) -> Trajectory:
    """The walker's hip and knee angles every time step (from :func:`joint_record`)."""
    rec = joint_record(spec, config)
    angles = {name: rec.q_rad[:, rec.names.index(name)] for name in plotted_joints(spec).values()}
    return Trajectory(label, rec.t_s, angles, rec.result, spec.gait.cycle_s)


def spectrum(t_s: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """One-sided DFT amplitude spectrum of a uniformly sampled signal (mean removed).

    Returns (frequencies Hz, amplitudes in the signal's unit): a sinusoid of amplitude A at a bin
    frequency shows as A.
    """
    n = len(x)
    if n < 2:
        return np.zeros(0), np.zeros(0)
    dt = float(t_s[1] - t_s[0])
    amp = np.abs(np.fft.rfft(x - x.mean())) * 2.0 / n
    return np.fft.rfftfreq(n, dt), amp


def dominant_frequency_hz(t_s: np.ndarray, x: np.ndarray) -> float | None:
    """Frequency (Hz) of the largest DFT peak above 0 Hz, None for a too-short signal."""
    f, a = spectrum(t_s, x)
    if len(f) < 2:
        return None
    return float(f[1 + int(np.argmax(a[1:]))])


SETTLE_S = 1.0  # swings are measured after the start transient (Figs. 6-7's table, passive swing)


def amplitude_at(f: np.ndarray, a: np.ndarray, hz: float | None) -> float | None:
    """The spectrum's amplitude at the bin nearest hz (None without a spectrum or a frequency)."""
    return None if hz is None or not len(f) else float(a[int(abs(f - hz).argmin())])


def settled_swing(t_s: np.ndarray, x: np.ndarray, settle_s: float = SETTLE_S) -> float | None:
    """Half peak-to-peak of x (its unit) after settle_s, None if nothing is left."""
    settled = x[t_s >= settle_s]
    return float(settled.max() - settled.min()) / 2.0 if len(settled) else None


def render_best(spec: WalkerSpec, config: ExperimentConfig, out: Path, stem: str) -> tuple[Path, Path]:
    """Filmstrip PNG and animated GIF of the walker (offscreen TinyRenderer)."""
    gif, png = out / f"{stem}.gif", out / f"{stem}_filmstrip.png"
    render_walk(spec, config, gif=gif, png=png)
    return gif, png


def write_urdf(spec: WalkerSpec, path: Path, robot_name: str) -> Path:
    """The walker's body as URDF text."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(to_urdf(spec, robot_name=robot_name))
    return path
