"""Gait files -> :class:`ppdw_sim.description.control.Gait` (the simulator's controller, never a copy of it).

:func:`load_gait` reads a JSON file and dispatches on its content:

- a genome file (an object with ``loci``, as the evolution writes them) goes through
  ``ppdw_sim.description.walker.gait_from_genome_file``, so the servo plays exactly what the simulator evaluated;
- a hand-written gait file describes oscillators directly, either one joint::

      {"joint": "torso", "amplitude_rad": 0.25, "cycle_s": 1.0, "phase_rad": 0.0}

  or several sharing a cycle (an oscillator may override ``cycle_s``)::

      {"cycle_s": 1.0, "oscillators": [
          {"joint": "lower_hip_l", "amplitude_rad": 0.2},
          {"joint": "lower_hip_r", "amplitude_rad": 0.2, "phase_rad": 3.141592653589793}]}

  Optional text keys: ``name``, ``description``. Amplitudes are limited to the paper's range
  magnitude (|amplitude_rad| <= pi/2), cycles must be > 0.

Malformed files raise ``ValueError`` naming the file and the problem.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from ppdw_sim.description.control import Gait, Oscillator

_TEXT_KEYS = {"name", "description"}
_OSC_KEYS = {"joint", "amplitude_rad", "cycle_s", "phase_rad"}
MAX_AMPLITUDE_RAD = math.pi / 2


def _number(source: str, where: str, key: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ValueError(f"{source}: {where}{key} must be a finite number, got {value!r}")
    return float(value)


def _oscillator(source: str, where: str, item: Any, default_cycle_s: Any) -> tuple[str, Oscillator]:
    if not isinstance(item, dict):
        raise ValueError(f"{source}: {where}must be an object, got {item!r}")
    unknown = set(item) - _OSC_KEYS - _TEXT_KEYS
    if unknown:
        raise ValueError(f"{source}: {where}unknown keys {sorted(unknown)} (expected {sorted(_OSC_KEYS)})")
    joint = item.get("joint")
    if not isinstance(joint, str) or not joint:
        raise ValueError(f"{source}: {where}joint must be a non-empty string, got {joint!r}")
    if "amplitude_rad" not in item:
        raise ValueError(f"{source}: {where}amplitude_rad is missing")
    amplitude = _number(source, where, "amplitude_rad", item["amplitude_rad"])
    if abs(amplitude) > MAX_AMPLITUDE_RAD:
        raise ValueError(f"{source}: {where}|amplitude_rad| {amplitude} exceeds pi/2")
    cycle = item.get("cycle_s", default_cycle_s)
    if cycle is None:
        raise ValueError(f"{source}: {where}cycle_s is missing")
    cycle_s = _number(source, where, "cycle_s", cycle)
    if cycle_s <= 0:
        raise ValueError(f"{source}: {where}cycle_s must be > 0, got {cycle_s}")
    phase = _number(source, where, "phase_rad", item.get("phase_rad", 0.0))
    return joint, Oscillator(amplitude_rad=amplitude, cycle_s=cycle_s, phase_rad=phase)


def gait_from_dict(data: Any, source: str = "<gait>") -> Gait:
    """The Gait of a hand-written gait description (see the module docstring)."""
    if not isinstance(data, dict):
        raise ValueError(f"{source}: a gait file holds a JSON object, got {type(data).__name__}")
    if "oscillators" in data:
        unknown = set(data) - {"oscillators", "cycle_s"} - _TEXT_KEYS
        if unknown:
            raise ValueError(f"{source}: unknown keys {sorted(unknown)}")
        items = data["oscillators"]
        if not isinstance(items, list) or not items:
            raise ValueError(f"{source}: oscillators must be a non-empty list")
        pairs = [
            _oscillator(source, f"oscillators[{i}]: ", it, data.get("cycle_s")) for i, it in enumerate(items)
        ]
    else:
        pairs = [_oscillator(source, "", data, None)]
    names = [n for n, _ in pairs]
    if len(set(names)) != len(names):
        raise ValueError(f"{source}: a joint appears twice in {names}")
    return Gait(dict(pairs))


def _gait_from_genome(path: str) -> Gait:
    try:
        from ppdw_sim.description.walker import gait_from_genome_file
    except ImportError as exc:
        raise ValueError(
            f"{path}: genome files need ppdw_sim.description.walker.gait_from_genome_file ({exc})"
        ) from None
    try:
        gait = gait_from_genome_file(path)
    except ValueError as exc:
        raise ValueError(f"{path}: invalid genome file: {exc}") from None
    except (KeyError, TypeError) as exc:
        raise ValueError(f"{path}: invalid genome file: {type(exc).__name__}: {exc}") from None
    if not isinstance(gait, Gait):
        raise ValueError(f"{path}: gait_from_genome_file returned {type(gait).__name__}, not a Gait")
    return gait


def load_gait(path: str | Path) -> Gait:
    """The Gait of a genome file (has ``loci``) or of a hand-written gait file; ValueError if bad."""
    source = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise ValueError(f"{source}: cannot read gait file: {exc.strerror or exc}") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"{source}: not valid JSON: {exc}") from None
    if isinstance(data, dict) and "loci" in data:
        return _gait_from_genome(source)
    if isinstance(data, dict) and not ({"amplitude_rad", "oscillators"} & set(data)):
        raise ValueError(
            f"{source}: neither a genome file (no 'loci') nor a gait file (no 'amplitude_rad'/'oscillators')"
        )
    gait = gait_from_dict(data, source)
    if not gait.oscillators:
        raise ValueError(f"{source}: the gait has no oscillators")
    return gait
