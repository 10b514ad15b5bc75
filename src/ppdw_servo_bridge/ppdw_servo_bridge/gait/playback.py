"""Sampling a gait for streaming: joint mapping, amplitude scale, ramp-in and duration.

Samples lie on an exact grid, t_k = k / rate_hz: a late timer tick takes the sample its elapsed time
rounds to (skipping missed ones), so timing jitter never shifts the trajectory in time. Targets come
only from :meth:`ppdw_sim.description.control.Gait.targets_rad`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

from ppdw_sim.description.control import Gait


@dataclass
class Playback:
    """One streaming session of a gait.

    joint_map maps simulator joint names to physical joint names (only mapped joints are played;
    empty = every gait joint under its own name). The amplitude ramps linearly from 0 to
    amplitude_scale over ramp_s. duration_s 0 plays until stopped.
    """

    gait: Gait
    rate_hz: float = 50.0
    amplitude_scale: float = 1.0
    ramp_s: float = 0.0
    duration_s: float = 0.0
    joint_map: Mapping[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        for key in ("rate_hz", "amplitude_scale", "ramp_s", "duration_s"):
            value = getattr(self, key)
            if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
                raise ValueError(f"{key} must be a finite number, got {value!r}")
        if self.rate_hz <= 0:
            raise ValueError(f"rate_hz must be > 0, got {self.rate_hz}")
        if self.amplitude_scale < 0 or self.ramp_s < 0 or self.duration_s < 0:
            raise ValueError("amplitude_scale, ramp_s and duration_s must be >= 0")
        if not self.gait.oscillators:
            raise ValueError("the gait has no oscillators")
        mapping = dict(self.joint_map) or {n: n for n in self.gait.joint_names}
        missing = [n for n in mapping if n not in self.gait.oscillators]
        if missing:
            raise ValueError(f"joint_map names {missing} not in the gait (it has {self.gait.joint_names})")
        self.joint_map = mapping
        self.last_index: int | None = None

    @property
    def sample_count(self) -> int | None:
        """Number of samples of a finite playback (None when duration_s is 0)."""
        return math.ceil(self.duration_s * self.rate_hz - 1e-9) if self.duration_s > 0 else None

    def scale_at(self, t_s: float) -> float:
        """Amplitude scale at t_s: linear ramp from 0 over ramp_s, then amplitude_scale."""
        if self.ramp_s <= 0 or t_s >= self.ramp_s:
            return self.amplitude_scale
        return self.amplitude_scale * max(0.0, t_s) / self.ramp_s

    def targets_at(self, k: int) -> dict[str, float]:
        """Physical joint -> target angle (rad) of sample k (t = k / rate_hz)."""
        t_s = k / self.rate_hz
        sim_targets = self.gait.targets_rad(t_s, self.scale_at(t_s))
        return {phys: sim_targets[sim] for sim, phys in self.joint_map.items()}

    def next_index(self, elapsed_s: float) -> int | None:
        """Index of the sample due at elapsed_s since the start (never repeats); None when done."""
        k = max(round(elapsed_s * self.rate_hz), 0 if self.last_index is None else self.last_index + 1)
        count = self.sample_count
        if count is not None and k >= count:
            return None
        self.last_index = k
        return k
