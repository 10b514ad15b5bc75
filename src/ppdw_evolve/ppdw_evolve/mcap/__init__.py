"""MCAP recording and replay, in the file layout rosbag2 writes.

* ``schema``: ROS 2 message definitions and QoS text as rosbag2 stores them.
* ``recorder``: writes serialized (CDR) messages into MCAP files (split, compression, crash-safe).
* ``reader``: reads MCAP files back (a file, split parts or a run folder), including unfinished ones.
* ``repair``: rewrites an unfinished file complete (summary, indexes), keeping whole generations.
* ``bag``: a folder of files as one rosbag2 bag: its ``metadata.yaml`` from the files' summaries.
* ``walk_replay``: a walker's simulated walk as TF / JointState / URDF for Foxglove and RViz.
* ``run_recorder``: what an evolution run records (the evolve node's ``record:=true``): one folder
  per run, numbered files, recovery of committed generations missing from the log on resume.

May import: ``ppdw_sim`` (``run_recorder``) and ROS message libraries; no other subpackage of
ppdw_evolve.
"""
