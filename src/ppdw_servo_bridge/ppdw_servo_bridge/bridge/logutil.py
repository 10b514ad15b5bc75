"""Logging helpers shared by the core modules: throttling, and forwarding to a ROS node's logger.

The core modules log through the standard :mod:`logging` package (loggers under
``ppdw_servo_bridge``); a node attaches :class:`ForwardingHandler` so those records reach its own
logger (and /rosout). Nothing here imports rclpy.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from typing import Any


class Throttle:
    """Allows one event per key every period_s (a throttled warning's gate)."""

    def __init__(self, period_s: float = 1.0, clock: Callable[[], float] = time.monotonic) -> None:
        self.period_s = period_s
        self._clock = clock
        self._last_s: dict[str, float] = {}
        self.suppressed: dict[str, int] = {}

    def ready(self, key: str) -> bool:
        """True if an event for key may be reported now (and records it); counts suppressed ones."""
        now = self._clock()
        last = self._last_s.get(key)
        if last is not None and now - last < self.period_s:
            self.suppressed[key] = self.suppressed.get(key, 0) + 1
            return False
        self._last_s[key] = now
        return True

    def take_suppressed(self, key: str) -> int:
        """Number of events for key suppressed since the last report (and resets it)."""
        return self.suppressed.pop(key, 0)


class ThrottledLogger:
    """A logger whose warnings are throttled per key; suppressed repeats are counted in the next one."""

    def __init__(
        self, logger: logging.Logger, period_s: float = 1.0, clock: Callable[[], float] = time.monotonic
    ):
        self.logger = logger
        self.throttle = Throttle(period_s, clock)

    def warning(self, key: str, message: str) -> bool:
        """Log message at WARNING unless key was reported less than period_s ago; True if logged."""
        if not self.throttle.ready(key):
            return False
        skipped = self.throttle.take_suppressed(key)
        self.logger.warning(message + (f" (+{skipped} similar suppressed)" if skipped else ""))
        return True


class ForwardingHandler(logging.Handler):
    """Sends log records to an rclpy-style logger (an object with debug/info/warning/error/fatal)."""

    def __init__(self, target: Any) -> None:
        super().__init__(logging.DEBUG)
        self._target = target

    def emit(self, record: logging.LogRecord) -> None:
        try:
            message = self.format(record)
            if record.levelno >= logging.CRITICAL:
                self._target.fatal(message)
            elif record.levelno >= logging.ERROR:
                self._target.error(message)
            elif record.levelno >= logging.WARNING:
                self._target.warning(message)
            elif record.levelno >= logging.INFO:
                self._target.info(message)
            else:
                self._target.debug(message)
        except Exception:  # noqa: BLE001 - a log line must never take the node down
            self.handleError(record)


def forward_package_logs(target: Any, level: int = logging.INFO) -> ForwardingHandler:
    """Route the ``ppdw_servo_bridge`` loggers to target (a node logger); returns the handler."""
    handler = ForwardingHandler(target)
    package_logger = logging.getLogger("ppdw_servo_bridge")
    package_logger.addHandler(handler)
    package_logger.setLevel(level)
    package_logger.propagate = False
    return handler
