"""The main() plumbing the record and play nodes share: init, spin, clean stop, exit code.

SIGINT/SIGTERM (rclpy's handlers turn them into ExternalShutdownException, or a failure inside a
call once the context is gone) are a normal stop; a startup error of the given kinds is one log
line and exit code 2; anything else while the context is alive is a real bug and propagates.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from typing import TypeVar

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node

N = TypeVar("N", bound=Node)
PARAMETER_ERRORS = (
    rclpy.exceptions.InvalidParameterValueException,
    rclpy.exceptions.InvalidParameterTypeException,
)


def run_node(
    make: Callable[[], N],
    spin: Callable[[N], None],
    close: Callable[[N], None],
    startup_errors: tuple[type[BaseException], ...],
    log: logging.Logger,
    args: list[str] | None = None,
) -> int:
    """Create the node, `spin` it, always `close` and destroy it; returns the exit code."""
    rclpy.init(args=args)
    node: N | None = None
    code = 0
    try:
        node = make()
        spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except (*startup_errors, *PARAMETER_ERRORS) as exc:
        log.error("%s", exc)
        code = 2
    except Exception:
        if rclpy.ok():
            raise
        # a signal shut the context down while starting or inside a callback: a normal stop
    finally:
        if node is not None:
            close(node)
            node.destroy_node()
        rclpy.try_shutdown()
    return code
