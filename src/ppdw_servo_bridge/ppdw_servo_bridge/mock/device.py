"""Mock servo controllers on a pseudo-terminal: shared pieces and the pty runner.

An emulator (:mod:`.maestro`, :mod:`.ssc32`) turns received bytes into replies and
channel state; :class:`ServoChannel` moves a channel's position toward its target under speed and
acceleration limits; :class:`EventLog` records every target (and error) to a CSV file; and
:class:`PtyDevice` serves an emulator on a pty, optionally behind a stable symlink so a client can
reconnect to a restarted mock at the same path.

CSV columns: ``time_s`` (time.monotonic, comparable across processes on one machine), ``event``
(target | speed | acceleration | home | error), ``channel`` (-1 when not a channel's), ``value_us``
(the pulse as received, before the device's own clamping; 0 = off), ``detail``.
"""

from __future__ import annotations

import csv
import logging
import math
import os
import select
import threading
import tty
from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

_LOG = logging.getLogger(__name__)
CSV_FIELDS = ("time_s", "event", "channel", "value_us", "detail")


@dataclass(frozen=True)
class LogEvent:
    """One row of the event log."""

    time_s: float
    event: str
    channel: int
    value_us: float
    detail: str = ""


class EventLog:
    """Targets and errors as received, kept in memory and optionally appended to a CSV file."""

    def __init__(self, csv_path: str | Path | None = None, keep: bool = True) -> None:
        self.events: list[LogEvent] = []
        self._keep = keep
        self._lock = threading.Lock()
        self._file = None
        if csv_path is not None:
            self._file = open(csv_path, "w", newline="", encoding="utf-8")  # noqa: SIM115 - closed in close()
            self._writer = csv.writer(self._file)
            self._writer.writerow(CSV_FIELDS)
            self._file.flush()

    def record(
        self, time_s: float, event: str, channel: int = -1, value_us: float = 0.0, detail: str = ""
    ) -> None:
        """Append one event (flushed at once, so other processes can follow the file)."""
        row = LogEvent(time_s, event, channel, value_us, detail)
        with self._lock:
            if self._keep:
                self.events.append(row)
            if self._file is not None:
                self._writer.writerow((f"{time_s:.6f}", event, channel, f"{value_us:.2f}", detail))
                self._file.flush()

    def close(self) -> None:
        """Close the CSV file."""
        with self._lock:
            if self._file is not None:
                self._file.close()
                self._file = None


def read_event_log(csv_path: str | Path) -> list[LogEvent]:
    """Rows of an event-log CSV (a partly written last line is ignored)."""
    out = []
    with open(csv_path, newline="", encoding="utf-8") as f:
        for row in csv.DictReader(f):
            try:
                out.append(
                    LogEvent(
                        float(row["time_s"]),
                        row["event"],
                        int(row["channel"]),
                        float(row["value_us"]),
                        row["detail"] or "",
                    )
                )
            except (TypeError, ValueError, KeyError):
                continue
    return out


class ServoChannel:
    """One output: target and position in device units (0 = off), speed/acceleration limits.

    max_speed in units/s and max_accel in units/s^2 (0 = unlimited). A channel that is off jumps to
    its first target (the device does not know where the servo is).
    """

    def __init__(self) -> None:
        self.target = 0.0
        self.position = 0.0
        self.velocity = 0.0
        self.max_speed = 0.0
        self.max_accel = 0.0

    def set_target(self, target: float) -> None:
        """New target (0 stops the pulses at once)."""
        self.target = target
        if target == 0 or self.position == 0:
            self.position, self.velocity = target, 0.0

    @property
    def moving(self) -> bool:
        """True while the position has not reached the target."""
        return self.position != self.target

    def advance(self, dt_s: float) -> None:
        """Move toward the target for dt_s seconds under the limits."""
        if not self.moving or dt_s <= 0:
            return
        if self.max_speed == 0 and self.max_accel == 0:
            self.position, self.velocity = self.target, 0.0
            return
        distance = abs(self.target - self.position)
        speed = self.max_speed if self.max_speed > 0 else math.inf
        if self.max_accel > 0:
            # accelerate, but never faster than what still allows stopping at the target
            speed = min(
                speed, self.velocity + self.max_accel * dt_s, math.sqrt(2 * self.max_accel * distance)
            )
        step = speed * dt_s
        if step >= distance:
            self.position, self.velocity = self.target, 0.0
        else:
            self.position += math.copysign(step, self.target - self.position)
            self.velocity = speed


class ServoEmulator(ABC):
    """A controller fed with bytes: returns its replies and keeps the channels moving."""

    protocol: str

    def __init__(self, channels: int, log: EventLog | None, clock: Callable[[], float]) -> None:
        self.channels = [ServoChannel() for _ in range(channels)]
        self.log = log if log is not None else EventLog(keep=True)
        self.clock = clock
        self.errors: list[str] = []
        self._last_advance_s = clock()

    def advance(self, now: float | None = None) -> None:
        """Bring every channel's position up to time now."""
        now = self.clock() if now is None else now
        dt = now - self._last_advance_s
        self._last_advance_s = now
        for ch in self.channels:
            ch.advance(dt)

    def error(self, detail: str, now: float) -> None:
        """Record a malformed-input error."""
        self.errors.append(detail)
        self.log.record(now, "error", -1, 0.0, detail)
        _LOG.warning("%s mock: %s", self.protocol, detail)

    @abstractmethod
    def receive(self, data: bytes, now: float | None = None) -> bytes:
        """Process received bytes; returns the reply bytes."""

    def poll(self, now: float | None = None) -> None:
        """Periodic work (timeouts); called by the runner about every 10 ms."""
        self.advance(now)


class PtyDevice:
    """Serves an emulator on a new pty; ``path`` is the slave (or the symlink to it, if given)."""

    def __init__(self, emulator: ServoEmulator, link: str | Path | None = None, poll_s: float = 0.01) -> None:
        self.emulator = emulator
        self._master, self._slave = os.openpty()
        tty.setraw(self._slave)
        self.pty_path = os.ttyname(self._slave)
        self.link = Path(link) if link is not None else None
        if self.link is not None:
            tmp = self.link.with_name(f".{self.link.name}.{os.getpid()}")
            tmp.unlink(missing_ok=True)
            tmp.symlink_to(self.pty_path)
            os.replace(tmp, self.link)  # atomic: a client never sees the path missing
        self.path = str(self.link) if self.link is not None else self.pty_path
        self._poll_s = poll_s
        self._stop_r, self._stop_w = os.pipe()
        self._thread = threading.Thread(target=self._run, name="pty-device", daemon=True)
        self.bytes_received = 0
        self._closed = False

    def start(self) -> PtyDevice:
        """Start serving in a background thread."""
        self._thread.start()
        return self

    def _run(self) -> None:
        while True:
            ready, _, _ = select.select([self._master, self._stop_r], [], [], self._poll_s)
            now = self.emulator.clock()
            if self._stop_r in ready:
                return
            if self._master in ready:
                try:
                    data = os.read(self._master, 4096)
                except OSError:
                    data = b""
                if data:
                    self.bytes_received += len(data)
                    reply = self.emulator.receive(data, now)
                    if reply:
                        os.write(self._master, reply)
            self.emulator.poll(now)

    def close(self) -> None:
        """Stop serving, close the pty, and remove the symlink if it still points to it (idempotent)."""
        if self._closed:
            return
        self._closed = True
        os.write(self._stop_w, b"x")
        if self._thread.is_alive():
            self._thread.join(timeout=2.0)
        if self.link is not None and self.link.is_symlink() and os.readlink(self.link) == self.pty_path:
            self.link.unlink(missing_ok=True)
        for fd in (self._master, self._slave, self._stop_r, self._stop_w):
            try:
                os.close(fd)
            except OSError:
                pass
        self.emulator.log.close()
