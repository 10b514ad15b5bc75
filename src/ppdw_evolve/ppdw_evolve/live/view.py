"""A Foxglove WebSocket server streaming a running evolution (the evolve node's ``live_port``).

Channels: the topics of the run's MCAP log with the log's schemas (name ``pkg/msg/Type``, encoding
``ros2msg``, the same definition text) and message encoding ``cdr``. After each committed
generation: ``/evolve/best``, ``/evolve/generation`` and ``/evolve/progress`` at once, its
``/evolve/results`` spread out (:mod:`~ppdw_evolve.live.pacing`, 10 Hz); the same bytes the log
gets, stamped with the wall clock. ``/replay/robot_description``, ``/replay/joint_states``,
``/replay/tf``: one walker walking in a loop at real time (:mod:`~ppdw_evolve.live.screen`: a
newer best waits for the walk on screen to end; one seed at a time, ``live_seed``). So
``docs/foxglove/ppdw_run_layout.json`` works live as on the file.

Server capabilities: ``time`` (the server's clock, broadcast at every step of the view's thread,
before that step's messages: players stamp what they receive with it, not with their own clock)
and ``parameters`` (:mod:`~ppdw_evolve.live.controls`: ``live_seed`` set from the Parameters panel).

Isolation: the run only calls :meth:`LiveView.on_generation`, which puts the generation on a
bounded queue and returns (a full queue drops its oldest generation and counts it); everything
else runs in the view's own thread, and the SDK sends to each client from its own bounded outbox
(``backlog`` messages; a slow client loses the oldest). A client that subscribes late gets the
walker's ``robot_description`` and its current pose at once, and the last best genome; the plots
fill from then on (the MCAP log has the whole run). The server binds 127.0.0.1 only.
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

from ppdw_evolve.live.choice import FOLLOW_BEST, WalkerChoice
from ppdw_evolve.live.controls import LIVE_WALKER, Controls
from ppdw_evolve.live.pacing import Pacer
from ppdw_evolve.live.screen import Screen
from ppdw_evolve.live.walk_loop import REPLAY_PREFIX
from ppdw_evolve.mcap.run_recorder import RUN_TOPICS, generation_messages
from ppdw_evolve.mcap.schema import ros2msg_schema
from ppdw_evolve.mcap.walk_replay import ReplayMessage, replay_topics

_LOG = logging.getLogger(__name__)

HOST = "127.0.0.1"
DESCRIPTION_TOPIC, JOINT_STATES_TOPIC, TF_TOPIC = replay_topics(REPLAY_PREFIX)
TOPICS: dict[str, str] = dict(RUN_TOPICS)
"""Topic -> type: what the run's log holds (``mcap.run_recorder``), streamed live."""
RESULTS_TOPIC = "/evolve/results"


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
    """How many walkers were shown (each re-simulated once)."""
    errors: int = 0
    last_error: str = ""
    subscribed_topics: set[str] = field(default_factory=set)


class _Listener:
    """foxglove ServerListener: subscriptions (the view's thread then sends what a late client
    would otherwise miss) and parameters. Runs on the SDK's threads: tiny, never calls the server."""

    def __init__(self, on_subscribe: Callable[[str, int], None], controls: Controls) -> None:
        self._on_subscribe = on_subscribe
        self._controls = controls

    def on_subscribe(self, client: Any, channel: Any) -> None:
        self._on_subscribe(channel.topic, +1)

    def on_unsubscribe(self, client: Any, channel: Any) -> None:
        self._on_subscribe(channel.topic, -1)

    def on_get_parameters(self, client: Any, param_names: list[str], request_id: str | None = None) -> list:
        from foxglove import Parameter

        return [Parameter(name, value=value) for name, value in self._controls.get(param_names).items()]

    def on_set_parameters(self, client: Any, parameters: list, request_id: str | None = None) -> list:
        from foxglove import Parameter

        values = self._controls.set({p.name: p.get_value() for p in parameters})
        return [Parameter(name, value=value) for name, value in values.items()]


class LiveView:
    """The live view of one run. ``start()`` opens the server on ``host:port`` (LiveError if it
    cannot), ``on_generation(record)`` is called by the run after each commit, ``close()`` stops
    the thread and the server (idempotent). ``seeds``: the run's seeds (default: the config's,
    from 0); ``live_seed``: the walker to show (:mod:`~ppdw_evolve.live.choice`; ValueError if
    invalid). ``queue_size`` generations may wait for the thread; ``backlog`` messages per client
    in the SDK's outbox; ``frame_every`` simulation steps per replay frame (4 = 25 Hz at the 100 Hz
    step, as the log); ``results_interval_s`` between two ``/evolve/results``; ``linger_s``: how
    long ``close`` lets clients receive the last messages; ``clock`` gives ns since the epoch."""

    def __init__(
        self,
        config: ExperimentConfig,
        port: int,
        host: str = HOST,
        seeds: list[int] | None = None,
        live_seed: int = FOLLOW_BEST,
        queue_size: int = 16,
        backlog: int = 1024,
        frame_every: int = 4,
        pause_s: float = 0.5,
        results_interval_s: float = 0.1,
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
        choice = WalkerChoice(list(range(config.ga.seeds)) if seeds is None else seeds, live_seed)
        self.controls = Controls(choice.seeds, choice.live_seed, choice.check, self._wake_up)
        self._screen = Screen(config, choice, frame_every, pause_s, self._wake_up, self._walker_started)
        self._results: Pacer[ReplayMessage] = Pacer(results_interval_s, max(3.0, results_interval_s))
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
        self._last_best: ReplayMessage | None = None

    @property
    def url(self) -> str:
        """``ws://host:port``."""
        return f"ws://{self.host}:{self.port}"

    def start(self) -> None:
        """Open the server and its channels, start the thread."""
        import foxglove
        from foxglove import Channel, Context, Schema
        from foxglove.websocket import Capability

        context = self._context = Context()  # kept: dropping it closes every channel
        try:
            self._server = foxglove.start_server(
                name="ppdw evolve", host=self.host, port=self.port, context=context,
                capabilities=[Capability.Time, Capability.Parameters],
                server_listener=_Listener(self._subscribed, self.controls), message_backlog_size=self.backlog,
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
        self._screen.close()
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
    def _wake_up(self) -> None:
        self._wake.set()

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

    def _next_due_ns(self) -> int | None:
        times = (self._results.next_due_ns(), self._screen.next_due_ns())
        return min((t for t in times if t is not None), default=None)

    def _run(self) -> None:
        while not self._stop.is_set():
            due = self._next_due_ns()
            wait_s = 0.1 if due is None else min(0.1, max(0.0, (due - self.clock()) / 1e9))
            self._wake.wait(wait_s)
            self._wake.clear()
            try:
                self._step()
            except Exception as exc:  # never let the view die: count, log, go on
                self._failed(exc)
        try:  # what the run committed last is streamed before the server stops (no new walker)
            now = self._tick()
            self._drain(now)
            for message in self._results.drain():
                self._log(message, now)
        except Exception as exc:
            self._failed(exc)

    def _failed(self, exc: Exception) -> None:
        self.stats.errors += 1
        self.stats.last_error = repr(exc)
        _LOG.warning("live view: %r", exc)

    def _tick(self) -> int:
        """Broadcast the server's time (the ``time`` capability) and return it."""
        now = self.clock()
        if self._server is not None:
            self._server.broadcast_time(now)
        return now

    def _drain(self, now: int) -> None:
        """Stream every queued generation (each one's best is offered to the walker choice)."""
        while True:
            try:
                record = self._queue.get_nowait()
            except queue.Empty:
                break
            self._stream_generation(record, now)

    def _step(self) -> None:
        now = self._tick()  # before this step's messages, which are stamped <= it
        self._drain(now)
        choice = self._screen.choice
        if self.controls.live_seed != choice.live_seed:
            choice.select(self.controls.live_seed)  # checked by the controls already
        for reason in self.controls.take_refusals():
            self._status(f"live view: {reason}")
        with self._resend_lock:
            resend, self._resend = self._resend, set()
        if resend & {DESCRIPTION_TOPIC, TF_TOPIC, JOINT_STATES_TOPIC}:  # the body before its frames
            for message in self._screen.late_subscriber(now):
                self._log(message, message.log_ns)
        if "/evolve/best" in resend and self._last_best is not None:
            self._log(self._last_best, now)
        for message in self._screen.step(now):
            self._log(message, message.log_ns)
        for message in self._results.due(now):
            self._log(message, now)

    def _status(self, text: str) -> None:
        from foxglove import StatusLevel

        _LOG.warning("%s", text)
        self._server.publish_status(text, StatusLevel.Warning)

    def _walker_started(self, text: str) -> None:
        from foxglove import Parameter

        self.stats.walkers += 1
        self.controls.set_walker(text)
        self._server.publish_parameter_values([Parameter(LIVE_WALKER, value=text)])

    def _stream_generation(self, record, now: int) -> None:
        results = []
        for message in generation_messages(record):
            if message.topic == RESULTS_TOPIC:
                results.append(message)
                continue
            self._log(message, now)
            if message.topic == "/evolve/best":
                self._last_best = message
        self._results.push(results, now)
        self.stats.generations_streamed += 1
        self._screen.offer(record)
