"""The ros backend's book of genomes in flight (pure, no ROS): queue order, re-queueing, results
shared by identical genomes, late results after collect or cancel."""

from __future__ import annotations

from ppdw_evolve.evaluation.tasks import TaskTable

A, B = ((0.1, 0.2), ""), ((0.3, 0.4), "")
A_ROBUST = ((0.1, 0.2), '[{"slope_rad": 0.01}]')


def drain(book: TaskTable) -> list[int]:
    out = []
    while (queued := book.next_queued()) is not None:
        out.append(queued[0])
    return out


def test_queue_in_submission_order_and_requeued_tasks_first_in_their_order():
    book = TaskTable()
    ids = [book.add(A), book.add(B), book.add(A_ROBUST)]
    assert ids == [0, 1, 2]
    assert book.next_queued() == (0, A)
    assert book.next_queued() == (1, B)
    book.requeue([0, 1])  # a node gone with both in flight
    assert drain(book) == [0, 1, 2]


def test_a_result_counts_for_identical_genomes_with_the_same_condition_set_only():
    book = TaskTable()
    t1, t2, t3, t4 = book.add(A), book.add(B), book.add(A), book.add(A_ROBUST)
    book.record(A, {"fitness": 1.5})
    assert book.collect([t1, t2]) is None  # t2 has no result yet
    assert not book.pending(t1) and not book.pending(t3) and book.pending(t2) and book.pending(t4)
    book.record(B, {"fitness": 2.0})
    book.record(B, {"fitness": 9.0})  # a late duplicate does not replace the first
    first = book.collect([t1, t2])
    assert first == [{"fitness": 1.5}, {"fitness": 2.0}]
    first[0]["fitness"] = -1.0  # each task has its own copy
    assert book.collect([t3]) == [{"fitness": 1.5}]
    assert book.collect([t4]) is None


def test_collected_and_cancelled_tasks_are_skipped_and_their_late_results_ignored():
    book = TaskTable()
    t1, t2, t3 = book.add(A), book.add(B), book.add(A_ROBUST)
    book.record(A, {"fitness": 1.0})
    assert book.collect([t1]) == [{"fitness": 1.0}]
    book.drop([t2])
    book.requeue([t1, t2])  # neither is pending any more
    assert drain(book) == [t3]
    book.record(A, {"fitness": 5.0})
    book.record(B, {"fitness": 5.0})
    assert book.collect([t1]) is None and book.collect([t2]) is None
    t5 = book.add(A)  # the same genome again: a fresh task, its own result
    assert t5 == 3 and book.pending(t5)
    book.record(A, {"fitness": 7.0})
    assert book.collect([t5]) == [{"fitness": 7.0}]
