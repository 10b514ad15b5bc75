"""The walker on the live view's 3D panel: which one (:mod:`~ppdw_evolve.live.choice`), its walk
looping at real time (:mod:`~ppdw_evolve.live.walk_loop`), and the next one, re-simulated in a
helper thread while the walk on screen goes on (~0.2 s for a 6 s demo walk on an idle machine,
seconds on a busy one). A walk that ends before its successor is ready holds its last pose.

Used by the view's thread only (the helper thread runs the simulation and nothing else); times
come from the caller (ns since the epoch).
"""

from __future__ import annotations

from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor

from ppdw_sim.experiment.config import ExperimentConfig

from ppdw_evolve.live.choice import Candidate, WalkerChoice
from ppdw_evolve.live.walk_loop import WalkLoop
from ppdw_evolve.mcap.run_recorder import walk_frames
from ppdw_evolve.mcap.walk_replay import ReplayMessage


class Screen:
    """What the 3D panel shows. ``wake()`` is called (on the helper thread) when a walker is
    ready; ``on_walker(text)`` when one starts (``seed=S generation=G fitness=F``)."""

    def __init__(
        self,
        config: ExperimentConfig,
        choice: WalkerChoice,
        frame_every: int,
        pause_s: float,
        wake: Callable[[], None],
        on_walker: Callable[[str], None],
    ) -> None:
        self.config = config
        self.choice = choice
        self.frame_every = frame_every
        self.pause_s = pause_s
        self._wake = wake
        self._on_walker = on_walker
        self.walk: WalkLoop | None = None
        self.walkers = 0
        """How many walkers were shown (each re-simulated once)."""
        self._simulator = ThreadPoolExecutor(max_workers=1, thread_name_prefix="ppdw-live-sim")
        self._next: tuple[Candidate, Future, bool] | None = None
        """The walker being prepared: candidate, its simulation, whether it starts at once."""

    def offer(self, record) -> None:
        """A committed generation (an evolution.GenerationRecord): its seed's best so far."""
        self.choice.offer(int(record.seed), int(record.best_generation), float(record.best_result["fitness"]),
                          [float(x) for x in record.best_loci])  # fmt: skip

    def holding(self) -> bool:
        """The walk on screen has ended and its successor is still being simulated."""
        return self.walk is not None and self.walk.walked() and self._next is not None and not self._next[2]

    def next_due_ns(self) -> int | None:
        """When the next message is due (None: nothing to send until woken)."""
        return None if self.walk is None or self.holding() else self.walk.next_due_ns()

    def step(self, now: int) -> list[ReplayMessage]:
        """Choose, prepare and start walkers, then the walk's messages due at ``now``.
        RuntimeError if a walker failed to simulate (it is not retried; the walk on screen stays)."""
        self._choose(now)
        if self.walk is None or self.holding():
            return []
        return self.walk.due(now)

    def late_subscriber(self, now: int) -> list[ReplayMessage]:
        """For a client that just subscribed: the body (stamped ``now``) and the pose on screen."""
        if self.walk is None:
            return []
        description = self.walk.description()
        return [
            ReplayMessage(description.topic, description.type_name, description.cdr, now),
            *self.walk.last_pose,
        ]

    def close(self) -> None:
        """Stop the helper thread (a simulation under way is abandoned)."""
        self._simulator.shutdown(wait=False, cancel_futures=True)

    def _choose(self, now: int) -> None:
        """A new walker starts at once if nothing is on screen or the user chose another seed, else
        when the walk on screen has ended (its loop's end, or once the simulation is done)."""
        walk = self.walk
        ended = walk is None or walk.walked()
        candidate = self.choice.pick(ended)
        if candidate is not None:  # a newer choice replaces one still being prepared
            if self._next is not None:
                self._next[1].cancel()
            future = self._simulator.submit(self._prepare, candidate)
            future.add_done_callback(lambda _: self._wake())
            self._next = (candidate, future, walk is None or not ended)
        if self._next is None or not self._next[1].done():
            return
        candidate, future, at_once = self._next
        if future.cancelled():
            self._next = None
            return
        if future.exception() is not None:
            self._next = None
            raise RuntimeError(f"re-simulating walker {candidate.key}: {future.exception()!r}")
        if at_once or walk is None or (walk.walked() and now >= walk.loop_end_ns):
            self._next = None
            new = future.result()
            new.begin(now)
            self.walk = new
            self.walkers += 1
            self._on_walker(
                f"seed={candidate.seed} generation={candidate.generation} fitness={candidate.fitness!r}"
            )

    def _prepare(self, candidate: Candidate) -> WalkLoop:
        """The candidate's walk, re-simulated and ready to loop (the helper thread)."""
        urdf, frames = walk_frames(self.config, list(candidate.loci), self.frame_every)
        return WalkLoop(urdf, frames, 0, pause_s=self.pause_s)
