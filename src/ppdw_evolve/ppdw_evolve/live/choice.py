"""Which walker the live view shows, and when it changes: pure logic (no clock, no I/O).

The run offers each committed generation's best so far (per seed); the view asks
:meth:`WalkerChoice.pick` what to show, at every step, saying whether the walk on screen has just
ended. Rules:

* one seed at a time: ``live_seed`` = a seed of the run shows that seed's best so far;
  ``live_seed`` = :data:`FOLLOW_BEST` (-1, the default) shows the run's best walker so far (the
  highest best-so-far fitness over the seeds; a tie keeps the walker on screen, else the lowest seed);
* a newer best waits until the walk on screen has ended (walked to its last frame), so a viewer
  always sees a walk from its start to its end;
* a seed chosen by the user (:meth:`WalkerChoice.select`) shows at once, if it has a walker yet
  (until then the walker on screen stays).
"""

from __future__ import annotations

from dataclasses import dataclass

FOLLOW_BEST = -1
"""``live_seed`` value: show the run's best walker so far, whichever seed it is from."""


@dataclass(frozen=True)
class Candidate:
    """One seed's best walker so far: the generation it was found in and its fitness (m walked)."""

    seed: int
    generation: int
    fitness: float
    loci: tuple[float, ...]

    @property
    def key(self) -> tuple[int, int]:
        """``(seed, generation)``: one walker (the same best is offered again by later generations)."""
        return (self.seed, self.generation)


class WalkerChoice:
    """The choice of walker for one run with seeds ``seeds``; ``live_seed`` as in the module
    docstring (ValueError if it is neither -1 nor one of ``seeds``)."""

    def __init__(self, seeds: list[int], live_seed: int = FOLLOW_BEST) -> None:
        self.seeds = sorted(set(int(s) for s in seeds))
        self.live_seed = FOLLOW_BEST
        self._best: dict[int, Candidate] = {}
        self.shown: Candidate | None = None
        self._user_changed = False
        self.select(live_seed)
        self._user_changed = False  # the initial choice is no change

    def check(self, live_seed: object) -> str | None:
        """Why ``live_seed`` is not a valid choice, or None."""
        if not isinstance(live_seed, int) or isinstance(live_seed, bool):
            return f"live_seed must be an integer, got {live_seed!r}"
        if live_seed != FOLLOW_BEST and live_seed not in self.seeds:
            return f"live_seed must be -1 (the run's best) or one of the run's seeds {self.seeds}, got {live_seed}"
        return None

    def select(self, live_seed: int) -> None:
        """The user's choice (takes effect at the next :meth:`pick`); ValueError if invalid."""
        problem = self.check(live_seed)
        if problem:
            raise ValueError(problem)
        if live_seed != self.live_seed:
            self.live_seed = live_seed
            self._user_changed = True

    def offer(
        self, seed: int, generation: int, fitness: float, loci: list[float] | tuple[float, ...]
    ) -> None:
        """A committed generation's best so far of ``seed`` (found in ``generation``). A seed
        outside the run, or an older best than the one held, is ignored."""
        if seed not in self.seeds:
            return
        held = self._best.get(seed)
        if held is not None and generation < held.generation:
            return
        self._best[seed] = Candidate(
            int(seed), int(generation), float(fitness), tuple(float(x) for x in loci)
        )

    def wanted(self) -> Candidate | None:
        """The walker the current choice asks for (None: nothing to show for it yet)."""
        if self.live_seed != FOLLOW_BEST:
            return self._best.get(self.live_seed)
        if not self._best:
            return None
        top = max(c.fitness for c in self._best.values())
        if self.shown is not None:
            mine = self._best.get(self.shown.seed)
            if mine is not None and mine.fitness == top:
                return mine  # a tie keeps the seed on screen
        return min((c for c in self._best.values() if c.fitness == top), key=lambda c: c.seed)

    def pick(self, walk_ended: bool) -> Candidate | None:
        """The walker to start showing now, or None to keep the one on screen. ``walk_ended``: the
        walk on screen has reached its end (or nothing is shown). Marks the result as shown."""
        want = self.wanted()
        if want is None:
            return None  # a chosen seed without a walker yet: the change stays pending
        shown = self.shown
        wrong_seed = shown is not None and (
            (self.live_seed != FOLLOW_BEST and shown.seed != self.live_seed)
            or (self._user_changed and want.seed != shown.seed)
        )
        self._user_changed = False
        if shown is not None and want.key == shown.key:
            return None
        if shown is None or walk_ended or wrong_seed:
            self.shown = want
            return want
        return None
