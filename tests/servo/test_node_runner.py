"""nodes/node_runner.run: a signal that lands inside a callback is a clean stop; a real error is not.

In-process rclpy (loopback discovery, the conftest guard)."""

from __future__ import annotations

import pytest
import rclpy
from ppdw_servo_bridge.nodes.node_runner import ManagedNode, run


class _Raising(ManagedNode):
    """Its first timer callback optionally shuts the context down (what SIGTERM's handler does),
    then raises, as a publish on the shut-down context would."""

    def __init__(self, shut_down_first: bool) -> None:
        super().__init__("runner_probe")
        self.closed = False
        self.shut_down_first = shut_down_first
        self.create_timer(0.01, self._tick)

    def _tick(self) -> None:
        if self.shut_down_first:
            rclpy.shutdown()
        raise RuntimeError("publisher's context is invalid")

    def close(self) -> None:
        self.closed = True


def test_a_callback_error_after_the_context_shut_down_is_a_clean_stop():
    nodes = []

    def factory():
        nodes.append(_Raising(shut_down_first=True))
        return nodes[-1]

    assert run(factory, "runner_probe", args=[]) == 0
    assert nodes[0].closed


def test_a_callback_error_while_running_is_raised_and_the_node_still_closed():
    nodes = []

    def factory():
        nodes.append(_Raising(shut_down_first=False))
        return nodes[-1]

    with pytest.raises(RuntimeError, match="context is invalid"):
        run(factory, "runner_probe", args=[])
    assert nodes[0].closed
    assert not rclpy.ok()
