"""Report data (pure, no plotting, no simulation): a run's rows and its best walkers per seed (their
Tables 6-8: report/tables.py; which one a figure shows: report/selection.py).

The best walker of a seed is ``ResultsStore.best_individual`` (highest fitness over all generations).
Its per-joint details come from re-decoding its loci with :func:`ppdw_sim.description.families.decode`, the one
genome decoder. Joint sets are counted once per contralateral pair (both sides share one
elasticity/viscosity or oscillator), as the paper's Tables 6-8 do.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

from ppdw_sim.description.body import WalkerSpec
from ppdw_sim.description.control import Compliance
from ppdw_sim.description.families import decode_for
from ppdw_sim.description.genome import BIPED_SETS, QUADRUPED_SETS
from ppdw_sim.experiment.config import ConfigError, ExperimentConfig, config_from_dict

from ppdw_evolve.report import paper
from ppdw_evolve.store.results import ResultsStore, StoreError

SINGLE_ACTUATOR_BODY = "biped_single_actuator"
BIPED_BODIES = ("biped", "biped_single_actuator", "biped_active")
CLASSES = ("free", "suspension", "fixed")
EXPLOIT_SPEED_M_S = 3.0
"""Mean COG speed (m/s) above which a walker is flagged as a simulator exploit: these 20 kg bodies with
legs of at most 1 m and cycles of 0.5-1.5 s cannot walk that fast (the best plausible ones make ~1 m/s)."""


class ReportError(StoreError):
    """The database cannot be reported on as asked (the message says why)."""


@dataclass
class Walker:
    """The best individual of one seed, decoded."""

    seed: int
    generation: int
    index: int
    loci: list[float]
    result: dict
    spec: WalkerSpec

    @property
    def walked(self) -> bool:
        """True if the episode ran to its end (no fall / stuck / unstable termination)."""
        return self.result.get("terminated") is None

    @property
    def exploit(self) -> bool:
        """True if its mean speed exceeds EXPLOIT_SPEED_M_S (physically implausible: a simulator exploit)."""
        d, t = finite(self.result.get("distance_m")), finite(self.result.get("sim_time_s"))
        return d is not None and t is not None and t > 0 and abs(d) / t > EXPLOIT_SPEED_M_S

    @property
    def status(self) -> str:
        """'completed', 'exploit' (completed faster than EXPLOIT_SPEED_M_S) or the termination."""
        if not self.walked:
            return str(self.result.get("terminated"))
        return "exploit" if self.exploit else "completed"

    @property
    def plausible_walker(self) -> bool:
        """Completed its episode and is not an exploit: what Tables 7, 8 and 10 count."""
        return self.walked and not self.exploit

    @property
    def fitness(self) -> float:
        """Fitness the GA selected on (m): the nominal distance, or in a robust run ``ga.fitness`` of the
        perturbed worlds (worst case or mean); -1 when that world was terminated."""
        return float(self.result["fitness"])

    @property
    def actuated_type(self) -> str:
        """The paper's actuated joint type(s): torso / hip / knee / ankle joined by '+', or 'none'."""
        return "+".join(paper_types(self.spec.actuated_sets)) or "none"

    @property
    def compliant_sets(self) -> dict[str, Compliance]:
        """Compliant joint sets (one entry per contralateral pair) -> elasticity/viscosity."""
        return compliant_sets(self.spec)


@dataclass
class RunData:
    """One results database read for a report."""

    path: str
    info: dict
    config: ExperimentConfig
    seeds: list[int]
    generations: dict[int, list[dict]]
    walkers: list[Walker] = field(default_factory=list)

    @property
    def body(self) -> str:
        """The run's body family."""
        return self.config.body

    def last_generations(self) -> dict[int, int]:
        """Per seed: number of committed generations."""
        return {s: len(rows) for s, rows in self.generations.items()}

    @property
    def complete(self) -> bool:
        """True when every configured seed has all its generations committed."""
        ga = self.config.ga
        done = self.last_generations()
        return len(done) >= ga.seeds and all(n >= ga.generations for n in done.values())


def paper_types(actuated_sets: Sequence[str]) -> list[str]:
    """Our actuated joint sets -> the paper's four types (upper_hip / lower_hip -> hip), in order."""
    out: list[str] = []
    for s in actuated_sets:
        t = "hip" if s in ("upper_hip", "lower_hip") else s
        if t not in out:
            out.append(t)
    return out


def compliant_sets(spec: WalkerSpec) -> dict[str, Compliance]:
    """Compliant joint sets of a walker (contralateral pairs share one Compliance)."""
    out: dict[str, Compliance] = {}
    for j in spec.movable_joints:
        if isinstance(j.controller, Compliance) and j.joint_set not in out:
            out[j.joint_set] = j.controller
    return out


def joint_sets(spec: WalkerSpec) -> list[str]:
    """Every movable joint set of a walker (the genome's set order where it has one)."""
    sets = list(dict.fromkeys(j.joint_set for j in spec.movable_joints))
    known = BIPED_SETS if "upper_hip" in sets else QUADRUPED_SETS
    return sorted(sets, key=lambda s: known.index(s) if s in known else len(known))


def classify_compliance(elasticity: float, viscosity: float) -> str:
    """Table 8 class of a compliant joint: 'free', 'suspension' or 'fixed'.

    Reading of the paper's Table 8 (Ce elasticity, Cv viscosity): fixed if Ce > 100 or Cv >= 10;
    else free if Ce < 10; else suspension (10 <= Ce <= 100; the paper prints 10 < Ce, we close the
    gap at Ce = 10 exactly, which a locus of 0.00 decodes to).
    """
    if elasticity > paper.SUSPENSION_MAX_CE or viscosity >= paper.FIXED_MIN_CV:
        return "fixed"
    if elasticity < paper.FREE_MAX_CE:
        return "free"
    return "suspension"


def energy_episode_kj(result: dict, key: str = "energy_paper_j") -> float | None:
    """Equation 2 summed over the episode (kJ): result[key] * sim_time_s / walking_cycle_s.

    key "energy_paper_j": the measured torques; "energy_paper_25nm_j": Table 6's "average torque 25 Nm".
    """
    e, t, cycle = result.get(key), result.get("sim_time_s"), result.get("walking_cycle_s")
    if e is None or t is None or not cycle:
        return None
    return float(e) * float(t) / float(cycle) / 1000.0


def finite(x: object) -> float | None:
    return float(x) if isinstance(x, (int, float)) and math.isfinite(float(x)) else None


def load_run(path: str, with_walkers: bool = True) -> RunData:
    """Read a results database (possibly of a run in progress); ReportError/StoreError if unusable."""
    with ResultsStore.open_readonly(path) as store:
        info = store.run_info()
        try:
            config = config_from_dict({k: v for k, v in info["config"].items() if k != "source_path"})
        except ConfigError as exc:
            raise ReportError(f"{path}: its stored config is not one this ppdw reads ({exc})") from None
        seeds = store.seeds()
        gens = {s: store.generation_rows(s) for s in seeds}
        bests = [store.best_individual(s) for s in seeds] if with_walkers else []
    run = RunData(str(path), info, config, seeds, gens)
    for b in bests:
        if b is None:
            continue
        try:
            spec = decode_for(config, b["loci"])
        except ValueError as exc:
            raise ReportError(f"{path}: seed {b['seed']}'s best genome does not decode: {exc}") from None
        run.walkers.append(Walker(b["seed"], b["generation"], b["index"], b["loci"], b["result"], spec))
    return run


def scale_rows(run: RunData) -> list[tuple[str, str, str]]:
    """(quantity, ours, paper's) rows describing how the run's scale differs from the paper's."""
    ref = paper_scale(run.body)
    ga = run.config.ga
    done = run.last_generations()
    gens = str(ga.generations)
    if not run.complete:
        gens += (
            f" (committed so far: {min(done.values(), default=0)}-{max(done.values(), default=0)} per seed)"
        )
    seeds = f"{ga.seeds}" if len(done) >= ga.seeds else f"{ga.seeds} ({len(done)} started)"
    evals = sum(r["evals"] for rows in run.generations.values() for r in rows)
    theirs = ["-"] * 5
    if ref is not None:
        total = ref.seeds * ref.generations * ref.population
        theirs = [
            str(ref.seeds),
            str(ref.generations),
            str(ref.population),
            f"{ref.duration_s:g}",
            str(total),
        ]
    ours = [seeds, gens, str(ga.population), f"{run.config.duration_s:g}", str(evals)]
    names = ("seeds", "generations", "population", "episode length (s)", "episodes evaluated")
    return list(zip(names, ours, theirs, strict=True))


def paper_scale(body: str) -> paper.Scale | None:
    """The paper's scale of the experiment a body family replicates (None: not given in the paper)."""
    if body == SINGLE_ACTUATOR_BODY:
        return paper.EXP2_SCALE
    if body in ("biped", "biped_active"):
        return paper.EXP1_SCALE
    return None
