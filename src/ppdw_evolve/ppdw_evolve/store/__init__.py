"""The results store: what survives a crash and what later steps read.

* ``results``: ``ResultsStore``, one SQLite database (WAL) per evolution run, committed per generation.
* ``export``: the best genome of each seed as a genome JSON file (the format ``sim``, ``evaluate``
  and the gait player read).
* ``export_folder``: an export folder belongs to one run (``ppdw_export.json``); each seed's files
  are replaced as one set.
* ``servo_params``: a best walker's bridge params file (``export --servo``), from its servo model.

May import: ``ppdw_sim``, nothing else of ppdw_evolve (``export``, ``export_folder``,
``servo_params`` use ``results``).
"""
