"""ppdw_sim genome decoding (paper section 2.3, Tables 1-5 and 9) and the symmetric bodies it builds.

Pure library tests: no pybullet world, no ROS.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from ppdw_sim.description import genome as G
from ppdw_sim.description.control import Compliance, Oscillator
from ppdw_sim.description.families import decode as decode_family
from ppdw_sim.description.families import decode_for
from ppdw_sim.experiment.config import BOTTLE_BODIES, load_config
from sim_fixtures import named_loci

pytestmark = pytest.mark.timeout(120)

BODIES = tuple(G.GENE_TABLES)
SCALED = tuple(b for b in BODIES if b not in BOTTLE_BODIES)  # link masses scaled to total_mass_kg
BOTTLE_CONFIGS = {
    b: load_config(Path(__file__).resolve().parents[2] / "configs" / f"{b}.yaml") for b in BOTTLE_BODIES
}
EVOLVED = ("biped", "biped_single_actuator", "biped_active", "quadruped")  # GA-designed families
PI = math.pi


def decode(body: str, loci, total_mass_kg: float = 20.0):
    """families.decode; the bottle bodies are built of their config's kit (test_bottle_kit.py)."""
    if body in BOTTLE_CONFIGS:
        return decode_for(BOTTLE_CONFIGS[body], loci)
    return decode_family(body, loci, total_mass_kg)


def rand(body: str, seed: int) -> list[float]:
    return G.random_loci(body, np.random.default_rng(seed)).tolist()


# ---------------------------------------------------------------------------------------------
# Validation edges
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("body", BODIES)
def test_wrong_length_is_refused_with_the_expected_length(body):
    n = G.genome_length(body)
    for m in (0, 1, n - 1, n + 1, 2 * n):
        with pytest.raises(ValueError, match=rf"needs {n} loci, got {m}\b"):
            decode(body, [0.0] * m)


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), float("-inf")])
def test_non_finite_locus_is_refused_naming_its_index(bad):
    loci = [0.0] * G.genome_length("biped")
    loci[7] = bad
    with pytest.raises(ValueError, match=r"locus 7 is not finite"):
        G.validate_loci("biped", loci)
    with pytest.raises(ValueError, match=r"locus 7 is not finite"):
        decode("biped", loci)


@pytest.mark.parametrize("bad", [1.01, -1.01, 2.0, -100.0, 1.5])
def test_out_of_range_locus_is_refused_naming_its_index(bad):
    loci = [0.0] * G.genome_length("quadruped")
    loci[3] = bad
    with pytest.raises(ValueError, match=r"locus 3 = .* is outside \[-1, 1\]"):
        decode("quadruped", loci)


@pytest.mark.parametrize("bad", [0.005, 0.123, -0.999, 0.5 + 1e-4, 1e-3])
def test_off_grid_locus_is_refused_naming_its_index(bad):
    loci = [0.0] * G.genome_length("ppdw_biped")
    loci[9] = bad
    with pytest.raises(ValueError, match=r"locus 9 = .* is not on the 0.01 grid"):
        decode("ppdw_biped", loci)


@pytest.mark.parametrize("bad", [["a"] * 10, [None] * 10, "0123456789", 5, [[0.0] * 10]])
def test_non_numeric_loci_raise_value_error(bad):
    with pytest.raises(ValueError):
        decode("ppdw_biped", bad)


def test_unknown_body_family_raises_value_error():
    with pytest.raises(ValueError, match="unknown body family 'hexapod'"):
        G.gene_table("hexapod")


@pytest.mark.parametrize("body", BODIES)
def test_every_grid_value_is_accepted_in_every_position(body):
    """All 201 grid values (as the floats k/100, also as ints at the ends) decode without error."""
    n = G.genome_length(body)
    grid = np.arange(-100, 101) / 100.0
    for shift in range(0, 201, 17):
        loci = [float(grid[(i + shift) % 201]) for i in range(n)]
        decode(body, loci)
        assert G.validate_loci(body, loci).tolist() == loci
    decode(body, [1] * n)
    decode(body, [-1] * n)
    for seed in range(5):
        loci = rand(body, seed)
        assert len(loci) == n and all(-1.0 <= x <= 1.0 for x in loci)
        decode(body, loci)


# ---------------------------------------------------------------------------------------------
# Conversion equations
# ---------------------------------------------------------------------------------------------


def test_linear_conversion_at_minus_one_zero_plus_one():
    for body in BODIES:
        for gene in G.gene_table(body):
            if gene.kind != "linear":
                continue
            assert gene.decode(-1.0) == pytest.approx(gene.lo, abs=1e-12), gene
            assert gene.decode(0.0) == pytest.approx((gene.lo + gene.hi) / 2, abs=1e-12), gene
            assert gene.decode(1.0) == pytest.approx(gene.hi, abs=1e-12), gene
            assert gene.decode(0.5) == pytest.approx(gene.lo + 0.75 * (gene.hi - gene.lo), abs=1e-12)


def test_log_conversion_elasticity_viscosity_1e_minus2_to_1e4_with_10_at_zero():
    logs = [g for body in SCALED for g in G.gene_table(body) if g.kind == "log"]
    assert logs, "no logarithmic genes at all"
    assert {g.name.split(".")[-1] for g in logs} == {"elasticity", "viscosity"}
    for gene in logs:
        assert gene.decode(-1.0) == pytest.approx(1e-2, rel=1e-12)
        assert gene.decode(0.0) == pytest.approx(10.0, rel=1e-12)
        assert gene.decode(1.0) == pytest.approx(1e4, rel=1e-12)
        for g in np.arange(-100, 101) / 100.0:
            assert gene.decode(float(g)) == pytest.approx(10.0 ** (1.0 + 3.0 * g), rel=1e-12)


def test_bottle_kit_springs_and_dampers_are_log_over_their_own_ranges():
    """A rubber-band hip, 0.1-10 N m/rad, damping 1e-4-0.1 N m s/rad: 10 ** (a + u (b - a))."""
    for body in BOTTLE_BODIES:
        genes = {g.name: g for g in G.gene_table(body)}
        for name, (lo, hi) in (("hip.elasticity", (0.1, 10.0)), ("hip.viscosity", (1e-4, 0.1))):
            gene = genes[name]
            assert gene.kind == "log"
            for g in (-1.0, -0.5, 0.0, 0.37, 1.0):
                u = (g + 1) / 2
                assert gene.decode(g) == pytest.approx(
                    10 ** (math.log10(lo) + u * math.log10(hi / lo)), rel=1e-12
                )


def test_switch_conversion_oscillator_for_nonnegative_locus():
    switches = [g for body in BODIES for g in G.gene_table(body) if g.kind == "switch"]
    assert switches
    for gene in switches:
        assert gene.decode(-1.0) is False
        assert gene.decode(-0.01) is False
        assert gene.decode(0.0) is True
        assert gene.decode(1.0) is True


def test_choice_conversion_table9_quarters_including_plus_one():
    (gene,) = [g for g in G.gene_table("biped_single_actuator") if g.kind == "choice"]
    assert gene.name == "actuated_set"
    for g in np.arange(-100, 101) / 100.0:
        expected = 0 if g < -0.5 else 1 if g < 0.0 else 2 if g < 0.5 else 3
        assert gene.decode(float(g)) == expected, g
    assert gene.decode(-1.0) == 0
    assert gene.decode(1.0) == 3
    assert G.SINGLE_ACTUATOR_CHOICES == ("torso", "hip", "knee", "ankle")


def _ranges(body: str) -> dict[str, tuple[str, float, float]]:
    return {g.name: (g.kind, g.lo, g.hi) for g in G.gene_table(body)}


def test_biped_gene_ranges_are_tables_4_and_5():
    r = _ranges("biped")
    for link in ("upper_torso", "lower_torso", "thigh", "shin"):
        assert r[f"{link}.height"] == ("linear", 0.1, 0.5)
        assert r[f"{link}.pitch"] == pytest.approx(("linear", -PI / 3, PI / 3))
    assert r["foot.length"] == ("linear", 0.1, 0.5)
    assert r["foot.width"] == ("linear", 0.1, 0.5)
    assert r["foot.pitch"] == pytest.approx(("linear", -PI / 3, PI / 3))
    assert r["foot.y_offset"] == ("linear", 0.0, 0.2)
    for m in ("torso", "hip", "thigh", "shin", "foot"):
        assert r[f"mass.{m}"] == ("linear", 0.1, 0.9)  # 10-90 % weights (Table 2)
    for s in ("torso", "upper_hip", "lower_hip", "knee", "ankle"):
        assert r[f"{s}.actuated"][0] == "switch"
        assert r[f"{s}.elasticity"] == ("log", 1e-2, 1e4)
        assert r[f"{s}.viscosity"] == ("log", 1e-2, 1e4)
        assert r[f"{s}.amplitude"] == pytest.approx(("linear", 0.0, PI / 2))
        for c in "xyz":
            if s == "torso":  # Table 4: the torso axis is fixed (1, 0, 0)
                assert f"torso.axis_{c}" not in r
            else:
                assert r[f"{s}.axis_{c}"] == ("linear", -1.0, 1.0)
    assert r["cycle"] == ("linear", 0.5, 1.5)
    assert sum(1 for name in r if name.endswith("cycle")) == 1, "one shared cycle"


def test_genome_length_of_the_paper_biped_is_within_table1_50_to_100():
    """Table 1: the GA's genomes have 50 to 100 loci (the free biped of section 3.1 has exactly 50)."""
    assert G.genome_length("biped") == 50


@pytest.mark.parametrize(
    ("body", "n"), [("biped_single_actuator", 46), ("biped_active", 35), ("quadruped", 48)]
)
def test_variant_genomes_drop_only_the_loci_their_scheme_fixes(body, n):
    """Single-actuator: 5 type switches become 1 Table 9 selector; active: no switch or compliance
    loci; quadruped: its own 15 body loci. No locus is unused (an unused locus would only drift)."""
    assert G.genome_length(body) == n


@pytest.mark.parametrize("body", ["ppdw_biped", "ppdw_quadruped"])
def test_ppdw_families_have_their_few_free_parameters(body):
    names = [g.name for g in G.gene_table(body)]
    assert 5 <= len(names) <= 20
    for needed in ("hip.elasticity", "hip.viscosity", "torso.amplitude", "cycle"):
        assert needed in names


# ---------------------------------------------------------------------------------------------
# Bodies built from decoded genomes
# ---------------------------------------------------------------------------------------------


def _mirrored(name: str) -> str | None:
    for a, b in (("_l", "_r"), ("_r", "_l")):
        if name.endswith(a):
            return name[: -len(a)] + b
    if "_l_" in name:
        return name.replace("_l_", "_r_")
    if "_r_" in name:
        return name.replace("_r_", "_l_")
    return None


@pytest.mark.parametrize("body", BODIES)
@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_contralateral_symmetry(body, seed):
    """Right side mirrors the left (y -> -y, axes (-x, y, -z)); right oscillators in anti-phase."""
    spec = decode(body, rand(body, seed))
    links = {lk.name: lk for lk in spec.links}
    sided = [n for n in links if _mirrored(n)]
    assert sided, "no left/right links at all"
    for name, lk in links.items():
        other = _mirrored(name)
        if other is None:
            assert lk.center_m[1] == pytest.approx(0.0, abs=1e-12), f"central link {name} off the xz plane"
            continue
        assert other in links, f"{name} has no mirror {other}"
        mk = links[other]
        assert (mk.shape, mk.size_m, mk.mass_kg, mk.pitch_rad) == (
            lk.shape,
            lk.size_m,
            lk.mass_kg,
            lk.pitch_rad,
        )
        x, y, z = lk.center_m
        assert mk.center_m == pytest.approx((x, -y, z), abs=1e-12)
    joints = {j.name: j for j in spec.joints}
    n_sided = 0
    for name, j in joints.items():
        other = _mirrored(name)
        if other is None:
            assert j.point_m[1] == pytest.approx(0.0, abs=1e-12), f"central joint {name} off the xz plane"
            continue
        n_sided += 1
        mj = joints[other]
        assert mj.joint_set == j.joint_set
        assert mj.point_m == pytest.approx((j.point_m[0], -j.point_m[1], j.point_m[2]), abs=1e-12)
        assert mj.axis == pytest.approx((-j.axis[0], j.axis[1], -j.axis[2]), abs=1e-12)
        a, b = j.controller, mj.controller
        assert type(a) is type(b)
        if isinstance(a, Oscillator):
            assert (a.amplitude_rad, a.cycle_s) == (b.amplitude_rad, b.cycle_s)
            left, right = (a, b) if name.endswith("_l") or "_l_" in name else (b, a)
            assert left.phase_rad == 0.0
            assert right.phase_rad == pytest.approx(PI)
        elif isinstance(a, Compliance):
            assert (a.elasticity, a.viscosity) == (b.elasticity, b.viscosity)
    assert n_sided >= 2


@pytest.mark.parametrize("body", BODIES)
def test_one_shared_cycle_for_all_oscillators(body):
    loci = named_loci(body, suffix={"actuated": 1.0}, exact={"cycle": 0.4})
    spec = decode(body, loci)
    oscs = [j.controller for j in spec.movable_joints if isinstance(j.controller, Oscillator)]
    assert oscs
    cycle = next(g for g in G.gene_table(body) if g.name == "cycle")
    expected = cycle.lo + 0.7 * (cycle.hi - cycle.lo)  # locus 0.4 -> u = 0.7; 1.2 s for the paper's bodies
    for o in oscs:
        assert o.cycle_s == pytest.approx(expected)
    assert spec.gait.cycle_s == pytest.approx(expected)


@pytest.mark.parametrize("body", SCALED)
@pytest.mark.parametrize("total", [20.0, 7.5])
def test_link_masses_sum_to_total_mass(body, total):
    for seed in range(4):
        spec = decode(body, rand(body, seed), total_mass_kg=total)
        assert spec.total_mass_kg == pytest.approx(total, rel=1e-12)
        assert all(lk.mass_kg > 0 for lk in spec.links)


def test_biped_masses_follow_the_mass_weights_of_table5():
    loci = named_loci(
        "biped",
        exact={"mass.torso": -1.0, "mass.hip": 1.0, "mass.thigh": 0.0, "mass.shin": 0.5, "mass.foot": -0.5},
    )
    spec = decode("biped", loci)
    w = {"torso": 0.1, "hip": 0.9, "thigh": 0.5, "shin": 0.7, "foot": 0.3}
    unit = 20.0 / (w["torso"] + w["hip"] + 2 * (w["thigh"] + w["shin"] + w["foot"]))
    m = {lk.name: lk.mass_kg for lk in spec.links}
    assert m["hip"] == pytest.approx(w["hip"] * unit)
    assert m["upper_torso"] + m["lower_torso"] == pytest.approx(w["torso"] * unit)
    for side in "lr":
        assert m[f"thigh_{side}"] == pytest.approx(w["thigh"] * unit)
        assert m[f"shin_{side}"] == pytest.approx(w["shin"] * unit)
        assert m[f"foot_{side}"] == pytest.approx(w["foot"] * unit)


@pytest.mark.parametrize(
    ("g", "chosen", "sets", "n_joints"),
    [
        (-1.0, "torso", ["torso"], 1),
        (-0.51, "torso", ["torso"], 1),
        (-0.5, "hip", ["upper_hip", "lower_hip"], 3),
        (-0.01, "hip", ["upper_hip", "lower_hip"], 3),
        (0.0, "knee", ["knee"], 2),
        (0.49, "knee", ["knee"], 2),
        (0.5, "ankle", ["ankle"], 2),
        (1.0, "ankle", ["ankle"], 2),
    ],
)
def test_table9_single_actuator_selects_exactly_one_joint_type(g, chosen, sets, n_joints):
    for seed in range(3):
        loci = rand("biped_single_actuator", seed)
        loci[[x.name for x in G.gene_table("biped_single_actuator")].index("actuated_set")] = g
        spec = decode("biped_single_actuator", loci)
        assert spec.parameters["actuated_set"] == G.SINGLE_ACTUATOR_CHOICES.index(chosen)
        assert sorted(spec.actuated_sets) == sorted(sets)
        assert len(spec.actuated_joints) == n_joints
        for j in spec.movable_joints:
            if j.joint_set in sets:
                assert isinstance(j.controller, Oscillator), j.name
            else:
                assert isinstance(j.controller, Compliance), j.name


def test_biped_active_has_no_compliant_joint_and_biped_switches_are_per_set():
    spec = decode("biped_active", rand("biped_active", 0))
    assert not spec.compliant_joints
    assert sorted(spec.actuated_sets) == sorted(G.BIPED_SETS)
    assert len(spec.actuated_joints) == 8
    for actuated in G.BIPED_SETS:
        switches = {f"{s}.actuated": (1.0 if s == actuated else -1.0) for s in G.BIPED_SETS}
        spec = decode("biped", named_loci("biped", exact=switches))
        assert spec.actuated_sets == [actuated]
        assert len(spec.compliant_joints) == 8 - len(spec.actuated_joints)


def test_decoded_controllers_carry_the_decoded_values():
    loci = named_loci(
        "biped",
        suffix={"actuated": 1.0},
        exact={
            "knee.actuated": -1.0,
            "knee.elasticity": 1.0,
            "knee.viscosity": -1.0,
            "ankle.amplitude": 1.0,
            "torso.amplitude": -1.0,
            "cycle": -1.0,
        },
    )
    spec = decode("biped", loci)
    c = spec.controllers
    assert isinstance(c["knee_l"], Compliance) and isinstance(c["knee_r"], Compliance)
    assert c["knee_l"].elasticity == pytest.approx(1e4)
    assert c["knee_l"].viscosity == pytest.approx(1e-2)
    assert c["ankle_l"].amplitude_rad == pytest.approx(PI / 2)
    assert c["ankle_r"].amplitude_rad == pytest.approx(PI / 2)
    assert c["torso"].amplitude_rad == 0.0
    assert c["upper_hip"].amplitude_rad == pytest.approx(PI / 4)
    assert all(o.cycle_s == pytest.approx(0.5) for o in spec.gait.oscillators.values())
    assert spec.joints[[j.name for j in spec.joints].index("torso")].axis == (1.0, 0.0, 0.0)


def test_nested_loci_get_a_message_that_does_not_contradict_itself():
    n = G.genome_length("ppdw_biped")
    with pytest.raises(ValueError) as err:
        decode("ppdw_biped", [[0.0] * n])
    assert f"needs {n} loci, got {n}" not in str(err.value), str(err.value)
