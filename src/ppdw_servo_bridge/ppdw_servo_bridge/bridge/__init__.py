"""The bridge core without ROS: joint commands (rad) -> calibrated, clamped pulses on a serial port.

* ``calibration``: joint angle <-> servo pulse, and the one safety clamp.
* ``drivers``: controller operations (targets, off, queries) composed from the codecs.
* ``transport``: the serial port, with timeouts and reconnection with backoff.
* ``core``: command validation, clamp, rate limit, watchdog, stop/start, device I/O.
* ``config``: the nodes' parameter sets as validated dataclasses.
* ``logutil``: throttled logging and forwarding to a ROS node's logger.

May import: ``protocols``; never ``mock`` or ``nodes``.
"""
