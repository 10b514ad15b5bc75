"""A Foxglove WebSocket server streaming a running evolution (the evolve node's ``live_port``).

Channels: the topics of the run's MCAP log with the log's schemas (name ``pkg/msg/Type``, encoding
``ros2msg``, the same definition text) and message encoding ``cdr``: ``/evolve/results``,
``/evolve/best``, ``/evolve/progress`` (each committed generation, the same bytes the log gets,
stamped with the wall clock) and ``/replay/robot_description``, ``/replay/joint_states``,
``/replay/tf``: the current best walker (the best so far of the seed being evolved) walking in a
loop at real time; it switches when a better one is found (re-simulated here, in the view's
thread). So ``docs/foxglove/ppdw_run_layout.json`` works live as on the file.

Isolation: the run only calls :meth:`LiveView.on_generation`, which puts the generation on a
bounded queue and returns (a full queue drops its oldest generation and counts it); everything
else (serialization, re-simulation, the replay loop) runs in the view's own thread, and the SDK
sends to each client from its own bounded outbox (``backlog`` messages; a slow client loses the
oldest). A client that connects late gets the current walker's ``robot_description`` and the last
best genome when it subscribes; the plots fill from then on (the MCAP log has the whole run).
The server binds 127.0.0.1 only.
"""

from __future__ import annotations

import logging
import queue
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from ppdw_sim.experiment.config import ExperimentConfig

from ppdw_evolve.live.walk_loop import REPLAY_PREFIX, WalkLoop
from ppdw_evolve.mcap.run_recorder import (
    ARRAY_TYPE,
    STATUS_TYPE,
    STRING_TYPE,
    generation_messages,
    walk_frames,
)
from ppdw_evolve.mcap.schema import ros2msg_schema
from ppdw_evolve.mcap.walk_replay import JOINT_STATE_TYPE, TF_TYPE, ReplayMessage, replay_topics

_LOG = logging.getLogger(__name__)

HOST = "127.0.0.1"
DESCRIPTION_TOPIC, JOINT_STATES_TOPIC, TF_TOPIC = replay_topics(REPLAY_PREFIX)
TOPICS: dict[str, str] = {
    "/evolve/results": STRING_TYPE,
    "/evolve/best": ARRAY_TYPE,
    "/evolve/progress": STATUS_TYPE,
    DESCRIPTION_TOPIC: STRING_TYPE,
    JOINT_STATES_TOPIC: JOINT_STATE_TYPE,
    TF_TOPIC: TF_TYPE,
}
"""Topic -> type: what the run's log holds (``mcap.run_recorder``), streamed live."""


class LiveError(RuntimeError):
    """The live view cannot start (e.g. the port is taken); the message says which port."""


@dataclass
class LiveStats:
    """Counters of a live view (read any time; written by the view's thread and ``on_generation``)."""

    generations_received: int = 0
    generations_dropped: int = 0
    """Generations dropped because the queue was full (the view's thread fell behind the run)."""
    generations_streamed: int = 0
    messages_logged: int = 0
    walkers: int = 0
    """How many walkers were shown (a switch each time a better one was found)."""
    errors: int = 0
    last_error: str = ""
    subscribed_topics: set[str] = field(default_factory=set)


class _Listener:
    """foxglove ServerListener: remembers which topics a client subscribed to (the view's thread
    then sends what a late client would otherwise miss). Runs on the SDK's thread: tiny."""

    def __init__(self, on_subscribe: Callable[[str, int], None]) -> None:
        self._on_subscribe = on_subscribe

    def on_subscribe(self, client: Any, channel: Any) -> None:
        self._on_subscribe(channel.topic, +1)

    def on_unsubscribe(self, client: Any, channel: Any) -> None:
        self._on_subscribe(channel.topic, -1)


class LiveView:
    """The live view of one run. ``start()`` opens the server on ``host:port`` (LiveError if it
    cannot), ``on_generation(record)`` is called by the run after each commit, ``close()`` stops
    the thread and the server (idempotent). ``queue_size`` generations may wait for the thread;
    ``backlog`` messages per client in the SDK's outbox; ``frame_every`` simulation steps per replay
    frame (4 = 25 Hz at the 100 Hz step, as the log); ``linger_s``: how long ``close`` lets clients
    receive the last messages before the server stops; ``clock`` gives ns since the epoch."""

    def __init__(
        self,
        config: ExperimentConfig,
        port: int,
        host: str = HOST,
        queue_size: int = 16,
        backlog: int = 1024,
        frame_every: int = 4,
        pause_s: float = 0.5,
        linger_s: float = 1.0,
        clock: Callable[[], int] = time.time_ns,
    ) -> None:
        if not 1 <= port <= 65535:
            raise ValueError(f"port must be in 1..65535, got {port}")
        if queue_size < 1 or backlog < 1 or frame_every < 1:
            raise ValueError("queue_size, backlog and frame_every must be >= 1")
        self.config = config
        self.host, self.port = host, port
        self.backlog = backlog
        self.frame_every = frame_every
        self.pause_s = pause_s
        self.linger_s = linger_s
        self.clock = clock
        self.stats = LiveStats()
        self._queue: queue.Queue = queue.Queue(maxsize=queue_size)
        self._queue_lock = threading.Lock()
        self._stop = threading.Event()
        self._wake = threading.Event()
        self._resend: set[str] = set()
        self._resend_lock = threading.Lock()
        self._subscriptions = 0
        self._server: Any = None
        self._context: Any = None
        self._channels: dict[str, Any] = {}
        self._thread: threading.Thread | None = None
        self._walk: WalkLoop | None = None
        self._walk_key: tuple[int, int] | None = None
        self._last_best: ReplayMessage | None = None

    @property
    def url(self) -> str:
        """``ws://host:port``."""
        return f"ws://{self.host}:{self.port}"

    def start(self) -> None:
        """Open the server and its channels, start the thread."""
        import foxglove
        from foxglove import Channel, Context, Schema

        context = self._context = Context()  # kept: dropping it closes every channel
        try:
            self._server = foxglove.start_server(
                name="ppdw evolve", host=self.host, port=self.port, context=context,
                server_listener=_Listener(self._subscribed), message_backlog_size=self.backlog,
            )  # fmt: skip
        except Exception as exc:  # the SDK raises a RuntimeError subclass: report it plainly
            raise LiveError(f"live view: cannot listen on {self.host}:{self.port}: {exc}") from None
        for topic, type_name in TOPICS.items():
            schema = Schema(name=type_name, encoding="ros2msg", data=ros2msg_schema(type_name).encode())
            self._channels[topic] = Channel(topic, message_encoding="cdr", schema=schema, context=context)
        self._thread = threading.Thread(target=self._run, name="ppdw-live-view", daemon=True)
        self._thread.start()
        _LOG.debug("live view: %s", self.url)

    def on_generation(self, record) -> None:
        """Hand a committed generation (an evolution.GenerationRecord) to the view; never blocks."""
        with self._queue_lock:
            self.stats.generations_received += 1
            try:
                self._queue.put_nowait(record)
            except queue.Full:
                self._queue.get_nowait()  # the oldest goes: the newest generation matters most
                self._queue.put_nowait(record)
                self.stats.generations_dropped += 1
        self._wake.set()

    def close(self) -> None:
        """Stream what is queued, stop the thread (waits up to 5 s) and the server; logs the counters."""
        self._stop.set()
        self._wake.set()
        if self._thread is not None:
            self._thread.join(timeout=5.0)
            self._thread = None
        if self._subscriptions > 0 and self.linger_s > 0:
            time.sleep(self.linger_s)  # the SDK has no flush: let the outboxes send the last generation
        for channel in self._channels.values():
            channel.close()
        self._channels = {}
        if self._server is not None:
            server, self._server = self._server, None
            server.stop()
            self._context = None
            s = self.stats
            _LOG.info("live view stopped: %d generations streamed, %d dropped (queue full), %d walkers shown, "
                      "%d messages", s.generations_streamed, s.generations_dropped, s.walkers, s.messages_logged)  # fmt: skip

    # -- the view's thread -----------------------------------------------------------------
    def _subscribed(self, topic: str, change: int) -> None:
        with self._resend_lock:
            self._subscriptions += change
            if change > 0:
                self._resend.add(topic)
                self.stats.subscribed_topics.add(topic)
        self._wake.set()

    def _log(self, message: ReplayMessage, log_ns: int) -> None:
        channel = self._channels.get(message.topic)
        if channel is not None:
            channel.log(message.cdr, log_time=log_ns)
            self.stats.messages_logged += 1

    def _run(self) -> None:
        while not self._stop.is_set():
            now = self.clock()
            wait_s = 0.1 if self._walk is None else min(0.1, max(0.0, (self._walk.next_due_ns() - now) / 1e9))
            self._wake.wait(wait_s)
            self._wake.clear()
            try:
                self._step()
            except Exception as exc:  # never let the view die: count, log, go on
                self._failed(exc)
        try:  # what the run committed last is streamed before the server stops (no new walker)
            self._drain(new_walker=False)
        except Exception as exc:
            self._failed(exc)

    def _failed(self, exc: Exception) -> None:
        self.stats.errors += 1
        self.stats.last_error = repr(exc)
        _LOG.warning("live view: %r", exc)

    def _drain(self, new_walker: bool = True) -> None:
        """Stream every queued generation; only the last one may bring a new walker (re-simulated)."""
        records = []
        while True:
            try:
                records.append(self._queue.get_nowait())
            except queue.Empty:
                break
        for i, record in enumerate(records):
            self._stream_generation(record, new_walker and i == len(records) - 1)

    def _step(self) -> None:
        self._drain()
        with self._resend_lock:
            resend, self._resend = self._resend, set()
        now = self.clock()
        if DESCRIPTION_TOPIC in resend and self._walk is not None:
            self._log(ReplayMessage(DESCRIPTION_TOPIC, STRING_TYPE, self._description_cdr(), 0), now)
        if "/evolve/best" in resend and self._last_best is not None:
            self._log(self._last_best, now)
        if self._walk is not None:
            for message in self._walk.due(self.clock()):
                self._log(message, message.log_ns)

    def _description_cdr(self) -> bytes:
        from rclpy.serialization import serialize_message
        from std_msgs.msg import String

        assert self._walk is not None
        return serialize_message(String(data=self._walk.urdf_xml))

    def _stream_generation(self, record, new_walker: bool = True) -> None:
        now = self.clock()
        for message in generation_messages(record):
            self._log(message, now)
            if message.topic == "/evolve/best":
                self._last_best = message
        self.stats.generations_streamed += 1
        key = (int(record.seed), int(record.best_generation))
        if new_walker and key != self._walk_key:  # a better walker (or the next seed's first)
            self._walk_key = key  # set first: a walker that fails to simulate is not retried
            urdf, frames = walk_frames(self.config, [float(x) for x in record.best_loci], self.frame_every)
            self._walk = WalkLoop(urdf, frames, self.clock(), pause_s=self.pause_s)
            self.stats.walkers += 1
