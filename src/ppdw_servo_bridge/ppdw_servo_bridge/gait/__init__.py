"""The gait a player streams, always the simulator's own controller (never a copy of it).

* ``source``: gait files (genome or hand-written) -> ``ppdw_sim.description.control.Gait``.
* ``playback``: sampling a gait for streaming (joint mapping, amplitude scale, ramp-in, duration).

May import: ``ppdw_sim``; no other subpackage of ppdw_servo_bridge.
"""
