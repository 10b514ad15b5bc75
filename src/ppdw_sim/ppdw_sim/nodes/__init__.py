"""The executables: ``sim`` (the ROS 2 simulation node), the ``evaluate`` and ``joint_response``
CLIs. Thin: they map parameters, topics and arguments onto the layers below."""
