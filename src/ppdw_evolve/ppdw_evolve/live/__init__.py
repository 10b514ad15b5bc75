"""The live view of a running evolution: a Foxglove WebSocket server (``foxglove-sdk``) in the
evolve process, streaming the topics, schemas and encodings the run's MCAP log holds.

* ``choice``: which walker to show, and when it changes (pure logic);
* ``walk_loop``: one walker's replay, looping at real time (pure timing logic);
* ``pacing``: a burst of messages spread over time (pure logic);
* ``controls``: the parameters a client reads and sets (``live_seed``);
* ``screen``: the walker on the 3D panel (choice + walk loop + re-simulation in a helper thread);
* ``view``: the server, its channels and capabilities, the bounded queue fed by the run and the
  thread that streams (the evolve node's ``live_port``).

May import: ``mcap`` (the messages a log holds), ``ppdw_sim``; no rclpy node (serialization only).
"""
