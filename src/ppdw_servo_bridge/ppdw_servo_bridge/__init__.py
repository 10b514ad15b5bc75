"""ppdw_servo_bridge: streams an evolved gait to an RC servo controller over serial.

Subpackages, in the order data flows (gait -> bridge -> protocol -> device):

* ``gait``: the gait a player streams (gait files -> ``ppdw_sim.description.control.Gait``, sampling).
* ``bridge``: the bridge core without ROS (calibration, the one clamp, drivers, transport, config).
* ``protocols``: pure codecs of the controllers' serial protocols (Maestro, SSC-32).
* ``mock``: mock servo controllers on a pseudo-terminal, to run without hardware.
* ``nodes``: the executables (``bridge``, ``gait_player``, ``mock_servo``), thin, on top.

``demo_stream`` (``python -m ppdw_servo_bridge.demo_stream``) runs the installed nodes end to end
against a mock device; it sits above everything else.
"""
