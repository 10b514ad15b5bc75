"""The report of a run (the paper's tables and figures) and the robustness check.

* ``paper``: the paper's own numbers, typed in once.
* ``data``: a run's rows, its best walkers and the paper's tables (pure: no plotting, no simulation).
* ``exp2``: Table 10 and Fig. 12 data of the single-actuator experiment.
* ``sim``: re-simulation for the report (joint-angle trajectories, pictures, URDF).
* ``figures``: the figures (matplotlib, Agg backend).
* ``markdown``: number formatting and the Markdown tables.
* ``robustness``: each seed's best walker re-evaluated under perturbed physics.
* ``selection_conditions``: the convergence checks beside the time-step scales a walker was selected at.
* ``trials``: the sim-versus-real section (measured runs of built walkers).
* ``build_plan``: a bottle walker's build plan (front and side views), drawn by ``export``.
* ``build``: ``report.md`` (+ HTML, PNGs, GIF, URDF) from all of the above.

May import: ``store`` and ``ppdw_sim``; never ``evolution``, ``evaluation``, ``mcap`` or ``nodes``.
"""
