"""The genome (section 2.3): a fixed-length list of loci in [-1, 1] on a 0.01 grid.

Each body family has one ordered gene table; a locus ``g`` becomes a design parameter by one of
these conversion equations (``u = (g + 1) / 2`` maps the locus to [0, 1]):

- ``linear(lo, hi)``: ``lo + u * (hi - lo)`` (sizes in m, angles in rad, masses as weights,
  amplitudes in rad, cycles in s, axis components);
- ``log(lo, hi)``: ``10 ** (log10(lo) + u * (log10(hi) - log10(lo)))``; elasticity and viscosity
  use lo = 1e-2, hi = 1e4, i.e. ``10 ** (1 + 3 g)``;
- ``switch``: ``g >= 0`` -> True (the joint set is an oscillator), ``g < 0`` -> False (compliant);
- ``choice(n)``: ``min(n - 1, floor(u * n))`` (Table 9's joint-type selection 0..3).

This module is the only place that knows the gene tables; :mod:`ppdw_sim.description.body` turns the decoded
parameters into a :class:`~ppdw_sim.description.body.WalkerSpec`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

GRID = 0.01
PI = math.pi
BIPED_SETS = ("torso", "upper_hip", "lower_hip", "knee", "ankle")
QUADRUPED_SETS = ("torso", "shoulder", "hip", "elbow", "knee")
SINGLE_ACTUATOR_CHOICES = ("torso", "hip", "knee", "ankle")  # Table 9, selection 0..3
K_RANGE = (1e-2, 1e4)  # elasticity, N m/rad (paper: N/m)
C_RANGE = (1e-2, 1e4)  # viscosity, N m s/rad (paper: Ns/m)
# The bottle kit's genes (issue 11): what a builder changes with a knife and glue.
LEG_LENGTH_RANGE_M = (0.08, 0.20)  # a leg is a 500 ml bottle (0.205 m) cut to length
BATTERY_POSITION_RANGE_M = (0.03, 0.17)  # pack centre along the torso bottle, from the servo axis
BOTTLE_K_RANGE = (1e-1, 1e1)  # hip spring (rubber band / PET hinge), N m/rad
BOTTLE_C_RANGE = (1e-4, 1e-1)  # hip damping (felt, foam), N m s/rad


@dataclass(frozen=True)
class Gene:
    """One locus: its name and conversion (kind 'linear' | 'log' | 'switch' | 'choice')."""

    name: str
    kind: str
    lo: float = 0.0
    hi: float = 1.0

    def decode(self, g: float) -> float | bool | int:
        """The design parameter of locus value g in [-1, 1]."""
        u = (g + 1.0) / 2.0
        if self.kind == "linear":
            return self.lo + u * (self.hi - self.lo)
        if self.kind == "log":
            a, b = math.log10(self.lo), math.log10(self.hi)
            return 10.0 ** (a + u * (b - a))
        if self.kind == "switch":
            return g >= 0.0
        if self.kind == "choice":
            n = int(self.hi)
            return min(n - 1, int(math.floor(u * n)))
        raise AssertionError(self.kind)


def _lin(name: str, lo: float, hi: float) -> Gene:
    return Gene(name, "linear", lo, hi)


def _joint_set(name: str, switch: bool, compliant: bool, axis: bool) -> list[Gene]:
    genes = [Gene(f"{name}.actuated", "switch")] if switch else []
    if compliant:
        genes += [Gene(f"{name}.elasticity", "log", *K_RANGE), Gene(f"{name}.viscosity", "log", *C_RANGE)]
    genes.append(_lin(f"{name}.amplitude", 0.0, PI / 2))
    if axis:
        genes += [_lin(f"{name}.axis_{c}", -1.0, 1.0) for c in "xyz"]
    return genes


def _biped_links() -> list[Gene]:
    genes: list[Gene] = []
    for link in ("upper_torso", "lower_torso", "thigh", "shin"):
        genes += [_lin(f"{link}.height", 0.1, 0.5), _lin(f"{link}.pitch", -PI / 3, PI / 3)]
    genes += [
        _lin("foot.length", 0.1, 0.5),
        _lin("foot.width", 0.1, 0.5),
        _lin("foot.pitch", -PI / 3, PI / 3),
        _lin("foot.y_offset", 0.0, 0.2),
    ]
    genes += [_lin(f"mass.{m}", 0.1, 0.9) for m in ("torso", "hip", "thigh", "shin", "foot")]
    return genes


def _biped(mode: str) -> list[Gene]:
    genes = _biped_links()
    if mode == "single":
        genes.append(Gene("actuated_set", "choice", 0.0, float(len(SINGLE_ACTUATOR_CHOICES))))
    for s in BIPED_SETS:
        genes += _joint_set(s, switch=mode == "free", compliant=mode != "active", axis=s != "torso")
    genes.append(_lin("cycle", 0.5, 1.5))
    return genes


def _quadruped() -> list[Gene]:
    genes = [_lin("front_torso.length", 0.1, 0.5), _lin("rear_torso.length", 0.1, 0.5)]
    genes.append(_lin("torso.width", 0.1, 0.5))
    for link in ("upper_front", "lower_front", "upper_rear", "lower_rear"):
        genes += [_lin(f"{link}.height", 0.1, 0.5), _lin(f"{link}.pitch", -PI / 3, PI / 3)]
    genes += [_lin(f"mass.{m}", 0.1, 0.9) for m in ("front_torso", "rear_torso", "upper_leg", "lower_leg")]
    for s in QUADRUPED_SETS:
        genes += _joint_set(s, switch=True, compliant=True, axis=s != "torso")
    genes.append(_lin("cycle", 0.5, 1.5))
    return genes


def _ppdw(quadruped: bool) -> list[Gene]:
    genes = [
        _lin("torso.height" if not quadruped else "torso.length", 0.1, 0.5),
        _lin("torso.mass_fraction", 0.1, 0.9),
        _lin("leg.height", 0.1, 0.5),
        _lin("leg.pitch", -PI / 6, PI / 6),
        _lin("foot.length", 0.1, 0.5),
        _lin("foot.width", 0.1, 0.3),
        Gene("hip.elasticity", "log", *K_RANGE),
        Gene("hip.viscosity", "log", *C_RANGE),
        _lin("torso.amplitude", 0.0, PI / 2),
        _lin("cycle", 0.5, 1.5),
    ]
    return genes


def _bottle() -> list[Gene]:
    """The bottle kit's walkers: the amplitude's upper bound is the servo's (decode_parameters)."""
    return [
        _lin("leg.length_m", *LEG_LENGTH_RANGE_M),
        _lin("leg.pitch", -0.3, 0.3),  # glued at an angle (rad)
        _lin("foot.length_m", 0.04, 0.12),  # cardboard soles cut to size
        _lin("foot.width_m", 0.03, 0.08),
        Gene("hip.elasticity", "log", *BOTTLE_K_RANGE),
        Gene("hip.viscosity", "log", *BOTTLE_C_RANGE),
        _lin("battery.position_m", *BATTERY_POSITION_RANGE_M),
        _lin("torso.amplitude", 0.0, PI / 2),
        _lin(
            "cycle", 0.2, 0.7
        ),  # s: slower rocking does not lift a foot of the kit (random genomes: 29 % instead of 18 % complete 6 s)
    ]


GENE_TABLES: dict[str, tuple[Gene, ...]] = {
    "biped": tuple(_biped("free")),
    "biped_single_actuator": tuple(_biped("single")),
    "biped_active": tuple(_biped("active")),
    "quadruped": tuple(_quadruped()),
    "ppdw_biped": tuple(_ppdw(quadruped=False)),
    "ppdw_quadruped": tuple(_ppdw(quadruped=True)),
    "bottle_ppdw": tuple(_bottle()),
    "bottle_ppdw_quadruped": tuple(_bottle()),
}


def gene_table(body: str) -> tuple[Gene, ...]:
    """The ordered gene table of a body family."""
    try:
        return GENE_TABLES[body]
    except KeyError:
        raise ValueError(f"unknown body family {body!r}; known: {sorted(GENE_TABLES)}") from None


def genome_length(body: str) -> int:
    """Number of loci of a body family's genome."""
    return len(gene_table(body))


def quantize(x: np.ndarray) -> np.ndarray:
    """Clip to [-1, 1] and round to the 0.01 grid (values are exact multiples of 0.01 as floats)."""
    return np.round(np.clip(np.asarray(x, dtype=float), -1.0, 1.0) * 100.0) / 100.0


def validate_loci(body: str, loci: Sequence[float]) -> np.ndarray:
    """Check length, finiteness, range and grid; returns the loci as a float array or raises ValueError."""
    n = genome_length(body)
    try:
        arr = np.asarray(list(loci), dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"loci must be a list of numbers: {exc}") from None
    if arr.ndim != 1:
        raise ValueError(f"loci must be a flat list of numbers, got an array of shape {arr.shape}")
    if arr.size != n:
        raise ValueError(f"body {body!r} needs {n} loci, got {arr.size}")
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        raise ValueError(f"locus {int(bad[0])} is not finite ({arr[bad[0]]})")
    out = np.flatnonzero(np.abs(arr) > 1.0 + 1e-9)
    if out.size:
        raise ValueError(f"locus {int(out[0])} = {arr[out[0]]} is outside [-1, 1]")
    off = np.flatnonzero(np.abs(arr * 100.0 - np.round(arr * 100.0)) > 1e-6)
    if off.size:
        raise ValueError(f"locus {int(off[0])} = {arr[off[0]]} is not on the 0.01 grid")
    return quantize(arr)


def servo_capped(gene: Gene, amplitude_max_rad: float | None) -> Gene:
    """The gene with an amplitude's upper bound lowered to the servo's usable travel (rad)."""
    if amplitude_max_rad is None or not gene.name.endswith(".amplitude"):
        return gene
    return Gene(gene.name, gene.kind, gene.lo, min(gene.hi, amplitude_max_rad))


def decode_parameters(
    body: str, loci: Sequence[float], amplitude_max_rad: float | None = None
) -> dict[str, float | bool | int]:
    """Validated loci -> named design parameters via the conversion equations above.

    amplitude_max_rad: an RC servo's usable travel (config actuator.amplitude_max_rad): every
    amplitude gene decodes to [0, min(its hi, that)], so no decodable genome leaves the travel.
    """
    arr = validate_loci(body, loci)
    return {
        gene.name: servo_capped(gene, amplitude_max_rad).decode(float(g))
        for gene, g in zip(gene_table(body), arr, strict=True)
    }


SELECTOR_LOCUS = "actuated_set"
"""The joint-type selector of the single-actuator family (Table 9), what ``ga.actuated_type`` pins."""


def choice_locus(gene: Gene, index: int) -> float:
    """The grid value at the centre of a choice gene's interval for selection ``index`` (0..n-1)."""
    n = int(gene.hi)
    g = float(quantize(np.array([(2 * index + 1) / n - 1.0]))[0])
    assert gene.decode(g) == index, (gene, index, g)
    return g


def _locus_index(body: str, key: object) -> int:
    """The index of a locus named by its gene name or its position (an int or a string of digits)."""
    names = [g.name for g in gene_table(body)]
    if isinstance(key, bool):
        raise ValueError(f"ga.fixed_loci: locus key {key!r} is neither a gene name nor an index")
    if isinstance(key, str) and key.strip().isdigit():
        key = int(key)
    if isinstance(key, int):
        if not 0 <= key < len(names):
            raise ValueError(
                f"ga.fixed_loci: locus index {key} is outside 0..{len(names) - 1} of body {body!r}"
            )
        return key
    if isinstance(key, str) and key in names:
        return names.index(key)
    raise ValueError(f"ga.fixed_loci: unknown locus {key!r} of body {body!r}; known: {', '.join(names)}")


def _grid_value(key: object, value: object) -> float:
    """A pinned value checked to be one of the 201 grid values in [-1, 1]."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"ga.fixed_loci.{key}: expected a number in [-1, 1], got {value!r}")
    if abs(value) > 1.0 + 1e-9 or abs(value * 100.0 - round(value * 100.0)) > 1e-6:
        raise ValueError(
            f"ga.fixed_loci.{key}: {value!r} is not one of the 201 grid values -1.00, -0.99, ..., 1.00"
        )
    return float(quantize(np.array([value]))[0])


def pinned_loci(body: str, fixed: dict | None = None, actuated_type: str = "") -> dict[int, float]:
    """Locus index -> grid value that the GA keeps fixed (``ga.fixed_loci`` and ``ga.actuated_type``).

    ``fixed`` maps gene names (or indices) to values on the grid; ``actuated_type`` (torso / hip / knee
    / ankle) pins the single-actuator family's joint-type selector to the centre of that choice.
    Raises ValueError (one line) for an unknown locus, a value off the grid, or a selector the body
    lacks.
    """
    table = gene_table(body)
    out: dict[int, float] = {}
    for key, value in (fixed or {}).items():
        i = _locus_index(body, key)
        if i in out:
            raise ValueError(
                f"ga.fixed_loci: locus {table[i].name!r} is given twice (as a name and an index)"
            )
        out[i] = _grid_value(key, value)
    if actuated_type:
        names = [g.name for g in table]
        if SELECTOR_LOCUS not in names:
            raise ValueError(
                f"ga.actuated_type: body {body!r} has no joint-type selector locus ({SELECTOR_LOCUS!r}; "
                "only biped_single_actuator has one)"
            )
        if actuated_type not in SINGLE_ACTUATOR_CHOICES:
            raise ValueError(
                f"ga.actuated_type: {actuated_type!r} is not one of {list(SINGLE_ACTUATOR_CHOICES)}"
            )
        i = names.index(SELECTOR_LOCUS)
        g = choice_locus(table[i], SINGLE_ACTUATOR_CHOICES.index(actuated_type))
        if i in out and int(table[i].decode(out[i])) != SINGLE_ACTUATOR_CHOICES.index(actuated_type):
            raise ValueError(
                f"ga.actuated_type: {actuated_type!r} contradicts ga.fixed_loci.{SELECTOR_LOCUS} = {out[i]}"
            )
        out.setdefault(i, g)
    return dict(sorted(out.items()))


def random_loci(body: str, rng: np.random.Generator) -> np.ndarray:
    """Uniform random loci on the grid (201 values in [-1, 1])."""
    return rng.integers(-100, 101, size=genome_length(body)) / 100.0
