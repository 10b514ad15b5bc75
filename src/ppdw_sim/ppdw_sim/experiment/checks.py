"""Checks of an experiment configuration: the allowed names, types and ranges of its keys.

config.py holds the dataclasses and loading; this module holds what makes a mapping valid.
Every failure raises :class:`ConfigError` naming the key.
"""

from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING, Any

from ppdw_sim.engines import ENGINE_NAMES
from ppdw_sim.experiment.kit_config import BOTTLE_BODIES, check_actuator
from ppdw_sim.experiment.perturbation import FITNESS_MODES

if TYPE_CHECKING:
    from ppdw_sim.experiment.config import ExperimentConfig

ENGINES = ENGINE_NAMES  # the engine registry's names (ppdw_sim.engines)
PHYSICS_MODES = ("paper", "converged")
PAPER_PHYSICS = {"timestep_s": 0.01, "contact_stiffness_n_m": 5000.0, "contact_damping_n_s_m": 3000.0}
"""The paper's section 2.1 numbers that physics.mode: paper stands for."""
COMPLIANT_DAMPERS = ("brake", "probe")  # physics.compliant_damper (docs/model.md)
PYBULLET_CONTACTS = ("root_link", "every_link")  # physics.pybullet_contact (docs/model.md)
BODIES = (
    "biped",
    "biped_single_actuator",
    "biped_active",
    "quadruped",
    "ppdw_biped",
    "ppdw_quadruped",
    *BOTTLE_BODIES,
)


class ConfigError(ValueError):
    """A configuration file or dict is invalid; the message names the key."""


def build_dataclass(cls: type, data: Any, where: str) -> Any:
    """``cls(**data)`` with each value type-checked against the field's default (nested dataclasses
    recurse); unknown keys and wrong types raise ConfigError naming ``where.key``."""
    prefix = f"{where}: " if where else ""
    if not isinstance(data, dict):
        raise ConfigError(f"{prefix}expected a mapping, got {type(data).__name__}")
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - set(fields))
    if unknown:
        raise ConfigError(f"{prefix}unknown key(s) {unknown}; allowed: {sorted(fields)}")
    kwargs: dict[str, Any] = {}
    for name, value in data.items():
        default = fields[name].default
        if default is dataclasses.MISSING and fields[name].default_factory is not dataclasses.MISSING:
            default = fields[name].default_factory()
        key = f"{where}.{name}" if where else name
        if dataclasses.is_dataclass(default):
            kwargs[name] = build_dataclass(type(default), value, key)
        elif isinstance(default, bool):
            if not isinstance(value, bool):
                raise ConfigError(f"{key}: expected true/false, got {value!r}")
            kwargs[name] = value
        elif isinstance(default, int):
            if isinstance(value, bool) or not isinstance(value, int):
                raise ConfigError(f"{key}: expected an integer, got {value!r}")
            kwargs[name] = value
        elif isinstance(default, float):
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ConfigError(f"{key}: expected a finite number, got {value!r}")
            kwargs[name] = float(value)
        else:
            if not isinstance(value, str):
                raise ConfigError(f"{key}: expected a string, got {value!r}")
            kwargs[name] = value
    return cls(**kwargs)


def check_ranges(c: ExperimentConfig) -> None:
    """Raise ConfigError naming the first key whose value is out of its range."""

    def need(ok: bool, msg: str) -> None:
        if not ok:
            raise ConfigError(msg)

    need(c.body in BODIES, f"body: {c.body!r} is not one of {list(BODIES)}")
    need(bool(c.name), "name: must not be empty")
    need(0.0 < c.duration_s <= 600.0, f"duration_s: {c.duration_s} not in (0, 600]")
    need(c.total_mass_kg > 0.0, f"total_mass_kg: {c.total_mass_kg} must be > 0")
    check_actuator(c, need)
    p = c.physics
    need(0.0 < p.timestep_s <= 0.05, f"physics.timestep_s: {p.timestep_s} not in (0, 0.05]")
    need(p.gravity_m_s2 >= 0.0, f"physics.gravity_m_s2: {p.gravity_m_s2} must be >= 0")
    need(p.friction >= 0.0, f"physics.friction: {p.friction} must be >= 0")
    need(p.contact_stiffness_n_m > 0.0, "physics.contact_stiffness_n_m must be > 0")
    need(p.contact_damping_n_s_m >= 0.0, "physics.contact_damping_n_s_m must be >= 0")
    need(p.oscillator_torque_limit_nm > 0.0, "physics.oscillator_torque_limit_nm must be > 0")
    need(p.solver_iterations >= 1, "physics.solver_iterations must be >= 1")
    need(p.engine in ENGINES, f"physics.engine: {p.engine!r} is not one of {list(ENGINES)}")
    need(p.mode in PHYSICS_MODES, f"physics.mode: {p.mode!r} is not one of {list(PHYSICS_MODES)}")
    need(
        p.compliant_damper in COMPLIANT_DAMPERS,
        f"physics.compliant_damper: {p.compliant_damper!r} is not one of {list(COMPLIANT_DAMPERS)}",
    )
    need(
        p.pybullet_contact in PYBULLET_CONTACTS,
        f"physics.pybullet_contact: {p.pybullet_contact!r} is not one of {list(PYBULLET_CONTACTS)}",
    )
    need(abs(p.slope_rad) < 0.5, f"physics.slope_rad: {p.slope_rad} must be within +-0.5")
    t = c.termination
    need(
        0.0 < t.fall_height_ratio < 1.0, f"termination.fall_height_ratio: {t.fall_height_ratio} not in (0, 1)"
    )
    need(t.stuck_distance_m >= 0.0, "termination.stuck_distance_m must be >= 0")
    need(t.stuck_window_s > 0.0, "termination.stuck_window_s must be > 0")
    need(c.energy.paper_average_torque_nm > 0.0, "energy.paper_average_torque_nm must be > 0")
    g = c.ga
    need(g.seeds >= 1, f"ga.seeds: {g.seeds} must be >= 1")
    need(g.generations >= 1, f"ga.generations: {g.generations} must be >= 1")
    need(g.population >= 2, f"ga.population: {g.population} must be >= 2")
    need(0.0 <= g.crossover_rate <= 1.0, f"ga.crossover_rate: {g.crossover_rate} not in [0, 1]")
    need(0.0 <= g.mutation_rate <= 1.0, f"ga.mutation_rate: {g.mutation_rate} not in [0, 1]")
    need(g.fitness in FITNESS_MODES, f"ga.fitness: {g.fitness!r} is not one of {list(FITNESS_MODES)}")
    try:
        c.pinned_loci()
    except ValueError as exc:
        raise ConfigError(str(exc)) from None
    pert = c.perturbations
    need(
        g.fitness == "nominal" or pert is not None,
        f"ga.fitness: {g.fitness} needs a perturbations block (the conditions to take the {g.fitness} over)",
    )
    if pert is not None:
        slope = pert.ranges.get("slope_deg", (0.0, 0.0))
        need(
            all(abs(p.slope_rad + math.radians(s)) < 0.5 for s in slope),
            f"perturbations.slope_deg: {list(slope)} plus physics.slope_rad leaves +-0.5 rad",
        )
        scale = pert.ranges.get("timestep_scale", (1.0, 1.0))
        need(
            all(0.0 < p.timestep_s * s <= 0.05 for s in scale),
            f"perturbations.timestep_scale: {list(scale)} times physics.timestep_s leaves (0, 0.05] s",
        )
