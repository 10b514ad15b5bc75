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


def test_a_batch_takes_queued_tasks_of_one_condition_set_and_leaves_the_others_in_place():
    book = TaskTable()
    C = ((0.5, 0.6), "")
    ids = [book.add(A), book.add(A_ROBUST), book.add(B), book.add(C), book.add(A_ROBUST)]
    assert book.queued() == 5
    batch = book.next_queued_batch(3)
    assert [t for t, _ in batch] == [ids[0], ids[2], ids[3]]  # nominal ones, in order
    assert {key[1] for _, key in batch} == {""}
    assert book.queued() == 2
    assert [t for t, _ in book.next_queued_batch(8)] == [ids[1], ids[4]]  # the robust ones kept their order
    assert book.next_queued_batch(8) == [] and book.queued() == 0


def test_a_batch_skips_collected_and_cancelled_tasks_and_requeues_whole():
    book = TaskTable()
    ids = [book.add(A), book.add(B), book.add(((0.7, 0.8), ""))]
    book.drop([ids[1]])
    batch = book.next_queued_batch(8)
    assert [t for t, _ in batch] == [ids[0], ids[2]]
    book.requeue([t for t, _ in batch])  # a busy node refused the request: all of it back, in order
    assert [t for t, _ in book.next_queued_batch(1)] == [ids[0]]
    assert [t for t, _ in book.next_queued_batch(1)] == [ids[2]]


def test_request_sizes_shrink_when_the_queue_would_not_give_every_node_two_requests():
    from ppdw_evolve.evaluation.ros import RosEvaluator
    from ppdw_evolve.evaluation.sim_processes import SimWorker

    ev = RosEvaluator.__new__(RosEvaluator)  # the dispatch arithmetic only: no graph
    ev._book, ev.batch_genomes = TaskTable(), 8
    ev._sims = {n: SimWorker(n, None, ready=True) for n in ("/a/sim", "/b/sim")}
    for i in range(100):
        ev._book.add(((float(i),), ""))
    assert ev._request_size() == 8
    for _ in range(94):
        ev._book.next_queued()
    assert ev._book.queued() == 6 and ev._request_size() == 1  # 6 left for 2 nodes: one at a time
    ev._sims["/b/sim"].alive = False
    assert ev._request_size() == 3
    w = ev._sims["/a/sim"]
    w.in_flight = [(1, A), (2, A)]
    w.requests = [{1, 2}, {3}]  # task 3 answered: its request is done
    assert RosEvaluator._open_requests(w) == 1 and w.requests == [{1, 2}]
