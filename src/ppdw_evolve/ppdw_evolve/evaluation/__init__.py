"""Evaluation backends: a population of genomes in, one result dict per genome out, identical
whatever the backend or worker count.

* ``base``: the ``Evaluator`` interface, ``EvaluationError`` and the helpers every backend uses.
* ``local``: the ``local`` backend, a process pool on this machine.
* ``dask_backend``: the ``dask`` backend, ``distributed`` tasks.
* ``backends``: ``make_evaluator`` (``local`` / ``dask`` by name) and the re-exported public names.
* ``ros``: the ``ros`` backend, ``sim`` nodes in the ROS graph driven through the caller's node.
* ``sim_processes``: the ``sim`` executables the ``ros`` backend starts and stops, and its view of
  each node; ``tasks``: its book of genomes in flight (queue, results, re-queueing).
* ``batch``: batches of genomes in flight (``Evaluator.submit`` / ``wait_first``).
* ``cluster``: Dask scheduler connection and the per-worker code/config fingerprint check.
* ``jobqueue``: cluster files and SLURM / PBS workers through dask-jobqueue.
* ``tls``: TLS certificate files for the ``dask`` backend, their checks, the plain-TCP warning.

May import: ``ppdw_sim`` (the evaluation function) and ROS message/client libraries; no other
subpackage of ppdw_evolve.
"""
