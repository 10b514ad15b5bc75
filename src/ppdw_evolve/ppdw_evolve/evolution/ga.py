"""The paper's elite genetic algorithm (section 2.2, Table 1) as ask/tell; numpy only.

Genome: ``n_loci`` loci, each on the 0.01 grid in [-1, 1] (201 levels). Internally a locus is the
integer level ``k`` in [-100, 100]; :meth:`ElitistGA.ask` returns ``k / 100`` (float64), so every
value is exactly the double nearest to a multiple of 0.01 and ``quantize(x) == x``.

One generation, for a population of ``n`` genomes:

1. ``ask()`` returns the current population; every genome gets a fitness through ``tell()``.
2. The genomes are sorted from highest to lowest fitness with a *stable* sort (ties keep their
   population order).
3. The top ``k = ceil(n / 2)`` are kept, unchanged, as slots ``0..k-1`` of the next population
   (best first). The others are deleted.
4. The ``m = n - k`` deleted slots get copies of the best ``m`` kept genomes (for even ``n`` every
   kept genome is copied once; for odd ``n`` the worst kept genome is not copied). Slot ``k + j``
   holds the copy of kept genome ``j``.
5. Only the copies are crossed, then mutated:

   * **Crossover** (``crossover_rate`` = c): the copies are paired at random (a uniform random
     permutation, consecutive entries form a pair). For each pair and each locus, with probability
     c, the two copies exchange that locus. So each locus of each copy is replaced by its partner's
     with probability c. If ``m`` is odd the unpaired copy takes, for each locus with probability c,
     the locus of one kept genome drawn uniformly (possibly its own parent); the kept genome is not
     changed.
   * **Mutation** (``mutation_rate`` = p): each locus of each copy, with probability p, is replaced
     by a level drawn uniformly from the 201 grid values (it may redraw its old value, so a locus
     actually changes with probability p * 200/201).

Randomness: a seed ``s`` is one independent run. The initial population is drawn from
``default_rng(SeedSequence(s))``; the breeding step after generation ``g`` uses its own stream
``default_rng(SeedSequence(s, spawn_key=(g,)))``, drawn in a fixed order (pair permutation,
pair crossover mask, unpaired-copy mask and donor, mutation mask, mutation levels). Hence the GA at
generation ``g`` is reconstructed exactly from ``(seed, g, population of generation g)``
(:meth:`ElitistGA.from_population`), and resuming gives a bit-identical continuation; no RNG state
needs to be stored.

Pinned loci (``fixed``, config ``ga.fixed_loci`` / ``ga.actuated_type``): a locus index -> grid value
that every genome holds. The draws above are unchanged (same order, same shapes); the pinned columns
are overwritten after the initial draw and after each breeding step, so every other locus is what
the unpinned GA would have drawn, and resume stays bit-identical.
"""

from __future__ import annotations

import hashlib
from collections.abc import Mapping, Sequence

import numpy as np

LEVELS_PER_UNIT = 100
"""Grid resolution: a locus is ``k / 100`` for an integer level ``k``."""
MAX_LEVEL = 100
"""Level bounds: ``-MAX_LEVEL <= k <= MAX_LEVEL`` (loci in [-1, 1])."""
GRID_TOLERANCE = 1e-9
"""A given locus within this of a grid value is snapped to it (float round-off); farther is an error."""


def quantize(x: np.ndarray | Sequence[float]) -> np.ndarray:
    """Round loci to the 0.01 grid and clip them to [-1, 1] (float64 array)."""
    return to_levels(x) / LEVELS_PER_UNIT


def to_levels(x: np.ndarray | Sequence[float]) -> np.ndarray:
    """Integer grid levels (int64, in [-100, 100]) of loci, rounded and clipped."""
    arr = np.asarray(x, dtype=np.float64)
    return np.clip(np.rint(arr * LEVELS_PER_UNIT), -MAX_LEVEL, MAX_LEVEL).astype(np.int64)


def population_digest(loci: np.ndarray) -> str:
    """SHA-256 (hex) of a population's grid levels: a compact fingerprint for resume checks."""
    levels = np.ascontiguousarray(to_levels(loci), dtype="<i8")
    return hashlib.sha256(str(levels.shape).encode() + levels.tobytes()).hexdigest()


def _fixed_levels(fixed: Mapping[int, float] | None, n_loci: int) -> dict[int, int]:
    """Pinned loci as index -> grid level; ValueError for an index or value off the genome / grid."""
    out: dict[int, int] = {}
    for j, value in (fixed or {}).items():
        if int(j) != j or not 0 <= j < n_loci:
            raise ValueError(f"pinned locus index {j!r} is outside 0..{n_loci - 1}")
        v = float(value)
        if not (
            abs(v) <= 1.0 and abs(v * LEVELS_PER_UNIT - round(v * LEVELS_PER_UNIT)) <= GRID_TOLERANCE * 100
        ):
            raise ValueError(f"pinned locus {j} = {value!r} is not a grid value in [-1, 1]")
        out[int(j)] = int(round(v * LEVELS_PER_UNIT))
    return dict(sorted(out.items()))


class ElitistGA:
    """Elite GA over fixed-length genomes on the 0.01 grid; see the module docstring for the rules."""

    def __init__(
        self,
        n_loci: int,
        population: int,
        crossover_rate: float,
        mutation_rate: float,
        seed: int,
        fixed: Mapping[int, float] | None = None,
    ) -> None:
        """Start generation 0 of seed ``seed`` with a uniform random population on the grid.

        ``fixed``: locus index -> grid value in [-1, 1] that every genome keeps (pinned loci).
        """
        if int(n_loci) != n_loci or n_loci < 1:
            raise ValueError(f"n_loci must be a positive integer, got {n_loci!r}")
        if int(population) != population or population < 2:
            raise ValueError(f"population must be an integer >= 2, got {population!r}")
        for name, rate in (("crossover_rate", crossover_rate), ("mutation_rate", mutation_rate)):
            if not (0.0 <= float(rate) <= 1.0):
                raise ValueError(f"{name} must be in [0, 1], got {rate!r}")
        if int(seed) != seed or seed < 0:
            raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
        self.n_loci = int(n_loci)
        self.population_size = int(population)
        self.crossover_rate = float(crossover_rate)
        self.mutation_rate = float(mutation_rate)
        self.seed = int(seed)
        self.generation = 0
        self._fixed = _fixed_levels(fixed, self.n_loci)
        rng = np.random.default_rng(np.random.SeedSequence(self.seed))
        self._levels = self._pin(
            rng.integers(-MAX_LEVEL, MAX_LEVEL + 1, size=(self.population_size, self.n_loci))
        )
        self._parents: np.ndarray | None = None
        self._copied: np.ndarray | None = None
        self._asked = False

    # ----------------------------------------------------------------- construction for resume
    @classmethod
    def from_population(
        cls,
        loci: np.ndarray,
        generation: int,
        crossover_rate: float,
        mutation_rate: float,
        seed: int,
        fixed: Mapping[int, float] | None = None,
    ) -> ElitistGA:
        """The GA of ``seed`` at ``generation`` whose population (not yet asked) is ``loci``.

        ``loci`` has shape (population, n_loci) and must lie on the grid in [-1, 1] (within
        :data:`GRID_TOLERANCE`; values are snapped to the grid); with ``fixed`` every genome must
        already hold the pinned values.
        """
        arr = np.asarray(loci, dtype=np.float64)
        if arr.ndim != 2:
            raise ValueError(f"loci must be 2-D (population, n_loci), got shape {arr.shape}")
        if int(generation) != generation or generation < 0:
            raise ValueError(f"generation must be a non-negative integer, got {generation!r}")
        bad = np.argwhere(~(np.abs(quantize(arr) - arr) <= GRID_TOLERANCE))
        if bad.size:
            i, j = bad[0]
            raise ValueError(
                f"{len(bad)} loci are off the 0.01 grid in [-1, 1]; first: genome {i} locus {j} = {float(arr[i, j])!r}"
            )
        ga = cls(arr.shape[1], arr.shape[0], crossover_rate, mutation_rate, seed, fixed)
        levels = to_levels(arr)
        for j, level in ga._fixed.items():
            off = np.flatnonzero(levels[:, j] != level)
            if off.size:
                raise ValueError(
                    f"genome {int(off[0])} has locus {j} = {levels[off[0], j] / LEVELS_PER_UNIT}, "
                    f"but it is pinned to {level / LEVELS_PER_UNIT} (a population from a run without that pin?)"
                )
        ga._levels = levels
        ga.generation = int(generation)
        return ga

    def state(self) -> dict:
        """JSON-safe snapshot; :meth:`from_state` restores an identical GA."""
        return {
            "kind": "ElitistGA",
            "seed": self.seed,
            "generation": self.generation,
            "n_loci": self.n_loci,
            "population": self.population_size,
            "crossover_rate": self.crossover_rate,
            "mutation_rate": self.mutation_rate,
            "levels": self._levels.tolist(),
            "parents": None if self._parents is None else self._parents.tolist(),
            "copied": None if self._copied is None else self._copied.tolist(),
            "asked": self._asked,
            "fixed": {str(j): level for j, level in self._fixed.items()},
        }

    @classmethod
    def from_state(cls, state: dict) -> ElitistGA:
        """Rebuild the GA saved by :meth:`state`."""
        if state.get("kind") != "ElitistGA":
            raise ValueError(f"not an ElitistGA state: kind={state.get('kind')!r}")
        ga = cls(
            state["n_loci"],
            state["population"],
            state["crossover_rate"],
            state["mutation_rate"],
            state["seed"],
            {int(j): level / LEVELS_PER_UNIT for j, level in state.get("fixed", {}).items()},
        )
        levels = np.asarray(state["levels"], dtype=np.int64)
        if levels.shape != (ga.population_size, ga.n_loci) or np.abs(levels).max() > MAX_LEVEL:
            raise ValueError(f"state levels have shape {levels.shape} / are out of range")
        ga._levels = levels
        ga.generation = int(state["generation"])
        ga._parents = None if state["parents"] is None else np.asarray(state["parents"], dtype=np.int64)
        ga._copied = None if state["copied"] is None else np.asarray(state["copied"], dtype=bool)
        ga._asked = bool(state["asked"])
        return ga

    # ------------------------------------------------------------------------------ ask / tell
    @property
    def fixed(self) -> dict[int, float]:
        """Pinned loci: index -> value (empty when nothing is pinned)."""
        return {j: level / LEVELS_PER_UNIT for j, level in self._fixed.items()}

    def _pin(self, levels: np.ndarray) -> np.ndarray:
        """``levels`` with the pinned columns set to their levels (in place; returned)."""
        for j, level in self._fixed.items():
            levels[:, j] = level
        return levels

    @property
    def population(self) -> np.ndarray:
        """Current population loci, shape (population, n_loci), float64 on the grid (a copy)."""
        return self._levels / LEVELS_PER_UNIT

    @property
    def parents(self) -> np.ndarray | None:
        """For each current genome, its index in the previous generation (None in generation 0 / resumed)."""
        return None if self._parents is None else self._parents.copy()

    @property
    def copied(self) -> np.ndarray | None:
        """For each current genome, True if it is a (crossed and mutated) copy, False if kept unchanged."""
        return None if self._copied is None else self._copied.copy()

    def ask(self) -> np.ndarray:
        """The population of the current generation to evaluate, shape (population, n_loci)."""
        if self._asked:
            raise ValueError(
                f"ask() called twice in generation {self.generation}: tell() the "
                f"{self.population_size} fitnesses of the asked population first"
            )
        self._asked = True
        return self.population

    def tell(self, fitness: Sequence[float] | np.ndarray) -> None:
        """Give one finite fitness per asked genome (higher is better) and breed the next generation."""
        if not self._asked:
            raise ValueError(f"tell() without ask() in generation {self.generation}")
        f = np.asarray(fitness, dtype=np.float64)
        if f.ndim != 1 or f.shape[0] != self.population_size:
            raise ValueError(
                f"tell() got {f.size if f.ndim == 1 else f.shape} fitnesses for a population of "
                f"{self.population_size} in generation {self.generation}"
            )
        bad = np.flatnonzero(~np.isfinite(f))
        if bad.size:
            raise ValueError(
                f"tell() got {bad.size} non-finite fitnesses in generation {self.generation}: "
                f"indices {bad[:10].tolist()} values {f[bad[:10]].tolist()}"
            )
        self._levels, self._parents, self._copied = self._breed(f)
        self.generation += 1
        self._asked = False

    def _breed(self, f: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Select, duplicate, cross and mutate; returns (levels, parent indices, copied flags)."""
        n, n_loci = self.population_size, self.n_loci
        order = np.argsort(-f, kind="stable")
        k = (n + 1) // 2
        m = n - k
        kept = self._levels[order[:k]]
        copies = kept[:m].copy()
        rng = np.random.default_rng(np.random.SeedSequence(self.seed, spawn_key=(self.generation,)))
        # Crossover among the copies: random pairs exchange each locus with probability c.
        perm = rng.permutation(m)
        n_pairs = m // 2
        a, b = perm[0 : 2 * n_pairs : 2], perm[1 : 2 * n_pairs : 2]
        swap = rng.random((n_pairs, n_loci)) < self.crossover_rate
        left, right = copies[a], copies[b]
        copies[a] = np.where(swap, right, left)
        copies[b] = np.where(swap, left, right)
        if m % 2:
            lone = perm[-1]
            take = rng.random(n_loci) < self.crossover_rate
            donor = int(rng.integers(k))
            copies[lone] = np.where(take, kept[donor], copies[lone])
        # Mutation of the copies: each locus redrawn uniformly on the grid with probability p.
        mutate = rng.random((m, n_loci)) < self.mutation_rate
        fresh = rng.integers(-MAX_LEVEL, MAX_LEVEL + 1, size=(m, n_loci))
        copies = np.where(mutate, fresh, copies)
        levels = self._pin(np.concatenate([kept, copies], axis=0))
        parents = np.concatenate([order[:k], order[:m]])
        copied = np.concatenate([np.zeros(k, dtype=bool), np.ones(m, dtype=bool)])
        return levels, parents, copied
