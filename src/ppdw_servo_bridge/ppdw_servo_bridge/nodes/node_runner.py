"""main() plumbing shared by the package's nodes: init, spin, clean shutdown on SIGINT/SIGTERM.

rclpy's default signal handlers turn SIGINT and SIGTERM into an ExternalShutdownException out of
spin (or, when the signal lands inside a callback, into that callback's error on the shut-down
context, which counts as the same clean stop); the node's ``close()`` then runs (the bridge sends its safe pose: the serial port needs no
ROS context). A :class:`StartupError` is a configuration problem reported as one clear log line
(exit status 1); so is a parameter the node does not declare: every :class:`ManagedNode` is a
``ppdw_sim.nodes.parameters.StrictParameters`` and calls ``refuse_unknown_overrides()`` once its
parameters are declared (a later ``set_parameters`` with an unknown name is refused with the reason).
"""

from __future__ import annotations

from collections.abc import Callable

import rclpy
from ppdw_sim.nodes.parameters import StrictParameters, UnknownParameterError
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.task import Future


class StartupError(RuntimeError):
    """The node cannot start (bad parameters, missing port): exit with this message, no traceback."""


class ManagedNode(StrictParameters, Node):
    """A Node with a ``finished`` future (set it to end main), a ``close()`` hook, and undeclared
    parameters refused (``refuse_unknown_overrides()`` at the end of the declarations)."""

    def __init__(self, name: str, **kwargs) -> None:
        super().__init__(name, **kwargs)
        self.finished: Future = Future()
        self.exit_code = 0

    def close(self) -> None:
        """Release resources; called once after spinning ends, even without a ROS context."""


def run(factory: Callable[[], ManagedNode], name: str, args: list[str] | None = None) -> int:
    """Create the node, spin until finished or a signal, close it; returns the exit code."""
    rclpy.init(args=args)
    node: ManagedNode | None = None
    code = 0
    try:
        node = factory()
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        executor.spin_until_future_complete(node.finished)
        code = node.exit_code
    except (StartupError, UnknownParameterError) as exc:
        rclpy.logging.get_logger(name).fatal(str(exc))
        code = 1
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        if rclpy.ok():
            raise  # a real failure: the traceback says where
        # SIGINT/SIGTERM shut the context down while a callback ran (its publish or timer then raises
        # on the invalid context instead of spin raising ExternalShutdownException): a clean stop
        rclpy.logging.get_logger(name).debug("stopped by a signal inside a callback", exc_info=True)
    finally:
        if node is not None:
            node.close()
            node.destroy_node()
        rclpy.try_shutdown()
    return code
