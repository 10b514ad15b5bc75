"""Perturbed conditions for robust fitness (issue 11 section 2): the config's ``perturbations:`` block.

A block lists condition kinds, each with a range ``[low, high]`` (a single number means a fixed
value), and ``conditions``, the number of conditions per generation. Kinds (unit, what it changes):

* ``friction_scale`` (1): physics.friction times the value;
* ``contact_stiffness_scale`` / ``contact_damping_scale`` (1): the ground contact spring / damper;
* ``slope_deg`` (deg): added to physics.slope_rad (ground rising along +x); the fall test then
  measures the COG height above the inclined ground;
* ``mass_scale`` (1): total_mass_kg times the value (every link mass scales; springs do not);
* ``torque_scale`` (1): physics.oscillator_torque_limit_nm times the value (a weaker servo: 0.8);
* ``latency_s`` (s): the oscillator targets are delayed by round(latency_s / timestep_s) steps (the
  servo holds the first target, at rest, until the first delayed command arrives);
* ``push_impulse_n_s`` (N s), ``push_time_s`` (s), ``push_yaw_deg`` (deg, 0 = +x, default
  [-180, 180]): one horizontal impulse on the root link at that time (a push
  time after the episode's end, or after its termination, never comes);
* ``timestep_scale`` (1): physics.timestep_s times the value (0.5: the episode at dt/2; latency
  and push times stay in seconds), so selection sees whether a gait survives a finer step;
* ``engine`` (not drawn): ``same``, ``other`` (the registry's other engine, ppdw_sim.engines), an
  engine name, or a list of those that the conditions cycle through (condition i runs in
  entry i mod n), so selection sees whether a gait survives the other integrator.

:func:`draw_conditions` draws them from ``numpy.random.default_rng(SeedSequence(seed,
spawn_key=(generation, STREAM)))``, kinds in :data:`KINDS` order, condition after condition: the
same list for every genome of a generation, in any process, backend or resume. Pure (no engine).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ppdw_sim.engines import ENGINE_NAMES, other_engine  # the registry: names only, no engine import

FITNESS_MODES = ("nominal", "worst_case", "mean")
STREAM = 0x70657274  # "pert": spawn-key tag, apart from the GA's breeding stream (seed, (generation,))
KINDS: dict[str, tuple[float, float]] = {
    # kind: allowed (min, max) of a range bound
    "friction_scale": (0.0, 10.0),
    "contact_stiffness_scale": (1e-3, 1e3),
    "contact_damping_scale": (0.0, 1e3),
    "slope_deg": (-20.0, 20.0),
    "mass_scale": (0.1, 10.0),
    "torque_scale": (1e-3, 10.0),
    "latency_s": (0.0, 1.0),
    "push_impulse_n_s": (0.0, 1e3),
    "push_time_s": (0.0, 600.0),
    "push_yaw_deg": (-360.0, 360.0),
    "timestep_scale": (0.05, 2.0),
}
"""Every drawn condition kind, in draw order, with the interval its range must lie in."""
ENGINE_KEY = "engine"
ENGINE_CHOICES = ("same", "other")
"""Besides registered engine names: the run's own engine, the registry's other engine."""
MAX_CONDITIONS = 64


class PerturbationError(ValueError):
    """A ``perturbations:`` block or a condition is invalid; the message names the key."""


@dataclass(frozen=True)
class Perturbations:
    """The validated ``perturbations:`` block: ranges by kind and conditions per generation."""

    conditions: int
    ranges: dict[str, tuple[float, float]]
    engines: tuple[str, ...] = ()  # the ``engine`` cycle (empty: every condition in the run's engine)

    def to_dict(self) -> dict[str, Any]:
        """The YAML form: ``{"conditions": n, kind: [low, high], ..., "engine": ...}`` (round-trips)."""
        out: dict[str, Any] = {
            "conditions": self.conditions,
            **{k: [lo, hi] for k, (lo, hi) in self.ranges.items()},
        }
        if self.engines:
            out[ENGINE_KEY] = self.engines[0] if len(self.engines) == 1 else list(self.engines)
        return out


def _range(key: str, value: Any) -> tuple[float, float]:
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        value = [value, value]
    ok = isinstance(value, (list, tuple)) and len(value) == 2
    ok = ok and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)
    if not ok or not all(math.isfinite(v) for v in value):
        raise PerturbationError(
            f"{key}: expected [low, high] (two finite numbers) or one number, got {value!r}"
        )
    lo, hi = float(value[0]), float(value[1])
    bound_lo, bound_hi = KINDS[key.split(".")[-1]]
    if lo > hi:
        raise PerturbationError(f"{key}: low {lo} > high {hi}")
    if lo < bound_lo or hi > bound_hi:
        raise PerturbationError(f"{key}: [{lo}, {hi}] not within [{bound_lo}, {bound_hi}]")
    return lo, hi


def parse_perturbations(data: Any, where: str = "perturbations") -> Perturbations:
    """Validate a ``perturbations:`` mapping; PerturbationError names the offending key."""
    if not isinstance(data, dict):
        raise PerturbationError(f"{where}: expected a mapping, got {type(data).__name__}")
    unknown = sorted(set(data) - set(KINDS) - {"conditions", ENGINE_KEY})
    if unknown:
        raise PerturbationError(
            f"{where}: unknown key(s) {unknown}; allowed: {['conditions', *KINDS, ENGINE_KEY]}"
        )
    n = data.get("conditions")
    if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= MAX_CONDITIONS:
        raise PerturbationError(
            f"{where}.conditions: expected an integer in [1, {MAX_CONDITIONS}], got {n!r}"
        )
    ranges = {k: _range(f"{where}.{k}", data[k]) for k in KINDS if k in data}
    engines = _engines(f"{where}.{ENGINE_KEY}", data[ENGINE_KEY]) if ENGINE_KEY in data else ()
    if not ranges and not engines:
        raise PerturbationError(f"{where}: no condition kind given; allowed: {[*KINDS, ENGINE_KEY]}")
    push = ranges.get("push_impulse_n_s", (0.0, 0.0)) != (0.0, 0.0)
    if push and "push_time_s" not in ranges:
        raise PerturbationError(f"{where}.push_time_s: required with push_impulse_n_s")
    if push and "push_yaw_deg" not in ranges:
        ranges["push_yaw_deg"] = (-180.0, 180.0)
    for k in ("push_time_s", "push_yaw_deg"):
        if k in ranges and not push:
            raise PerturbationError(f"{where}.{k}: given without a non-zero push_impulse_n_s")
    return Perturbations(n, {k: ranges[k] for k in KINDS if k in ranges}, engines)


def _engine_choice(key: str, value: Any) -> str:
    allowed = [*ENGINE_CHOICES, *ENGINE_NAMES]
    if not isinstance(value, str) or value not in allowed:
        raise PerturbationError(f"{key}: expected one of {allowed}, got {value!r}")
    return value


def _engines(key: str, value: Any) -> tuple[str, ...]:
    """``engine``: one choice or a non-empty list of them (the conditions cycle through it)."""
    if isinstance(value, list):
        if not value or len(value) > MAX_CONDITIONS:
            raise PerturbationError(f"{key}: expected 1 to {MAX_CONDITIONS} entries, got {len(value)}")
        return tuple(_engine_choice(f"{key}[{i}]", v) for i, v in enumerate(value))
    return (_engine_choice(key, value),)


@dataclass(frozen=True)
class Condition:
    """One drawn condition (SI units as named); the defaults are the nominal world."""

    friction_scale: float = 1.0
    contact_stiffness_scale: float = 1.0
    contact_damping_scale: float = 1.0
    slope_deg: float = 0.0
    mass_scale: float = 1.0
    torque_scale: float = 1.0
    latency_s: float = 0.0
    push_impulse_n_s: float = 0.0
    push_time_s: float = 0.0
    push_yaw_deg: float = 0.0
    timestep_scale: float = 1.0
    engine: str = "same"  # ENGINE_CHOICES or a registered engine name

    def to_dict(self) -> dict[str, Any]:
        """JSON-safe: only the kinds that differ from nominal."""
        return {k: v for k, v in dataclasses.asdict(self).items() if v != getattr(NOMINAL, k)}

    @classmethod
    def from_dict(cls, data: Any) -> Condition:
        """A condition from :meth:`to_dict` (PerturbationError names a bad key)."""
        if not isinstance(data, dict):
            raise PerturbationError(f"condition: expected a mapping, got {type(data).__name__}")
        unknown = sorted(set(data) - set(KINDS) - {ENGINE_KEY})
        if unknown:
            raise PerturbationError(f"condition: unknown key(s) {unknown}; allowed: {[*KINDS, ENGINE_KEY]}")
        numbers = {k: v for k, v in data.items() if k != ENGINE_KEY}
        bad = [k for k, v in numbers.items() if isinstance(v, bool) or not isinstance(v, (int, float))]
        if bad:
            raise PerturbationError(f"condition.{bad[0]}: expected a number, got {data[bad[0]]!r}")
        values: dict[str, Any] = {k: _range(f"condition.{k}", v)[0] for k, v in numbers.items()}
        if ENGINE_KEY in data:
            values[ENGINE_KEY] = _engine_choice(f"condition.{ENGINE_KEY}", data[ENGINE_KEY])
        return cls(**values)

    def engine_for(self, run_engine: str) -> str:
        """The engine this condition runs in, for a run in ``run_engine``."""
        if self.engine == "same":
            return run_engine
        return other_engine(run_engine) if self.engine == "other" else self.engine

    def apply(self, config: Any) -> Any:
        """The ExperimentConfig of this condition: physics and total mass changed (a copy)."""
        ph = config.physics
        physics = dataclasses.replace(
            ph,
            friction=ph.friction * self.friction_scale,
            contact_stiffness_n_m=ph.contact_stiffness_n_m * self.contact_stiffness_scale,
            contact_damping_n_s_m=ph.contact_damping_n_s_m * self.contact_damping_scale,
            slope_rad=ph.slope_rad + math.radians(self.slope_deg),
            oscillator_torque_limit_nm=ph.oscillator_torque_limit_nm * self.torque_scale,
            timestep_s=ph.timestep_s * self.timestep_scale,
            engine=self.engine_for(ph.engine),
        )
        return dataclasses.replace(
            config, physics=physics, total_mass_kg=config.total_mass_kg * self.mass_scale
        )

    def latency_steps(self, timestep_s: float) -> int:
        """The command latency in whole time steps."""
        return int(round(self.latency_s / timestep_s))

    def push(self, timestep_s: float) -> tuple[int, np.ndarray] | None:
        """(step k whose integration gets the push, impulse vector N s) or None without a push."""
        if self.push_impulse_n_s == 0.0:
            return None
        yaw = math.radians(self.push_yaw_deg)
        impulse = self.push_impulse_n_s * np.array([math.cos(yaw), math.sin(yaw), 0.0])
        return max(1, int(round(self.push_time_s / timestep_s))), impulse


NOMINAL = Condition()


def draw_conditions(spec: Perturbations, seed: int, generation: int) -> list[Condition]:
    """The ``spec.conditions`` conditions of (run seed, generation); deterministic."""
    rng = np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=(int(generation), STREAM)))
    out = []
    for i in range(spec.conditions):
        values: dict[str, Any] = {k: float(rng.uniform(lo, hi)) for k, (lo, hi) in spec.ranges.items()}
        if spec.engines:
            values[ENGINE_KEY] = spec.engines[i % len(spec.engines)]
        out.append(Condition(**values))
    return out


def generation_conditions(config: Any, seed: int, generation: int) -> list[Condition] | None:
    """The conditions of a generation, or None for a config without ``perturbations`` (nominal)."""
    spec = getattr(config, "perturbations", None)
    return None if spec is None else draw_conditions(spec, seed, generation)


def aggregate(mode: str, nominal_fitness: float, condition_fitness: list[float]) -> float:
    """The fitness the GA selects on: nominal, worst case (min) or mean over the conditions (m)."""
    if mode == "nominal" or not condition_fitness:
        return float(nominal_fitness)
    if mode == "worst_case":
        return float(min(condition_fitness))
    if mode == "mean":
        return float(math.fsum(condition_fitness) / len(condition_fitness))
    raise PerturbationError(f"ga.fitness: {mode!r} is not one of {list(FITNESS_MODES)}")
