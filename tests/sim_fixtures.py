"""Shared test data for the ppdw_sim tests: result keys, a walking genome, loci built by gene name."""

from __future__ import annotations

from ppdw_sim.description import genome as G

# Every result key of `evaluate --json` / the sim node's ~/result (issue 2's list), written out here
# as the spec rather than derived from the code under test.
RESULT_KEYS = {
    "fitness",
    "distance_m",
    "energy_paper_j",
    "efficiency_paper_j_per_m",
    "energy_paper_25nm_j",
    "efficiency_paper_25nm_j_per_m",
    "mechanical_energy_j",
    "cost_of_transport",
    "walking_cycle_s",
    "angular_velocity_rad_s",
    "actuated_joints",
    "terminated",
    "sim_time_s",
}

# A ppdw_quadruped and a ppdw_biped genome that walk forward for the whole 10 s episode under their
# configs (found by a random search; re-found when the model or the termination rules change).
PPDW_QUAD_WALKER = [0.68, -0.48, -0.79, -0.41, -0.17, 0.63, -0.1, -0.82, -0.33, 0.2]
PPDW_BIPED_WALKER = [0.25, -0.28, -0.75, 0.43, -0.45, 0.51, -0.36, 0.69, -0.03, -0.64]

# A biped_active genome (exp1b_active_only) whose episode lasts 4.6 s before it crawls: long
# enough for any nondeterminism to show.
ACTIVE_GENOME = [
    float(x)
    for x in (
        "-0.56 -0.97 -0.08 0.1 -0.7 0.14 -0.44 -0.69 0.48 -0.09 -0.25 0.89 -0.32 0.71 -0.54 0.25 0.06 -0.67 "
        "1.0 0.94 -0.67 -0.29 0.69 -0.81 0.55 -0.41 0.2 0.0 0.09 -0.43 0.04 0.05 -0.8 0.46 0.14"
    ).split()
]


def named_loci(body, exact=None, suffix=None, default=0.0):
    """Loci of `body` by gene name: `exact` {name: locus}, `suffix` {".suffix": locus}, else `default`."""
    names = [g.name for g in G.gene_table(body)]
    exact = dict(exact or {})
    assert not set(exact) - set(names), sorted(set(exact) - set(names))
    out = []
    for name in names:
        value = default
        for suf, v in (suffix or {}).items():
            if name.endswith("." + suf):
                value = v
        out.append(exact.get(name, value))
    return out


# The config (configs/<name>.yaml) that evolves each body family.
BODY_CONFIGS = {
    "biped": "exp1_biped",
    "biped_single_actuator": "exp2_single_actuator",
    "biped_active": "exp1b_active_only",
    "quadruped": "quadruped",
    "ppdw_biped": "ppdw_biped",
    "ppdw_quadruped": "ppdw_quadruped",
}
