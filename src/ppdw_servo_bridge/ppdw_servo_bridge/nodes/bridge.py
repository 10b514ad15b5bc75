"""``bridge``: joint commands (rad) -> calibrated, clamped servo pulses on a serial controller.

Parameters (see bridge/config.py and docs/nodes.md): port, baud, protocol, device_number, crc,
timeout_s, max_send_rate_hz, state_rate_hz, readback, diagnostics_rate_hz, hardware_timeout_s,
read_timeout_s, reconnect_min_s, reconnect_max_s, wait_for_port, joints, and per joint
``<joint>.{channel, center_us, us_per_rad, min_us, max_us, safe_rad, speed_us_s, acceleration}``.
Subscribes ``joint_commands`` (sensor_msgs/JointState) and ``~/commands``
(std_msgs/Float64MultiArray, in ``joints`` order); publishes ``joint_states`` and ``diagnostics``;
serves ``~/stop`` and ``~/start`` (std_srvs/Trigger). All logic lives in bridge.core.BridgeCore.
"""

from __future__ import annotations

import sys
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
from rclpy.parameter import Parameter
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import Trigger

from ppdw_servo_bridge.bridge.config import (
    BRIDGE_DEFAULTS,
    DYNAMIC_GLOBALS,
    DYNAMIC_JOINT_KEYS,
    JOINT_DEFAULTS,
    bridge_config,
)
from ppdw_servo_bridge.bridge.core import BridgeCore, Mode
from ppdw_servo_bridge.bridge.drivers import make_driver
from ppdw_servo_bridge.bridge.logutil import forward_package_logs
from ppdw_servo_bridge.bridge.transport import SerialTransport, TransportError
from ppdw_servo_bridge.nodes.node_runner import ManagedNode, StartupError, run

DESCRIPTIONS = {
    "port": "serial device or pyserial URL of the controller",
    "baud": "baud rate (ignored by the Maestro's USB Command Port)",
    "protocol": "maestro | maestro_pololu | ssc32",
    "device_number": "Maestro device number for the Pololu protocol",
    "crc": "append the Maestro CRC-7 byte (enable CRC in the Maestro too)",
    "timeout_s": "watchdog: no command for this long sends the safe pose (s)",
    "max_send_rate_hz": "highest rate at which targets are written (Hz)",
    "state_rate_hz": "joint_states publishing rate (Hz)",
    "readback": "read joint_states positions back from the controller",
    "diagnostics_rate_hz": "diagnostics and device-error polling rate (Hz)",
    "hardware_timeout_s": "the Maestro's own serial timeout as set in Maestro Control Center (s, 0 = off)",
    "read_timeout_s": "serial read timeout for queries (s)",
    "reconnect_min_s": "first retry delay after the port fails (s)",
    "reconnect_max_s": "longest retry delay (s)",
    "wait_for_port": "start even if the port is missing and keep retrying",
    "joints": "physical joint names; one parameter block per joint",
    "channel": "controller channel",
    "center_us": "pulse at 0 rad (us)",
    "us_per_rad": "pulse change per radian (us/rad), negative reverses",
    "min_us": "lowest pulse ever sent (us)",
    "max_us": "highest pulse ever sent (us)",
    "safe_rad": 'safe pose (rad) for watchdog, stop and shutdown, or "off" to stop the pulses',
    "speed_us_s": "servo speed limit sent to the controller (us/s, 0 = unlimited)",
    "acceleration": "Maestro acceleration limit (0-255, 0 = unlimited)",
}
_FLOAT_KEYS = {k for k, v in {**BRIDGE_DEFAULTS, **JOINT_DEFAULTS}.items() if isinstance(v, float)}


class BridgeNode(ManagedNode):
    """Maps the bridge's parameters, topics, services and timers onto a BridgeCore."""

    def __init__(self) -> None:
        super().__init__("bridge")
        forward_package_logs(self.get_logger())
        self._names: list[str] = []
        for key, default in BRIDGE_DEFAULTS.items():
            self._declare(key, key, default, key in DYNAMIC_GLOBALS)
        joints = self.get_parameter("joints").value
        for joint in joints:
            for key, default in JOINT_DEFAULTS.items():
                self._declare(f"{joint}.{key}", key, default, key in DYNAMIC_JOINT_KEYS)
        self.refuse_unknown_overrides()  # e.g. a joint block for a joint not in `joints`
        try:
            cfg = bridge_config(self._values())
        except ValueError as exc:
            raise StartupError(f"invalid parameters: {exc}") from None
        self.cfg = cfg
        transport = SerialTransport(
            cfg.port,
            cfg.baud,
            cfg.read_timeout_s,
            min_backoff_s=cfg.reconnect_min_s,
            max_backoff_s=cfg.reconnect_max_s,
        )
        driver = make_driver(cfg.protocol, cfg.device_number, cfg.crc)
        self.core = BridgeCore(
            cfg.joints, driver, transport, cfg.timeout_s, cfg.max_send_rate_hz, cfg.keepalive_s
        )
        try:
            self.core.connect()
        except TransportError as exc:
            if not cfg.wait_for_port:
                raise StartupError(f"{exc}; set the port parameter (or wait_for_port:=true)") from None
            self.get_logger().warning(f"{exc}; retrying (wait_for_port)")
            transport.mark_failed(str(exc))
        self._state_pub = self.create_publisher(JointState, "joint_states", 10)
        self._diag_pub = self.create_publisher(DiagnosticArray, "diagnostics", 10)
        self.create_subscription(JointState, "joint_commands", self._on_joint_commands, 10)
        self.create_subscription(Float64MultiArray, "~/commands", self._on_commands, 10)
        self.create_service(Trigger, "~/stop", self._on_stop)
        self.create_service(Trigger, "~/start", self._on_start)
        self.create_timer(1.0 / cfg.max_send_rate_hz, self._guard(self.core.tick))
        self.create_timer(1.0 / cfg.state_rate_hz, self._guard(self._publish_state))
        self.create_timer(1.0 / cfg.diagnostics_rate_hz, self._guard(self._publish_diagnostics))
        self.add_on_set_parameters_callback(self._validate_parameters)
        self.add_post_set_parameters_callback(self._apply_parameters)
        names = ", ".join(f"{j.name}->ch{j.channel}" for j in cfg.joints)
        self.get_logger().info(f"{cfg.protocol} on {cfg.port}: {names}; watchdog {cfg.timeout_s:.2f} s")

    def _declare(self, name: str, key: str, default: Any, dynamic: bool) -> None:
        descriptor = ParameterDescriptor(
            description=DESCRIPTIONS[key],
            read_only=not dynamic,
            dynamic_typing=key in _FLOAT_KEYS or key == "safe_rad",
        )
        try:
            self.declare_parameter(name, default, descriptor)
        except Exception as exc:  # noqa: BLE001 - rclpy raises several types for a bad override
            raise StartupError(f"parameter {name}: {exc}") from None
        self._names.append(name)

    def _values(self, changes: list[Parameter] | None = None) -> dict[str, Any]:
        values = {p.name: p.value for p in self.get_parameters(self._names)}
        values.update({p.name: p.value for p in changes or []})
        return values

    def _guard(self, fn):
        def call(*args: Any) -> None:
            try:
                fn(*args)
            except Exception as exc:  # noqa: BLE001 - a callback error must not kill the node
                self.get_logger().error(
                    f"{getattr(fn, '__name__', 'callback')} failed: {exc!r}", throttle_duration_sec=1.0
                )

        return call

    def _on_joint_commands(self, msg: JointState) -> None:
        self._guard(self.core.command_joint_state)(list(msg.name), list(msg.position))

    def _on_commands(self, msg: Float64MultiArray) -> None:
        self._guard(self.core.command_array)(list(msg.data))

    def _on_stop(self, _request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:
        response.message = self.core.stop()
        response.success = True
        return response

    def _on_start(self, _request: Trigger.Request, response: Trigger.Response) -> Trigger.Response:
        response.success = self.core.mode is Mode.STOPPED
        response.message = self.core.start()
        return response

    def _publish_state(self) -> None:
        angles = self.core.measured_angles() if self.cfg.readback else None
        if angles is None:
            angles = self.core.commanded_angles()
        if not angles:
            return
        msg = JointState()
        msg.header.stamp = self.get_clock().now().to_msg()
        msg.name = list(angles)
        msg.position = list(angles.values())
        self._state_pub.publish(msg)

    def _publish_diagnostics(self) -> None:
        errors = self.core.poll_errors()
        status = self.core.status()
        level = DiagnosticStatus.OK
        message = status["mode"]
        if status["connected"] != "True":
            level, message = (
                DiagnosticStatus.ERROR,
                f"port {self.cfg.port} disconnected: {status['last_port_error']}",
            )
        elif errors:
            level, message = DiagnosticStatus.WARN, f"controller errors: {', '.join(errors)}"
        elif self.core.mode in (Mode.WATCHDOG, Mode.STOPPED):
            level = DiagnosticStatus.WARN
        array = DiagnosticArray()
        array.header.stamp = self.get_clock().now().to_msg()
        array.status.append(
            DiagnosticStatus(
                level=level,
                name=f"{self.get_name()}: servo bridge",
                message=message,
                hardware_id=self.cfg.port,
                values=[KeyValue(key=k, value=v) for k, v in status.items()],
            )
        )
        self._diag_pub.publish(array)

    def _validate_parameters(self, params: list[Parameter]) -> SetParametersResult:
        try:
            bridge_config(self._values(params))
        except ValueError as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        except Exception as exc:  # noqa: BLE001 - a bad value of any type is rejected, never fatal
            return SetParametersResult(successful=False, reason=f"invalid value: {exc!r}")
        return SetParametersResult(successful=True)

    def _apply_parameters(self, params: list[Parameter]) -> None:
        try:
            self.cfg = bridge_config(self._values())
        except ValueError as exc:  # validated before; kept defensive so a set can never kill the node
            self.get_logger().error(f"parameter update not applied: {exc}")
            return
        self.core.set_joints(self.cfg.joints)
        self.core.timeout_s = self.cfg.timeout_s
        self.get_logger().info(f"parameters updated: {', '.join(f'{p.name}={p.value}' for p in params)}")

    def close(self) -> None:
        if hasattr(self, "core"):
            self.core.shutdown()


def main(args: list[str] | None = None) -> int:
    """Entry point of ``ros2 run ppdw_servo_bridge bridge``."""
    return run(BridgeNode, "bridge", args)


if __name__ == "__main__":
    sys.exit(main())
