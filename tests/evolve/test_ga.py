"""The paper's elite GA (ppdw_evolve.evolution.ga): selection, duplication, crossover, mutation, ask/tell, resume."""

from __future__ import annotations

import json

import numpy as np
import pytest
from ppdw_evolve.evolution.ga import ElitistGA, population_digest, quantize, to_levels


def ga_with(rows, cx=0.0, mu=0.0, seed=0, generation=0) -> ElitistGA:
    """A GA whose current population is ``rows`` (list of loci lists)."""
    return ElitistGA.from_population(np.array(rows, dtype=float), generation, cx, mu, seed)


def step(ga: ElitistGA, fitness) -> np.ndarray:
    ga.ask()
    ga.tell(fitness)
    return ga.population


def distinct_population(n=200, n_loci=50) -> np.ndarray:
    """Genome i locus j = level (7 i + j) mod 201 - 100: within a locus all genomes differ."""
    i, j = np.meshgrid(np.arange(n), np.arange(n_loci), indexing="ij")
    return (((7 * i + j) % 201) - 100) / 100.0


# ----------------------------------------------------------------------- selection / duplication
def test_top_half_kept_best_first_and_duplicated():
    ga = ga_with([[0.0] * 3, [0.1] * 3, [0.2] * 3, [0.3] * 3])
    nxt = step(ga, [1.0, 4.0, 2.0, 3.0])
    assert nxt[:, 0].tolist() == [0.1, 0.3, 0.1, 0.3]
    assert ga.parents.tolist() == [1, 3, 1, 3]
    assert ga.copied.tolist() == [False, False, True, True]
    assert ga.generation == 1


def test_ties_keep_population_order_and_negative_fitness():
    ga = ga_with([[0.0], [0.1], [0.2], [0.3]])
    assert step(ga, [-1.0, -1.0, -1.0, -1.0])[:, 0].tolist() == [0.0, 0.1, 0.0, 0.1]
    ga = ga_with([[0.0], [0.1], [0.2], [0.3]])
    assert step(ga, [-1.0, -0.5, -1.0, -0.5])[:, 0].tolist() == [0.1, 0.3, 0.1, 0.3]


def test_odd_population_keeps_ceil_half_and_copies_the_best_floor_half():
    ga = ga_with([[0.0], [0.1], [0.2], [0.3], [0.4]])
    nxt = step(ga, [0.0, 1.0, 2.0, 3.0, 4.0])
    assert nxt[:, 0].tolist() == [0.4, 0.3, 0.2, 0.4, 0.3]
    assert ga.parents.tolist() == [4, 3, 2, 4, 3]


def test_full_crossover_swaps_the_two_copies_and_leaves_the_kept_alone():
    ga = ga_with([[0.0, 0.01], [0.1, 0.11], [0.2, 0.21], [0.3, 0.31]], cx=1.0)
    nxt = step(ga, [4.0, 3.0, 2.0, 1.0])
    assert nxt.tolist() == [[0.0, 0.01], [0.1, 0.11], [0.1, 0.11], [0.0, 0.01]]


def test_unpaired_copy_of_odd_copy_count_takes_loci_of_a_kept_genome():
    rows = [[i / 10, i / 10 + 0.01, i / 10 + 0.02] for i in range(6)]
    ga = ga_with(rows, cx=1.0, seed=3)
    nxt = step(ga, [6.0, 5.0, 4.0, 3.0, 2.0, 1.0])
    kept = quantize(np.array(rows[:3]))
    assert np.array_equal(nxt[:3], kept)
    for copy in nxt[3:]:
        assert any(np.array_equal(copy, k) for k in kept), copy
    # The pair is swapped whole; exactly one copy (the unpaired one) may equal its own parent.
    assert sum(np.array_equal(nxt[3 + j], kept[j]) for j in range(3)) <= 1


def test_full_mutation_redraws_copies_on_the_grid_only():
    pop = distinct_population(8, 100)
    ga = ga_with(pop, mu=1.0, seed=5)
    nxt = step(ga, -np.arange(8.0))
    assert np.array_equal(nxt[:4], pop[:4])
    changed = nxt[4:] != pop[:4]
    assert changed.mean() > 0.95
    assert np.array_equal(quantize(nxt), nxt)


def test_no_rates_copies_are_exact_duplicates_of_kept_parents():
    pop = distinct_population(10, 7)
    ga = ga_with(pop)
    fit = np.array([3.0, 9.0, 1.0, 7.0, 5.0, 0.0, 8.0, 2.0, 6.0, 4.0])
    nxt = step(ga, fit)
    order = np.argsort(-fit, kind="stable")
    assert np.array_equal(nxt[:5], pop[order[:5]])
    assert np.array_equal(nxt[5:], pop[order[:5]])
    assert set(ga.parents[5:]) == set(order[:5])


# ----------------------------------------------------------------------- crossover and mutation rates
def test_crossover_rate_per_locus_and_pairs_swap_symmetrically():
    pop = distinct_population()
    fractions = []
    for seed in range(10):
        ga = ga_with(pop, cx=0.1, seed=seed)
        nxt = step(ga, -np.arange(200.0))
        kept, copies = nxt[:100], nxt[100:]
        assert np.array_equal(kept, pop[:100])
        # Crossover permutes values within each locus among the copies.
        assert np.array_equal(np.sort(copies, axis=0), np.sort(pop[:100], axis=0))
        for a in range(100):
            foreign = np.flatnonzero(copies[a] != pop[a])
            donors = {int(np.flatnonzero(pop[:100, j] == copies[a, j])[0]) for j in foreign}
            assert len(donors) <= 1, f"copy {a} took loci from {donors}"
            for b in donors:
                assert np.array_equal(copies[b, foreign], pop[a, foreign])
        fractions.append((copies != pop[:100]).mean())
    assert abs(np.mean(fractions) - 0.1) < 0.01, fractions


def test_mutation_rate_per_locus():
    pop = distinct_population()
    changed = []
    for seed in range(10):
        ga = ga_with(pop, mu=0.07, seed=seed)
        nxt = step(ga, -np.arange(200.0))
        assert np.array_equal(nxt[:100], pop[:100])
        changed.append((nxt[100:] != pop[:100]).mean())
    assert abs(np.mean(changed) - 0.07 * 200 / 201) < 0.01, changed


def test_loci_stay_on_grid_and_in_bounds_over_generations():
    ga = ElitistGA(40, 30, 0.5, 0.5, seed=11)
    rng = np.random.default_rng(0)
    for _ in range(20):
        x = ga.ask()
        assert x.shape == (30, 40)
        assert np.all(np.abs(x) <= 1.0)
        assert np.array_equal(np.rint(x * 100) / 100, x)
        ga.tell(rng.normal(size=30))


def test_initial_population_is_uniform_on_the_201_levels():
    x = ElitistGA(50, 200, 0.05, 0.05, seed=0).ask()
    levels = to_levels(x)
    assert np.array_equal(np.unique(levels), np.arange(-100, 101))
    assert abs(x.mean()) < 0.03
    assert abs(x.std() - np.sqrt((201**2 - 1) / 12) / 100) < 0.02


def test_quantize_rounds_and_clips():
    assert quantize([0.004, 0.006, 1.2, -3.0, 0.333, -0.999]).tolist() == [0.0, 0.01, 1.0, -1.0, 0.33, -1.0]


# ----------------------------------------------------------------------- seeds and resume
def run(ga: ElitistGA, gens: int) -> list[np.ndarray]:
    pops = []
    for _ in range(gens):
        x = ga.ask()
        pops.append(x)
        ga.tell(-np.sum((x - 0.3) ** 2, axis=1))
    return pops


def test_same_seed_same_run_other_seed_other_run():
    a = run(ElitistGA(10, 12, 0.1, 0.1, seed=4), 5)
    b = run(ElitistGA(10, 12, 0.1, 0.1, seed=4), 5)
    c = run(ElitistGA(10, 12, 0.1, 0.1, seed=5), 5)
    assert all(np.array_equal(p, q) for p, q in zip(a, b, strict=True))
    assert not np.array_equal(a[0], c[0])
    # Seeds also differ in breeding, not only in the initial population.
    d, e = ga_with(a[2], 0.5, 0.5, seed=4, generation=2), ga_with(a[2], 0.5, 0.5, seed=5, generation=2)
    fit = -np.sum((a[2] - 0.3) ** 2, axis=1)
    assert not np.array_equal(step(d, fit), step(e, fit))
    # ... and each generation breeds from its own random stream.
    later = ga_with(a[2], 0.5, 0.5, seed=4, generation=3)
    assert not np.array_equal(step(later, fit), d.population)


def test_rebuilt_from_stored_population_continues_bit_identically():
    ref = run(ElitistGA(10, 12, 0.1, 0.1, seed=7), 8)
    ga = ElitistGA.from_population(ref[3], 3, 0.1, 0.1, seed=7)
    resumed = run(ga, 5)
    for p, q in zip(ref[3:], resumed, strict=True):
        assert np.array_equal(p, q)
        assert population_digest(p) == population_digest(q)


def test_state_round_trip_through_json_mid_generation():
    ga = ElitistGA(10, 12, 0.1, 0.1, seed=2)
    run(ga, 2)
    x = ga.ask()
    clone = ElitistGA.from_state(json.loads(json.dumps(ga.state())))
    with pytest.raises(ValueError, match="twice"):
        clone.ask()
    fit = -np.sum((x - 0.3) ** 2, axis=1)
    ga.tell(fit)
    clone.tell(fit)
    assert np.array_equal(ga.population, clone.population)
    assert np.array_equal(ga.parents, clone.parents) and clone.generation == ga.generation == 3


# ----------------------------------------------------------------------- misuse
def test_ask_twice_and_tell_without_ask_raise_with_numbers():
    ga = ElitistGA(5, 4, 0.1, 0.1, seed=0)
    with pytest.raises(ValueError, match=r"tell\(\) without ask\(\) in generation 0"):
        ga.tell([1.0] * 4)
    ga.ask()
    with pytest.raises(ValueError, match=r"twice in generation 0.*4 fitnesses"):
        ga.ask()
    ga.tell([1.0] * 4)
    with pytest.raises(ValueError, match="generation 1"):
        ga.tell([1.0] * 4)


def test_wrong_length_or_non_finite_fitness_raise_with_numbers():
    ga = ElitistGA(5, 4, 0.1, 0.1, seed=0)
    ga.ask()
    with pytest.raises(ValueError, match="got 3 fitnesses for a population of 4 in generation 0"):
        ga.tell([1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match=r"got \(2, 2\) fitnesses for a population of 4"):
        ga.tell([[1.0, 2.0], [3.0, 4.0]])
    with pytest.raises(ValueError, match=r"2 non-finite.*indices \[1, 3\] values \[nan, inf\]"):
        ga.tell([1.0, float("nan"), 3.0, float("inf")])
    ga.tell([1.0, 2.0, 3.0, 4.0])  # the failed tells changed nothing
    assert ga.generation == 1


@pytest.mark.parametrize(
    ("args", "message"),
    [
        ((0, 4, 0.1, 0.1, 0), "n_loci"),
        ((5, 1, 0.1, 0.1, 0), "population must be an integer >= 2, got 1"),
        ((5, 4, 1.5, 0.1, 0), "crossover_rate must be in"),
        ((5, 4, 0.1, -0.1, 0), "mutation_rate must be in"),
        ((5, 4, 0.1, 0.1, -1), "seed must be a non-negative integer, got -1"),
    ],
)
def test_bad_parameters_are_refused(args, message):
    with pytest.raises(ValueError, match=message):
        ElitistGA(*args)


def test_off_grid_population_is_refused():
    with pytest.raises(ValueError, match=r"1 loci are off the 0.01 grid.*genome 1 locus 0 = 0.123"):
        ga_with([[0.1], [0.123]])
    with pytest.raises(ValueError, match="off the 0.01 grid"):
        ga_with([[0.1], [1.5]])
