"""Serial transport with read/write timeouts and reconnection with exponential backoff.

:class:`SerialTransport` wraps ``serial.serial_for_url`` (a device path such as ``/dev/ttyACM0``, a
pty, or any pyserial URL). A failed write or read closes the port; :meth:`SerialTransport.maintain`
reopens it once the backoff has elapsed (doubling from ``min_backoff_s`` to ``max_backoff_s``). The
opener and the clock are injected, so the logic is testable without a device.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from typing import Any

import serial

try:
    from termios import error as _TermiosError  # raised by tcflush & co. on a vanished pty
except ImportError:  # not POSIX
    _TermiosError = OSError

_LOG = logging.getLogger(__name__)
#: What a failing port raises: pyserial's exception, OS errors, and termios errors (not OSErrors).
IO_ERRORS: tuple[type[BaseException], ...] = (serial.SerialException, OSError, _TermiosError)


class TransportError(RuntimeError):
    """The port cannot be opened (raised by :meth:`SerialTransport.open` only)."""


class SerialTransport:
    """A serial port that survives being unplugged: I/O errors close it, maintain() reopens it."""

    def __init__(
        self,
        url: str,
        baud: int = 115200,
        read_timeout_s: float = 0.05,
        write_timeout_s: float = 0.5,
        min_backoff_s: float = 0.2,
        max_backoff_s: float = 2.0,
        opener: Callable[..., Any] = serial.serial_for_url,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        if read_timeout_s <= 0 or write_timeout_s <= 0:
            raise ValueError("read and write timeouts must be > 0 (a query without one can block forever)")
        if not 0 < min_backoff_s <= max_backoff_s:
            raise ValueError("backoff must satisfy 0 < min_backoff_s <= max_backoff_s")
        self.url = url
        self.baud = baud
        self.read_timeout_s = read_timeout_s
        self.write_timeout_s = write_timeout_s
        self.min_backoff_s = min_backoff_s
        self.max_backoff_s = max_backoff_s
        self._opener = opener
        self._clock = clock
        self._port: Any = None
        self._backoff_s = min_backoff_s
        self._next_attempt_s = 0.0
        self.failures = 0
        self.reconnects = 0
        self.last_error = ""

    @property
    def is_open(self) -> bool:
        """True while the port is open."""
        return self._port is not None

    def _open_port(self) -> Any:
        port = self._opener(
            self.url, baudrate=self.baud, timeout=self.read_timeout_s, write_timeout=self.write_timeout_s
        )
        try:
            port.reset_input_buffer()
        except (*IO_ERRORS, AttributeError):
            pass
        return port

    def open(self) -> None:
        """Open the port now; TransportError (with the reason) if it cannot be opened."""
        try:
            self._port = self._open_port()
        except (*IO_ERRORS, ValueError) as exc:
            self.last_error = str(exc)
            raise TransportError(f"cannot open serial port {self.url!r}: {exc}") from None
        self._backoff_s = self.min_backoff_s

    def mark_failed(self, reason: str) -> None:
        """Close the port after an I/O error and schedule the next reconnection attempt."""
        if self._port is not None:
            _LOG.warning("serial port %s failed (%s): closing it, will retry", self.url, reason)
            try:
                self._port.close()
            except IO_ERRORS:
                pass
        self._port = None
        self.failures += 1
        self.last_error = reason
        self._next_attempt_s = self._clock() + self._backoff_s

    def maintain(self) -> bool:
        """Reopen a closed port when its backoff has elapsed; True if it was reopened just now."""
        if self._port is not None or self._clock() < self._next_attempt_s:
            return False
        try:
            self._port = self._open_port()
        except (*IO_ERRORS, ValueError) as exc:
            self.last_error = str(exc)
            self._next_attempt_s = self._clock() + self._backoff_s
            _LOG.debug("reopening %s failed (%s); next try in %.2f s", self.url, exc, self._backoff_s)
            self._backoff_s = min(self.max_backoff_s, 2.0 * self._backoff_s)
            return False
        self._backoff_s = self.min_backoff_s
        self.reconnects += 1
        _LOG.info("serial port %s reopened", self.url)
        return True

    def write(self, data: bytes) -> bool:
        """Send data; False (and the port closed) if the port is closed or the write fails."""
        if self._port is None:
            return False
        if not data:
            return True
        try:
            self._port.write(data)  # no flush(): tcdrain has no timeout and can block forever
        except IO_ERRORS as exc:
            self.mark_failed(f"write: {exc}")
            return False
        return True

    def query(self, request: bytes, reply_len: int) -> bytes | None:
        """Send request and read exactly reply_len bytes; None on timeout (port kept) or I/O error."""
        if self._port is None:
            return None
        try:
            self._port.reset_input_buffer()
            self._port.write(request)
            reply = self._port.read(reply_len)
        except IO_ERRORS as exc:
            self.mark_failed(f"query: {exc}")
            return None
        if len(reply) != reply_len:
            _LOG.debug(
                "query %s: %d of %d reply bytes before timeout", request.hex(" "), len(reply), reply_len
            )
            return None
        return bytes(reply)

    def close(self) -> None:
        """Close the port (no reconnection is scheduled until maintain() is called)."""
        if self._port is not None:
            try:
                self._port.close()
            except IO_ERRORS:
                pass
        self._port = None
