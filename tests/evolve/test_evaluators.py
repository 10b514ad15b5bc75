"""Evaluators: local pool (1 and 2 workers) and Dask give bit-identical results, in input order."""

from __future__ import annotations

import numpy as np
import pytest
from ppdw_evolve.evaluation.backends import DaskEvaluator, EvaluationError, LocalEvaluator, make_evaluator
from ppdw_evolve.evolution.ga import ElitistGA
from ppdw_evolve.evolution.run import run_evolution
from ppdw_evolve.store.results import ResultsStore
from test_evaluators_fakes import (
    N_LOCI,
    FakeConfig,
    failing_eval,
    fake_eval,
    jittery_eval,
    no_fitness_eval,
    sleepy_eval,
    slow_failing_eval,
)

CONFIG = FakeConfig().with_ga(population=8, generations=4)
SEEDS = [0, 3]


@pytest.fixture(scope="module")
def dask_evaluator():
    with DaskEvaluator(CONFIG, jittery_eval, workers=2) as ev:
        ev.warm_up()
        yield ev


def genomes(n=16, seed=1) -> np.ndarray:
    return ElitistGA(N_LOCI, n, 0.1, 0.1, seed).ask()


def evolve(evaluator, path, concurrent_seeds=0) -> tuple[dict, dict]:
    with ResultsStore.create(path, CONFIG) as store:
        outcome = run_evolution(
            CONFIG, evaluator, store, SEEDS, n_loci=N_LOCI, concurrent_seeds=concurrent_seeds
        )
        return store.content(), outcome.best


@pytest.mark.parametrize("concurrent", [1, 0], ids=["one seed at a time", "all seeds"])
def test_local_1_and_2_workers_and_dask_give_identical_runs(tmp_path, dask_evaluator, concurrent):
    """Every backend, one seed at a time or all in flight, equals the sequential one-worker run."""
    with (
        LocalEvaluator(CONFIG, jittery_eval, workers=1) as one,
        LocalEvaluator(CONFIG, jittery_eval, workers=2) as two,
    ):
        ref_content, ref_best = evolve(one, tmp_path / "one.sqlite", concurrent_seeds=1)
        one_content, one_best = evolve(one, tmp_path / "one_c.sqlite", concurrent)
        two_content, two_best = evolve(two, tmp_path / "two.sqlite", concurrent)
    dask_content, dask_best = evolve(dask_evaluator, tmp_path / "dask.sqlite", concurrent)
    assert len(ref_content["individual"]) == len(SEEDS) * 4 * 8
    assert one_content == ref_content
    assert two_content == ref_content
    assert dask_content == ref_content
    assert two_best == ref_best == dask_best == one_best
    assert ref_best[0]["loci"] != ref_best[3]["loci"]


def overlapping_batches(ev) -> None:
    """A slow batch submitted first, a fast one second: with two workers the fast one is done first
    (the batches run at once), and the slow one's results still come back whole and in order."""
    slow, fast = genomes(2, seed=5)[:1], genomes(2, seed=6)[:1]
    slow[:, 0], fast[:, 0] = 1.0, -0.4  # sleepy_eval: the slow genome sleeps 1 s
    a, b = ev.submit(slow), ev.submit(fast)
    assert not a.done and not b.done
    assert ev.wait_first([a, b]) is b and b.results == [fake_eval(CONFIG, r) for r in fast.tolist()]
    assert ev.wait_first([a]) is a and a.results == [fake_eval(CONFIG, r) for r in slow.tolist()]


def test_local_pool_runs_submitted_batches_at_once():
    with LocalEvaluator(CONFIG, sleepy_eval, workers=2) as ev:
        ev.warm_up()
        overlapping_batches(ev)


def test_dask_runs_submitted_batches_at_once(dask_evaluator):
    with DaskEvaluator(CONFIG, sleepy_eval, scheduler_address=dask_evaluator._client.scheduler.address) as ev:
        ev.warm_up()
        overlapping_batches(ev)


def test_a_failing_genome_in_one_of_several_batches_is_named(dask_evaluator):
    g, bad = failing_batch()
    with LocalEvaluator(CONFIG, failing_eval, workers=2) as ev:
        first, second = ev.submit(g[:2]), ev.submit(g)
        with pytest.raises(EvaluationError, match=f"genome {bad} failed.*simulated failure"):
            ev.wait_first([second])
        assert ev.wait_first([first]).results == [fake_eval(CONFIG, r) for r in g[:2].tolist()]


def test_results_are_in_input_order_for_every_backend(dask_evaluator):
    g = genomes()
    expected = [fake_eval(CONFIG, row) for row in g.tolist()]
    assert len({r["fitness"] for r in expected}) == len(g)
    with LocalEvaluator(CONFIG, jittery_eval, workers=2) as pool:
        assert pool.evaluate(g) == expected
        assert pool.evaluate(g[::-1]) == expected[::-1]
    assert dask_evaluator.evaluate(g) == expected
    assert make_evaluator("local", CONFIG, fake_eval, workers=1).evaluate(g) == expected


def test_pool_single_worker_can_run_out_of_process():
    g = genomes(4)
    with LocalEvaluator(CONFIG, fake_eval, workers=1, in_process_single=False) as ev:
        assert ev.evaluate(g) == [fake_eval(CONFIG, row) for row in g.tolist()]
        assert ev._pool is not None


def test_warm_up_starts_every_local_worker():
    with LocalEvaluator(CONFIG, fake_eval, workers=2) as ev:
        ev.warm_up()
        assert len(ev._pool._processes) == 2


def failing_batch() -> tuple[np.ndarray, int]:
    g = genomes(6)
    g[4, 0] = 0.5
    g[5, 0] = 0.5
    return g, 4


@pytest.mark.parametrize("workers", [1, 2])
def test_local_failure_names_the_genome(workers):
    g, bad = failing_batch()
    with LocalEvaluator(CONFIG, failing_eval, workers=workers) as ev:
        with pytest.raises(EvaluationError, match=f"genome {bad} failed.*simulated failure"):
            ev.evaluate(g)


def test_local_failure_names_the_first_failing_genome_not_the_first_to_fail():
    """Genome 4 fails after 0.5 s, genome 5 at once on the other worker: the error names genome 4."""
    g, bad = failing_batch()
    g[4, 1] = 0.5
    with LocalEvaluator(CONFIG, slow_failing_eval, workers=2) as ev:
        with pytest.raises(EvaluationError, match=f"genome {bad} failed.*simulated failure"):
            ev.evaluate(g)


def test_dask_on_a_given_scheduler_and_failure_names_the_genome(dask_evaluator):
    g, bad = failing_batch()
    g[5, 0] = 0.0  # one failing genome only: Dask reports whichever error arrives first
    address = dask_evaluator._client.scheduler.address
    with DaskEvaluator(CONFIG, failing_eval, scheduler_address=address) as ev:
        assert ev.workers == 2 and ev._cluster is None
        assert ev.evaluate(g[:4]) == [fake_eval(CONFIG, row) for row in g[:4].tolist()]
        with pytest.raises(EvaluationError, match=f"genome {bad} failed.*simulated failure"):
            ev.evaluate(g)
    assert dask_evaluator.evaluate(g[:1]) == [fake_eval(CONFIG, g[0].tolist())]


def test_result_without_fitness_is_an_error():
    with pytest.raises(EvaluationError, match="genome 0: result is not a dict with 'fitness'"):
        LocalEvaluator(CONFIG, no_fitness_eval).evaluate(genomes(2))


def test_bad_arguments_are_refused():
    with pytest.raises(ValueError, match="workers must be an integer >= 1, got 0"):
        LocalEvaluator(CONFIG, fake_eval, workers=0)
    with pytest.raises(ValueError, match="unknown evaluator backend 'ros2'"):
        make_evaluator("ros2", CONFIG, fake_eval)
    with pytest.raises(ValueError, match=r"genomes must be 2-D.*\(6,\)"):
        LocalEvaluator(CONFIG, fake_eval).evaluate(np.zeros(6))


def test_sim_nodes_another_evolve_started_are_not_ours():
    """Two runs on one machine: each uses only its own autostarted sims (and any external ones)."""
    from ppdw_evolve.evaluation.ros import started_by_another_evolve

    assert started_by_another_evolve("/ppdw_eval_123_0/sim", own_pid=456)
    assert not started_by_another_evolve("/ppdw_eval_456_1/sim", own_pid=456)
    assert not started_by_another_evolve("/w0/sim", own_pid=456)
    assert not started_by_another_evolve("/sim", own_pid=456)
    assert not started_by_another_evolve("/ppdw_eval_x_0/sim", own_pid=456)


def test_tasks_hold_a_few_genomes_each_and_cover_the_batch_once():
    from ppdw_evolve.evaluation.base import MAX_TASK_GENOMES, task_slices

    for n in (0, 1, 5, 16, 100, 1000):
        for workers in (1, 2, 8):
            slices = task_slices(n, workers)
            covered = [i for s in slices for i in range(s.start, s.stop)]
            assert covered == list(range(n))
            assert all(1 <= s.stop - s.start <= MAX_TASK_GENOMES for s in slices)
    assert len(task_slices(16, 2)) == 16  # small batches: one genome per task (load balance)
    assert len(task_slices(1000, 2)) == 125  # large ones: MAX_TASK_GENOMES per message


def large_failing_batch() -> tuple[np.ndarray, int]:
    g = genomes(120)
    g[:, 0] = np.where(g[:, 0] == 0.5, 0.4, g[:, 0])
    g[:, 1] = np.where(g[:, 1] == 0.5, 0.4, g[:, 1])
    g[45, 0] = 0.5  # in the middle of a task of several genomes
    g[46, 0] = 0.5
    g[46, 1] = 0.5
    return g, 45


def test_a_failure_inside_a_task_of_several_genomes_names_that_genome(dask_evaluator):
    g, bad = large_failing_batch()
    with LocalEvaluator(CONFIG, failing_eval, workers=2) as ev:
        assert ev.evaluate(g[:40]) == [fake_eval(CONFIG, r) for r in g[:40].tolist()]
        with pytest.raises(EvaluationError, match=f"genome {bad} failed.*simulated failure"):
            ev.evaluate(g)
    with pytest.raises(EvaluationError, match=f"genome {bad} failed.*simulated failure"):
        LocalEvaluator(CONFIG, failing_eval, workers=1).evaluate(g)
    address = dask_evaluator._client.scheduler.address
    with DaskEvaluator(CONFIG, failing_eval, scheduler_address=address) as ev:
        with pytest.raises(EvaluationError, match=f"genome {bad} failed.*simulated failure"):
            ev.evaluate(g)


def test_large_batches_come_back_whole_and_in_order(dask_evaluator):
    g = genomes(200)
    expected = [fake_eval(CONFIG, row) for row in g.tolist()]
    with LocalEvaluator(CONFIG, jittery_eval, workers=2) as pool:
        assert pool.evaluate(g) == expected
    assert dask_evaluator.evaluate(g) == expected


class _LostThenFound:
    """A distributed future whose result is lost with its worker, then computed again."""

    def __init__(self, key: int, results: list[dict]) -> None:
        self.key, self.results, self.status = key, results, "finished"

    def add_done_callback(self, fn) -> None:
        self.status = "lost"  # the worker died holding the result: the callback sees "lost"
        fn(self)
        self.status = "finished"  # the scheduler ran the task again

    def done(self) -> bool:
        return self.status != "lost"


def test_a_result_lost_with_its_worker_is_waited_for_not_an_error():
    """A killed worker's finished tasks go "lost" and run again (distributed's own gather waits for
    them): the batch is not failed, its results come back whole."""
    from ppdw_evolve.evaluation.batch import Batch, FutureTracker
    from ppdw_evolve.evaluation.dask_backend import DaskEvaluator, task_failed

    genomes = np.zeros((3, N_LOCI))
    tasks = [[{"fitness": 1.0}], [{"fitness": 2.0}, {"fitness": 3.0}]]
    ev = DaskEvaluator.__new__(DaskEvaluator)  # no cluster: the client is a stand-in
    ev._tracker = FutureTracker(task_failed)
    ev._client = type("Client", (), {"gather": staticmethod(lambda fs: [f.results for f in fs])})()
    batch = ev._tracker.track(Batch(genomes), [_LostThenFound(i, r) for i, r in enumerate(tasks)])
    batch.starts = [0, 1]
    assert not batch.failed
    assert [r["fitness"] for r in ev.wait_first([batch]).results] == [1.0, 2.0, 3.0]
