"""Shared test data for the ppdw_sim tests: result keys, a walking genome, loci built by gene name."""

from __future__ import annotations

from ppdw_sim import genome as G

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

# A ppdw_quadruped genome that walks forward for the whole 10 s episode (found by a random search).
PPDW_QUAD_WALKER = [0.68, -0.48, -0.79, -0.41, -0.17, 0.63, -0.1, -0.82, -0.33, 0.2]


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
