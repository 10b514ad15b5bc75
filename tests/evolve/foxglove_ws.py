"""A plain Foxglove WebSocket client for tests (the ``websockets`` package): the handshake, the
JSON ops (serverInfo, advertise, subscribe, parameters, status) and binary frames (message data,
time). A test helper.

Protocol (foxglove-sdk 0.30's server): subprotocol ``foxglove.sdk.v1``; the server sends
``serverInfo`` then ``advertise`` (channels: id, topic, encoding, schemaName, schema,
schemaEncoding); the client sends ``subscribe`` (subscriptions: id, channelId); each message then
arrives as a binary frame: opcode 0x01, uint32 subscription id, uint64 log time (ns), payload; a
server with the ``time`` capability sends opcode 0x02, uint64 time (ns) (little endian).
"""

from __future__ import annotations

import asyncio
import json
import struct
import threading
import time
from dataclasses import dataclass, field

import websockets

SUBPROTOCOL = "foxglove.sdk.v1"
LEGACY_SUBPROTOCOL = "foxglove.websocket.v1"
MESSAGE_DATA, TIME = 0x01, 0x02


@dataclass
class Received:
    """What a client saw: server info, advertised channels by id, messages (topic, log ns,
    payload), server times (ns), other JSON ops (parameterValues, status...), and the arrival
    order of times and messages (``("time", ns)`` / ``("message", topic)``)."""

    server_info: dict = field(default_factory=dict)
    channels: dict[int, dict] = field(default_factory=dict)
    messages: list[tuple[str, int, bytes]] = field(default_factory=list)
    times: list[int] = field(default_factory=list)
    ops: list[dict] = field(default_factory=list)
    events: list[tuple[str, object]] = field(default_factory=list)
    subprotocol: str | None = None
    closed: bool = False
    error: str = ""


def parse_message_frame(frame: bytes) -> tuple[int, int, bytes]:
    """``(subscription id, log time ns, payload)`` of a binary message-data frame."""
    if frame[0] != MESSAGE_DATA:
        raise ValueError(f"not a message-data frame: opcode {frame[0]}")
    sub_id, log_ns = struct.unpack_from("<IQ", frame, 1)
    return sub_id, log_ns, bytes(frame[13:])


async def connect(url: str, timeout_s: float, subprotocols: list[str] | None = None):
    """Connect, retrying until the server listens (a node that is still starting)."""
    deadline = time.monotonic() + timeout_s
    while True:
        try:
            return await websockets.connect(url, subprotocols=subprotocols or [SUBPROTOCOL], max_size=None,
                                            close_timeout=1.0)  # fmt: skip
        except (OSError, websockets.exceptions.InvalidHandshake) as exc:
            if isinstance(exc, websockets.exceptions.InvalidStatus) or time.monotonic() > deadline:
                raise  # an HTTP answer is the server's: not retried
            await asyncio.sleep(0.05)


async def _session(url: str, timeout_s: float, read: bool, out: Received, stop: threading.Event,
                   subprotocols: list[str] | None, requests: list[tuple[float, dict]]) -> None:  # fmt: skip
    ws = await connect(url, timeout_s, subprotocols)
    out.subprotocol = ws.subprotocol
    pending = sorted(requests, key=lambda r: r[0])
    subscribed_at = None
    try:
        subscriptions: dict[int, str] = {}
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline and not stop.is_set():
            now = time.monotonic()
            while pending and subscribed_at is not None and now >= subscribed_at + pending[0][0]:
                await ws.send(json.dumps(pending.pop(0)[1]))
            wait = deadline - now
            if pending and subscribed_at is not None:
                wait = min(wait, subscribed_at + pending[0][0] - now)
            try:
                raw = await asyncio.wait_for(ws.recv(), timeout=max(0.01, wait))
            except websockets.exceptions.ConnectionClosed:
                out.closed = True
                return
            except TimeoutError:
                continue
            if isinstance(raw, bytes):
                if raw[0] == TIME:
                    (ns,) = struct.unpack_from("<Q", raw, 1)
                    out.times.append(ns)
                    out.events.append(("time", ns))
                    continue
                sub_id, log_ns, payload = parse_message_frame(raw)
                out.messages.append((subscriptions[sub_id], log_ns, payload))
                out.events.append(("message", subscriptions[sub_id]))
                continue
            op = json.loads(raw)
            if op["op"] == "serverInfo":
                out.server_info = op
            elif op["op"] == "advertise":
                new = [c for c in op["channels"] if c["id"] not in out.channels]
                out.channels.update({c["id"]: c for c in new})
                subs = [{"id": 100 + c["id"], "channelId": c["id"]} for c in new]
                subscriptions.update({100 + c["id"]: c["topic"] for c in new})
                await ws.send(json.dumps({"op": "subscribe", "subscriptions": subs}))
                subscribed_at = time.monotonic() if subscribed_at is None else subscribed_at
                if not read:  # subscribed to everything, then never read again: a stuck client
                    while not stop.is_set() and time.monotonic() < deadline:
                        await asyncio.sleep(0.05)
                    return
            else:
                out.ops.append(op)
    finally:
        try:
            await ws.close()
        except Exception as exc:  # the server may already be gone
            out.error = out.error or repr(exc)


def watch(url: str, timeout_s: float, read: bool = True, stop: threading.Event | None = None,
          subprotocols: list[str] | None = None, requests: list[tuple[float, dict]] = (),
          out: Received | None = None) -> Received:  # fmt: skip
    """Connect (retrying up to ``timeout_s``), subscribe to every advertised channel, and collect
    messages until the server closes the connection or ``timeout_s`` passes. ``read=False``: after
    subscribing, stop reading (the socket stays open and unread until ``stop`` is set or the
    timeout). ``requests``: JSON ops sent ``(seconds after subscribing, op)``. ``stop`` also ends a
    reading session; ``out`` (default: a new one) fills as messages arrive, for a caller to poll."""
    out = Received() if out is None else out
    try:
        asyncio.run(
            _session(url, timeout_s, read, out, stop or threading.Event(), subprotocols, list(requests))
        )
    except Exception as exc:  # reported in ``error``, the test decides
        out.error = repr(exc)
    return out


def handshake(url: str, subprotocols: list[str], timeout_s: float = 10.0) -> tuple[int, str | None]:
    """``(HTTP status, accepted subprotocol)`` of one opening handshake (101 = accepted)."""

    async def run() -> tuple[int, str | None]:
        try:
            ws = await connect(url, timeout_s, subprotocols)
        except websockets.exceptions.InvalidStatus as exc:
            return exc.response.status_code, None
        try:
            return 101, ws.subprotocol
        finally:
            await ws.close()

    return asyncio.run(run())
