"""``gait_player``: streams a gait (genome or hand-written file) as ``joint_commands``.

Parameters: genome (path), rate_hz, amplitude_scale (changeable while playing), ramp_s,
duration_s (0 = until stopped), joint_map (["sim_joint:physical_joint", ...], unset = identity),
min_subscribers (wait for that many subscribers before t = 0). Targets come from
ppdw_sim.description.control.Gait.targets_rad through playback.Playback; the node exits when the duration ends.
"""

from __future__ import annotations

import sys
import time
from typing import Any

from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
from rclpy.exceptions import ParameterUninitializedException
from rclpy.parameter import Parameter
from sensor_msgs.msg import JointState

from ppdw_servo_bridge.bridge.config import parse_joint_map
from ppdw_servo_bridge.gait.playback import Playback
from ppdw_servo_bridge.gait.source import load_gait
from ppdw_servo_bridge.nodes.node_runner import ManagedNode, StartupError, run


class GaitPlayerNode(ManagedNode):
    """Publishes Playback samples on a timer at rate_hz."""

    def __init__(self) -> None:
        super().__init__("gait_player")

        def declare(name: str, default: Any, description: str, dynamic: bool = False) -> None:
            descriptor = ParameterDescriptor(
                description=description, read_only=not dynamic, dynamic_typing=isinstance(default, float)
            )
            try:
                self.declare_parameter(name, default, descriptor)
            except Exception as exc:  # noqa: BLE001 - rclpy raises several types for a bad override
                raise StartupError(f"gait_player: parameter {name}: {exc}") from None

        declare("genome", "", "genome file (has 'loci') or hand-written gait file (JSON)")
        declare("rate_hz", 50.0, "publishing rate (Hz)")
        declare("amplitude_scale", 1.0, "amplitude multiplier, 0-2 (changeable while playing)", dynamic=True)
        declare("ramp_s", 1.0, "amplitude ramp-in time (s)")
        declare("duration_s", 0.0, "playing time (s), 0 = until stopped")
        declare("min_subscribers", 1, "subscribers of joint_commands to wait for before t = 0")
        self.declare_parameter(
            "joint_map",
            Parameter.Type.STRING_ARRAY,
            ParameterDescriptor(
                description='["sim_joint:physical_joint", ...]; unset = identity', read_only=True
            ),
        )
        self.refuse_unknown_overrides()
        try:
            entries = self.get_parameter("joint_map").value
        except ParameterUninitializedException:
            entries = []
        p = {
            n: self.get_parameter(n).value
            for n in ("genome", "rate_hz", "amplitude_scale", "ramp_s", "duration_s")
        }
        try:
            if not p["genome"]:
                raise ValueError("set the genome parameter to a genome or gait file")
            self.playback = Playback(
                gait=load_gait(p["genome"]),
                rate_hz=p["rate_hz"],
                amplitude_scale=self._scale(p["amplitude_scale"]),
                ramp_s=p["ramp_s"],
                duration_s=p["duration_s"],
                joint_map=parse_joint_map(entries),
            )
        except (ValueError, TypeError) as exc:
            raise StartupError(f"gait_player: {exc}") from None
        self._min_subscribers = max(0, int(self.get_parameter("min_subscribers").value))
        self._pub = self.create_publisher(JointState, "joint_commands", 10)
        self._start_s: float | None = None
        self._sent = 0
        self._waiting_logged = False
        self.add_on_set_parameters_callback(self._validate)
        self.add_post_set_parameters_callback(self._apply)
        self.create_timer(1.0 / self.playback.rate_hz, self._tick)
        mapping = ", ".join(f"{s}->{d}" for s, d in self.playback.joint_map.items())
        self.get_logger().info(
            f"playing {p['genome']} ({mapping}) at {self.playback.rate_hz:.0f} Hz, scale "
            f"{self.playback.amplitude_scale:g}, ramp {self.playback.ramp_s:g} s, "
            + (f"for {self.playback.duration_s:g} s" if self.playback.duration_s else "until stopped")
        )

    @staticmethod
    def _scale(value: Any) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float) or not 0.0 <= value <= 2.0:
            raise ValueError(f"amplitude_scale must be a number in [0, 2], got {value!r}")
        return float(value)

    def _validate(self, params: list[Parameter]) -> SetParametersResult:
        for param in params:
            if param.name == "amplitude_scale":
                try:
                    self._scale(param.value)
                except ValueError as exc:
                    return SetParametersResult(successful=False, reason=str(exc))
        return SetParametersResult(successful=True)

    def _apply(self, params: list[Parameter]) -> None:
        for param in params:
            if param.name == "amplitude_scale":
                self.playback.amplitude_scale = float(param.value)
                self.get_logger().info(f"amplitude_scale = {param.value:g}")

    def _tick(self) -> None:
        now = time.monotonic()
        if self._start_s is None:
            if self._pub.get_subscription_count() < self._min_subscribers:
                if not self._waiting_logged:
                    self.get_logger().info(
                        f"waiting for {self._min_subscribers} joint_commands subscriber(s)"
                    )
                    self._waiting_logged = True
                return
            self._start_s = now
            self.get_logger().info("subscriber present: t = 0")
        k = self.playback.next_index(now - self._start_s)
        if k is None:
            if not self.finished.done():
                self.get_logger().info(f"done: {self._sent} samples published")
                self.finished.set_result(True)
            return
        targets = self.playback.targets_at(k)
        msg = JointState()
        msg.header.stamp = self.get_clock().now().to_msg()
        msg.name = list(targets)
        msg.position = list(targets.values())
        self._pub.publish(msg)
        self._sent += 1


def main(args: list[str] | None = None) -> int:
    """Entry point of ``ros2 run ppdw_servo_bridge gait_player``."""
    return run(GaitPlayerNode, "gait_player", args)


if __name__ == "__main__":
    sys.exit(main())
