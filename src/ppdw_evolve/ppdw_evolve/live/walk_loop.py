"""One walker's walk, replayed in a loop at real time.

A :class:`WalkLoop` holds one walk (URDF and frames); ``due(now_ns)`` hands out the messages whose
time has come (``robot_description`` at each loop start, then ``joint_states`` and ``tf`` per
frame at ``loop start + t_s``), and starts the next loop ``pause_s`` after the last frame
(:attr:`loop_end_ns`). ``walked()`` says the loop's last frame is out (the walker stands still
for the pause: the moment to prepare the next walker, :mod:`ppdw_evolve.live.choice`).
Times come from the caller (ns since the epoch), so the loop is tested without waiting.
"""

from __future__ import annotations

from ppdw_evolve.mcap.walk_replay import ReplayMessage, WalkFrame, walk_replay_messages

REPLAY_PREFIX = "/replay"


class WalkLoop:
    """One walk looping from ``start_ns``; each loop's messages are stamped with that loop's times
    (header stamps and log times agree, as in the MCAP log). ValueError on a bad walk."""

    def __init__(self, urdf_xml: str, frames: list[WalkFrame], start_ns: int, pause_s: float = 0.5) -> None:
        if pause_s < 0:
            raise ValueError(f"pause_s must be >= 0, got {pause_s}")
        self.urdf_xml = urdf_xml
        self.frames = frames
        walk_ns = int(round((frames[-1].t_s if frames else 0.0) * 1e9))
        self.walk_ns = walk_ns
        self.period_ns = max(1, walk_ns + int(round(pause_s * 1e9)))
        self.loops = 0
        self.last_pose: list[ReplayMessage] = []
        """The last frame's messages handed out (``joint_states``, ``tf``): the pose on screen."""
        self._begin(start_ns)

    def _begin(self, start_ns: int) -> None:
        self.loop_start_ns = start_ns
        self._messages: list[ReplayMessage] = walk_replay_messages(
            self.urdf_xml, self.frames, start_ns, prefix=REPLAY_PREFIX
        )
        self._next = 0
        self.loops += 1

    @property
    def loop_end_ns(self) -> int:
        """When the current loop is over (its last frame plus the pause): the next one starts."""
        return self.loop_start_ns + self.period_ns

    def description(self) -> ReplayMessage:
        """The walker's ``robot_description`` message (its body)."""
        return self._messages[0]

    def walked(self) -> bool:
        """Every message of the current loop is handed out (the pause, or the loop is over)."""
        return self._next >= len(self._messages)

    def next_due_ns(self) -> int:
        """When the next message is due (the next loop's start once this loop is out)."""
        if self._next < len(self._messages):
            return self._messages[self._next].log_ns
        return self.loop_end_ns

    def due(self, now_ns: int) -> list[ReplayMessage]:
        """The messages due at ``now_ns`` not handed out yet; a loop that is over starts again at
        ``now_ns`` (after a stall the walk goes on from its start, it does not race to catch up)."""
        if self.walked() and now_ns >= self.loop_end_ns:
            self._begin(now_ns)
        out = []
        while self._next < len(self._messages) and self._messages[self._next].log_ns <= now_ns:
            out.append(self._messages[self._next])
            self._next += 1
        poses = [m for m in out if m.topic != self._messages[0].topic]
        if poses:
            self.last_pose = poses[-2:]
        return out
