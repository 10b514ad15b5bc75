"""Experiment configuration: one YAML file per experiment/body in ``configs/``.

Every experiment number lives in those files; this module holds their dataclasses and loads them,
checks.py validates them. Unknown keys, wrong types and out-of-range values raise
:class:`ConfigError` naming the key.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from ppdw_sim.description.genome import gene_table, pinned_loci
from ppdw_sim.experiment.checks import (
    BODIES,
    COMPLIANT_DAMPERS,
    ENGINES,
    PAPER_PHYSICS,
    PHYSICS_MODES,
    PYBULLET_CONTACTS,
    ConfigError,
    build_dataclass,
    check_ranges,
)
from ppdw_sim.experiment.kit_config import (
    BOTTLE_BODIES,
    ActuatorConfig,
    KitConfig,
    servo_defaults,
)
from ppdw_sim.experiment.perturbation import (
    PerturbationError,
    Perturbations,
    parse_perturbations,
)

__all__ = [  # the names callers import from here; the checks live in checks.py
    "BODIES",
    "BOTTLE_BODIES",
    "COMPLIANT_DAMPERS",
    "ENGINES",
    "PAPER_PHYSICS",
    "PHYSICS_MODES",
    "PYBULLET_CONTACTS",
    "ConfigError",
    "EnergyConfig",
    "ExperimentConfig",
    "GAConfig",
    "PhysicsConfig",
    "TerminationConfig",
    "config_from_dict",
    "load_config",
]


@dataclass(frozen=True)
class PhysicsConfig:
    """Section 2.1 of the paper plus the actuator and integration settings we had to choose."""

    timestep_s: float = 0.01
    gravity_m_s2: float = 9.8
    friction: float = 1.0
    contact_stiffness_n_m: float = 5000.0
    contact_damping_n_s_m: float = 3000.0
    oscillator_torque_limit_nm: float = 100.0  # max motor torque of an angle-controlled joint
    # With an `actuator:` block both limits default to the servo's datasheet (stall torque, no-load
    # speed); a smaller value is a derated servo. 0 = no speed limit (the ideal motor).
    oscillator_speed_limit_rad_s: float = 0.0
    oscillator_position_gain: float = 0.3  # pybullet POSITION_CONTROL gains (constraint ERP-like)
    oscillator_velocity_gain: float = 1.0
    solver_iterations: int = 50
    slope_rad: float = 0.0  # ground pitch; positive = uphill in +x (robustness checks)
    engine: str = "pybullet"  # physics engine: pybullet (the default) or mujoco (docs/model.md)
    # "paper": the paper's own numbers (PAPER_PHYSICS: dt 0.01 s and its 20 kg ground), comparable to
    # the paper, not converged; "converged": the config's per-family numbers, each with its source
    # (docs/model.md, Converged physics). A label the reports print; tests hold configs/ to it.
    mode: str = "paper"
    # pybullet's compliant-joint damper (docs/model.md): brake (the force cap from the previous
    # step's load) or probe (a probe step per step measures the free velocity); MuJoCo ignores it.
    compliant_damper: str = "brake"
    # pybullet's ground contact (docs/model.md, Converged physics); MuJoCo ignores it. "root_link"
    # (the default, every committed result): pybullet's changeDynamics drops a link's call that also
    # sets the base-only damping, so only the root link gets friction, contact stiffness and damping;
    # every other link keeps URDF defaults (friction 0.5, no spring): its contacts have friction
    # 0.5 x friction, stiffness K, damping C. "every_link": every link gets them and the ground gets
    # friction 1.0, so each contact has friction `friction`, stiffness K/2, damping 2C, as MuJoCo's.
    pybullet_contact: str = "root_link"


@dataclass(frozen=True)
class TerminationConfig:
    """Section 2.2(ii): fall and stuck terminations, both giving fitness -1.0."""

    fall_height_ratio: float = 0.1  # fell when COG height < ratio * initial COG height ("drops 90%")
    crawl_contact: bool = True  # "crawled" when a trunk link (torso/hip, not a leg) touches ground
    stuck_distance_m: float = 0.005  # stuck when no foot moves more than this ...
    stuck_window_s: float = 1.0  # ... within one such window (consecutive, non-overlapping)
    fitness_on_termination: float = -1.0


@dataclass(frozen=True)
class EnergyConfig:
    """Section 2.6 / Table 6: the paper computes its efficiency "with average torque 25 Nm"."""

    paper_average_torque_nm: float = 25.0  # tau in equations 2-3 for energy_paper_25nm_j


@dataclass(frozen=True)
class GAConfig:
    """Table 1 of the paper."""

    seeds: int = 30
    generations: int = 200
    population: int = 200
    crossover_rate: float = 0.1
    mutation_rate: float = 0.1
    fitness: str = "nominal"  # nominal | worst_case | mean over the perturbations (perturbation.py)
    # Loci the GA keeps at one value (docs/running.md): (gene name, grid value in [-1, 1]) pairs in
    # gene-table order (a tuple keeps the config hashable; YAML and to_dict() give a mapping).
    fixed_loci: tuple[tuple[str, float], ...] = ()
    # The single-actuator family's joint type, pinned (torso / hip / knee / ankle; "" = evolved).
    actuated_type: str = ""


@dataclass(frozen=True)
class ExperimentConfig:
    """A validated experiment: body family, episode length, physics, terminations, GA."""

    name: str
    body: str
    duration_s: float = 10.0
    total_mass_kg: float = 20.0
    physics: PhysicsConfig = field(default_factory=PhysicsConfig)
    termination: TerminationConfig = field(default_factory=TerminationConfig)
    energy: EnergyConfig = field(default_factory=EnergyConfig)
    ga: GAConfig = field(default_factory=GAConfig)
    actuator: ActuatorConfig = field(default_factory=ActuatorConfig)
    kit: KitConfig = field(default_factory=KitConfig)
    description: str = ""
    source_path: str = ""
    perturbations: Perturbations | None = None  # robust fitness conditions (perturbation.py)

    def to_dict(self) -> dict[str, Any]:
        """JSON/YAML-safe dict holding the whole config (round-trips through config_from_dict).

        ``ga.fitness: nominal``, ``physics.compliant_damper: brake``, ``physics.pybullet_contact:
        root_link`` and an absent ``perturbations`` are left out, so a config without them has the
        dict (and stored run config) it had before robust fitness, the probe damper and the contact
        key existed."""
        d = dataclasses.asdict(dataclasses.replace(self, perturbations=None))
        del d["perturbations"]
        if self.perturbations is not None:
            d["perturbations"] = self.perturbations.to_dict()
        if d["ga"]["fitness"] == "nominal":
            del d["ga"]["fitness"]
        d["ga"]["fixed_loci"] = dict(self.ga.fixed_loci)
        for key, unset in (("fixed_loci", {}), ("actuated_type", "")):  # absent: the dict from before them
            if d["ga"][key] == unset:
                del d["ga"][key]
        if d["physics"]["mode"] == "paper":  # the default: a stored run config as before the modes
            del d["physics"]["mode"]
        if d["physics"]["compliant_damper"] == "brake":
            del d["physics"]["compliant_damper"]
        if d["physics"]["pybullet_contact"] == "root_link":
            del d["physics"]["pybullet_contact"]
        return d

    def pinned_loci(self) -> dict[int, float]:
        """Locus index -> grid value the GA keeps fixed (ga.fixed_loci and ga.actuated_type)."""
        return pinned_loci(self.body, dict(self.ga.fixed_loci), self.ga.actuated_type)

    def physics_summary(self) -> str:
        """One line: the physics mode, engine, time step and ground (for reports)."""
        p = self.physics
        return (
            f"physics: {p.mode} mode, {p.engine}, dt {p.timestep_s:g} s, ground {p.contact_stiffness_n_m:g} N/m / "
            f"{p.contact_damping_n_s_m:g} N s/m, friction {p.friction:g}"
        )

    def with_overrides(
        self,
        seeds: int | None = None,
        generations: int | None = None,
        population: int | None = None,
        duration_s: float | None = None,
        engine: str | None = None,
    ) -> ExperimentConfig:
        """A copy with the given GA sizes / episode duration / physics engine replaced (None keeps),
        validated."""
        d = self.to_dict()
        for key, value in (("seeds", seeds), ("generations", generations), ("population", population)):
            if value is not None:
                d["ga"][key] = value
        if duration_s is not None:
            d["duration_s"] = duration_s
        if engine is not None:
            d["physics"]["engine"] = engine
        return config_from_dict(d)


def _with_fixed_loci(config: ExperimentConfig, fixed: dict) -> ExperimentConfig:
    """The config with ga.fixed_loci checked and keyed by gene name (an index key becomes its name)."""
    if config.body not in BODIES:
        raise ConfigError(f"body: {config.body!r} is not one of {list(BODIES)}")
    try:
        pins = pinned_loci(config.body, fixed)
    except ValueError as exc:
        raise ConfigError(str(exc)) from None
    names = [g.name for g in gene_table(config.body)]
    ga = dataclasses.replace(config.ga, fixed_loci=tuple((names[i], v) for i, v in pins.items()))
    return dataclasses.replace(config, ga=ga)


def config_from_dict(data: dict[str, Any], source_path: str = "") -> ExperimentConfig:
    """Validate a config mapping; raises ConfigError naming the offending key."""
    if not isinstance(data, dict):
        raise ConfigError(f"config: expected a mapping, got {type(data).__name__}")
    data = dict(data)
    if source_path:
        data["source_path"] = source_path
    for key in ("name", "body"):
        if key not in data:
            raise ConfigError(f"{key}: required key missing")
    pert = data.pop("perturbations", None)
    fixed = None
    if isinstance(data.get("ga"), dict) and "fixed_loci" in data["ga"]:
        data["ga"] = dict(data["ga"])
        fixed = data["ga"].pop("fixed_loci")
        if not isinstance(fixed, dict):
            raise ConfigError(f"ga.fixed_loci: expected a mapping of locus name -> value, got {fixed!r}")
    config = build_dataclass(ExperimentConfig, servo_defaults(data), "")
    if fixed:
        config = _with_fixed_loci(config, fixed)
    if pert is not None:
        try:
            config = dataclasses.replace(config, perturbations=parse_perturbations(pert))
        except PerturbationError as exc:
            raise ConfigError(str(exc)) from None
    check_ranges(config)
    return config


def load_config(path: str | Path) -> ExperimentConfig:
    """Load and validate ``configs/<name>.yaml``; errors name the file and the key."""
    p = Path(path)
    if not p.is_file():
        raise ConfigError(f"config file not found: {p}")
    try:
        data = yaml.safe_load(p.read_text())
    except yaml.YAMLError as exc:
        raise ConfigError(f"{p}: not valid YAML: {exc}") from exc
    try:
        return config_from_dict(data, source_path=str(p))
    except ConfigError as exc:
        raise ConfigError(f"{p}: {exc}") from exc
