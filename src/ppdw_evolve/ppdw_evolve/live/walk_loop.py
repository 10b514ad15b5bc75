"""One walker's walk, replayed in a loop at real time.

A :class:`WalkLoop` holds one walk (URDF, frames and their transforms, checked and computed once);
``due(now_ns)`` hands out the messages whose time has come (``robot_description`` at each loop
start, then ``joint_states`` and ``tf`` per frame at ``loop start + t_s``, serialized when due:
a loop start costs nothing), and starts the next loop ``pause_s`` after the last frame
(:attr:`loop_end_ns`). ``walked()`` says the loop's last frame is out (the walker stands still
for the pause: the moment the next walker may start, :mod:`ppdw_evolve.live.choice`).
Times come from the caller (ns since the epoch), so the loop is tested without waiting.
"""

from __future__ import annotations

import dataclasses

from ppdw_evolve.mcap.walk_replay import (
    ReplayMessage,
    WalkFrame,
    description_message,
    frame_messages,
    walk_transforms,
)

REPLAY_PREFIX = "/replay"


class WalkLoop:
    """One walk looping from ``start_ns``; each loop's messages are stamped with that loop's times
    (header stamps and log times agree, as in the MCAP log). ValueError on a bad walk."""

    def __init__(self, urdf_xml: str, frames: list[WalkFrame], start_ns: int, pause_s: float = 0.5) -> None:
        if pause_s < 0:
            raise ValueError(f"pause_s must be >= 0, got {pause_s}")
        self.urdf_xml = urdf_xml
        self.frames = frames
        self._transforms = walk_transforms(urdf_xml, frames)
        self._offsets_ns = [int(round(f.t_s * 1e9)) for f in frames]
        self._description = description_message(urdf_xml, 0, REPLAY_PREFIX)
        self.walk_ns = self._offsets_ns[-1] if frames else 0
        self.period_ns = max(1, self.walk_ns + int(round(pause_s * 1e9)))
        self.loops = 0
        self.last_pose: list[ReplayMessage] = []
        """The last frame's messages handed out (``joint_states``, ``tf``): the pose on screen."""
        self.begin(start_ns)

    def begin(self, start_ns: int) -> None:
        """Start a loop at ``start_ns`` (its ``robot_description`` is due then)."""
        self.loop_start_ns = start_ns
        self._next = -1  # -1: the description, then frame indexes
        self.loops += 1

    @property
    def loop_end_ns(self) -> int:
        """When the current loop is over (its last frame plus the pause): the next one starts."""
        return self.loop_start_ns + self.period_ns

    def description(self) -> ReplayMessage:
        """The walker's ``robot_description`` message (its body), stamped at the loop's start."""
        return dataclasses.replace(self._description, log_ns=self.loop_start_ns)

    def walked(self) -> bool:
        """Every message of the current loop is handed out (the pause, or the loop is over)."""
        return self._next >= len(self.frames)

    def _due_ns(self, index: int) -> int:
        return self.loop_start_ns + (0 if index < 0 else self._offsets_ns[index])

    def next_due_ns(self) -> int:
        """When the next message is due (the next loop's start once this loop is out)."""
        if not self.walked():
            return self._due_ns(self._next)
        return self.loop_end_ns

    def due(self, now_ns: int) -> list[ReplayMessage]:
        """The messages due at ``now_ns`` not handed out yet; a loop that is over starts again at
        ``now_ns`` (after a stall the walk goes on from its start, it does not race to catch up)."""
        if self.walked() and now_ns >= self.loop_end_ns:
            self.begin(now_ns)
        out = []
        while not self.walked() and self._due_ns(self._next) <= now_ns:
            if self._next < 0:
                out.append(self.description())
            else:
                i = self._next
                pose = frame_messages(self.frames[i], self._transforms[i], self._due_ns(i), REPLAY_PREFIX)
                out += pose
                self.last_pose = pose
            self._next += 1
        return out
