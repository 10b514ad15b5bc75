"""The executables of ``ros2 run ppdw_servo_bridge ...``: thin nodes on top of the cores.

* ``bridge``: joint commands -> servo pulses (over ``bridge``).
* ``gait_player``: streams a gait as ``joint_commands`` (over ``gait``).
* ``mock_servo``: a mock controller on a pty (over ``mock``).
* ``node_runner``: the main() plumbing the nodes share.
* ``processes``: starting and stopping the installed executables as subprocesses (tests, demo, bench).

May import: ``bridge``, ``gait``, ``mock``, ``protocols``. A node never imports another node.
"""
