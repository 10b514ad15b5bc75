"""The paper's own figure and tables for one run: Fig. 4 (fitness per generation), Tables 6-8 (the
best walkers by efficiency, their compliant joints and those joints' classes) and Table 10 with Fig. 12
(single-actuator walkers by actuated joint). Each function returns Markdown lines; figures go to ``out``.
"""

from __future__ import annotations

from pathlib import Path

from ppdw_evolve.report import data, exp2, ordering, tables
from ppdw_evolve.report import figures as figs
from ppdw_evolve.report import markdown as md


def fig4_section(run: data.RunData, out: Path) -> list[str]:
    ref = data.paper_scale(run.body)
    ga = run.config.ga
    title = f"{run.info['config_name']}: {len(run.seeds)} seeds, {ga.generations} generations, {ga.population} population"
    if ref:
        title += f" (paper: {ref.seeds} seeds, {ref.generations} generations, {ref.population} population)"
    if ref:
        title = title.replace(" (paper:", "\n(paper:")
    cap = data.EXPLOIT_SPEED_M_S * run.config.duration_s
    figs.fig4_fitness(run.generations, out / "fig4_fitness.png", title, cap_m=cap)
    never = [s for s, rows in run.generations.items() if rows and rows[-1]["best_fitness"] <= -1.0]
    return ["## Fig. 4: best fitness per generation", "", md.image("fig4_fitness.png", "Fig. 4"), "",
            f"One line per seed. Seeds whose best is still -1 (no genome completed the episode): {never or 'none'}.",
            ""]  # fmt: skip


def tables678_section(run: data.RunData, top: int) -> list[str]:
    rows = tables.table6_rows(run.walkers, top)
    counted = tables.table_walkers(run.walkers, top)
    sets = data.joint_sets(run.walkers[0].spec) if run.walkers else []
    details = tables.table8_details(counted)
    return [
        "## Table 6: the best walkers, by energy efficiency", "",
        f"The best walker of each seed, completed episodes first, ordered by equation 3's efficiency (lower is "
        f"better), at most {top} rows. 'exploit': completed faster than {data.EXPLOIT_SPEED_M_S:g} m/s, which these "
        "bodies cannot walk (a simulator exploit, cf. the robustness table); ranked after the plausible walkers "
        "and not counted in Tables 7, 8 and 10. "
        f"Distance is the COG's forward displacement over {run.config.duration_s:g} s. "
        "Efficiency = equation 2's energy per walking cycle / distance per cycle (J/m); cost of transport = "
        "sum |tau dq| dt / (m g distance). Actuated DOFs count the paper's four types (upper and lower hip = hip).",
        "", md.table6_ours(rows), "", "The paper's Table 6 (best 9 of 30 seeds, walking > 7 m in 10 s; its "
        "efficiency was 'calculated with average torque 25 Nm'):", "", md.table6_paper(), "",
        *ordering.embodiment_lines(tables.table6_rows(run.walkers, len(run.walkers))),
        "## Table 7: compliant joints among those walkers", "",
        f"Counted once per contralateral set, over the {len(counted)} Table 6 walkers that completed their episode "
        "(exploits excluded) "
        "(the paper: its 9 walkers; it has no torso column).", "",
        md.table7(tables.table7_counts(counted, sets), len(counted), run.body in data.BIPED_BODIES), "",
        "## Table 8: compliant joints classified by elasticity Ce and viscosity Cv", "",
        "Our reading of the paper's Table 8: fixed if Ce > 100 or Cv >= 10, else free if Ce < 10, else "
        "suspension (10 <= Ce <= 100; the paper prints 10 < Ce, Ce = 10 exactly is what a locus of 0.00 decodes "
        "to). The paper prints no count for free joints: 3 = 14 compliant joints (Table 7) - 5 - 6. Our "
        "coefficients are N m/rad and N m s/rad (the paper writes N/m, Ns/m) over the same 1e-2..1e4 range. "
        "The paper's biped has no torso joint in Tables 7-8, so its count compares with the column without "
        f"the torso. {random_classes_text(run.body)}", "",
        md.table8(tables.table8_counts(details), tables.table8_counts(details, without=("torso",))), "",
        md.table8_details(details), "",
    ]  # fmt: skip


def random_classes_text(body: str) -> str:
    """The classes of a random compliant joint (uniform loci), from the decoder: the baseline of Table 8."""
    try:
        shares = tables.random_class_shares(body)
    except ValueError:
        return ""
    parts = ", ".join(f"{100 * shares[c]:.1f} % {c}" for c in data.CLASSES)
    return (f"Baseline: a compliant joint set with uniform random loci (a generation-0 genome's) is {parts} "
            "(exact over the 201 x 201 elasticity/viscosity locus pairs, decoded by this family's genes).")  # fmt: skip


def table10_section(run: data.RunData, out: Path) -> list[str]:
    head = ["## Table 10 and Fig. 12: single-actuator walkers by actuated joint", ""]
    if run.body != data.SINGLE_ACTUATOR_BODY:
        return head + [f"Not applicable: this is a `{run.body}` run; Table 10 and Fig. 12 need the single-actuator "
                       "experiment (`configs/exp2_single_actuator.yaml`, `configs/replicate_exp2.yaml`).", ""]  # fmt: skip
    t10 = exp2.table10(run.walkers)
    figs.fig12_scatter(exp2.fig12_points(run.walkers), out / "fig12_energy_distance.png")
    return head + [
        f"Each of the {len(run.walkers)} seeds' best walker is counted under its actuated joint (Table 9's "
        "selection). Max distance, energy and efficiency are those of the type's best walker; energy is "
        "equation 2 summed over its episode (energy per cycle x episode time / cycle; the paper's '6 seconds'), "
        "efficiency = that energy / distance (= equation 3, in kJ/m). Exploits (faster than "
        f"{data.EXPLOIT_SPEED_M_S:g} m/s) are counted under their type but never taken as its best, and left out "
        "of Fig. 12.", "",
        md.table10(t10, run.config.duration_s), "", *ordering.type_ordering_lines(t10), md.image("fig12_energy_distance.png", "Fig. 12"), "",
        "One marker per seed's best walker (hollow: it fell or got stuck; its energy is up to then); grey stars: "
        "the paper's Table 10 best walkers. The paper places hip walkers around the centre, knee walkers around "
        "zero, ankle walkers at the left bottom and torso walkers at the bottom.", "",
    ]  # fmt: skip
