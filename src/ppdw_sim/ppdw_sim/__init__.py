"""ppdw_sim: pseudo passive dynamic walkers in a physics engine, from genome to episode result.

The layers, in the order data flows (imports only go down this list):

- ``experiment/``: the config of an experiment (every number from configs/), the kit and servo
  blocks, perturbed conditions for robust fitness;
- ``description/``: genome -> walker description: gene tables, the joint controllers, bodies
  and families, the bottle kit, genome files, URDF;
- ``actuation/``: the compliant-joint and RC-servo models the engines call (pure math);
- ``episode/``: the engine-neutral episode: its plan (targets, latency, push), its trace, the
  termination rules and the result arithmetic;
- ``engines/``: the engine interface, its registry, and one folder per physics engine
  (``pybullet/``, ``mujoco/``); the only modules that import a physics library;
- top level: ``simulation`` (the one episode loop), ``evaluate`` (the entry point every backend
  calls), ``render`` (GIF/PNG), ``joint_response`` (the compliant-joint rig);
- ``nodes/``: the executables: the ``sim`` node and the ``evaluate`` / ``joint_response`` CLIs.
"""
