"""What the record and play nodes share: main() plumbing (init, spin, clean stop, exit code), the
message-type import and the number check of parameter values.

SIGINT/SIGTERM (rclpy's handlers turn them into ExternalShutdownException, or a failure inside a
call once the context is gone) are a normal stop; a startup error of the given kinds, a bad
parameter value or a parameter the node does not declare (the nodes are
``ppdw_sim.nodes.parameters.StrictParameters``) is one log line and exit code 2; anything else while
the context is alive is a real bug and propagates.
"""

from __future__ import annotations

import importlib
import logging
from collections.abc import Callable
from typing import Any, TypeVar

import rclpy
from ppdw_sim.nodes.parameters import StrictParameters, UnknownParameterError
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node

N = TypeVar("N", bound=Node)
__all__ = [
    "PARAMETER_ERRORS",
    "StrictParameters",
    "UnknownParameterError",
    "import_message_type",
    "is_number",
    "run_node",
]
PARAMETER_ERRORS = (
    rclpy.exceptions.InvalidParameterValueException,
    rclpy.exceptions.InvalidParameterTypeException,
    UnknownParameterError,  # StrictParameters.refuse_unknown_overrides: an undeclared name given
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


def import_message_type(type_name: str) -> Any:
    """``"sensor_msgs/msg/JointState"`` -> the Python message class; ImportError/ValueError if absent."""
    parts = type_name.split("/")
    if len(parts) != 3 or parts[1] != "msg":
        raise ValueError(f"not a message type name: {type_name!r}")
    module = importlib.import_module(f"{parts[0]}.msg")
    try:
        return getattr(module, parts[2])
    except AttributeError as exc:
        raise ImportError(f"{parts[0]}.msg has no type {parts[2]}") from exc


def is_number(value: Any) -> bool:
    """True for int/float parameter values (not bool): float parameters also accept ``:=1``."""
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def absolute_topic(name: str) -> str:
    """``name`` as a full topic name (a leading ``/`` added if missing)."""
    return name if name.startswith("/") else "/" + name


def topics_parameter(node: Node, name: str = "topics") -> list[str]:
    """The node's string-array parameter ``name`` as full topic names ([] while it is unset)."""
    try:
        topics = node.get_parameter(name).value or []
    except rclpy.exceptions.ParameterUninitializedException:
        return []
    return [absolute_topic(t) for t in topics]
