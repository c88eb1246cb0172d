"""run releases the GIL while it integrates: other Python threads go on meanwhile. Nothing here
measures time: the main thread counts what it observes while a worker thread's run is inside
the core."""

from __future__ import annotations

import threading

import motordyn
from motordyn import _core

# A long record, so that the main thread gets to run many times while it integrates.
LONG = {"solver.samples": 400_000}


def test_the_main_thread_runs_while_a_worker_thread_integrates():
    results = []
    worker = threading.Thread(target=lambda: results.append(motordyn.run(set=LONG)))
    assert _core.runs_in_progress() == 0
    worker.start()
    iterations = 0
    seen_inside = 0
    while worker.is_alive():
        iterations += 1
        # The count is raised and lowered only in the part of `run` that holds no GIL: had the
        # run kept the GIL, this thread could not execute while it is non-zero.
        if _core.runs_in_progress() > 0:
            seen_inside += 1
    worker.join()
    assert len(results) == 1 and len(results[0].t_s) == LONG["solver.samples"]
    assert seen_inside > 0, f"the main thread never ran during the integration ({iterations} iterations)"
    assert iterations > seen_inside
    assert _core.runs_in_progress() == 0


def test_two_runs_in_two_threads_are_both_inside_the_core_at_once():
    both = threading.Event()
    results = []

    def one():
        results.append(motordyn.run(set=LONG))

    threads = [threading.Thread(target=one) for _ in range(2)]
    for t in threads:
        t.start()
    while any(t.is_alive() for t in threads):
        if _core.runs_in_progress() == 2:
            both.set()
    for t in threads:
        t.join()
    assert both.is_set(), "the two runs were never integrating at the same time"
    assert results[0].summary["components"] == results[1].summary["components"]


def test_a_config_can_change_while_a_run_made_from_it_integrates():
    cfg = motordyn.Config().with_(LONG)
    results = []
    worker = threading.Thread(target=lambda: results.append(motordyn.run(cfg)))
    worker.start()
    while _core.runs_in_progress() == 0 and worker.is_alive():
        pass
    inside = _core.runs_in_progress() > 0
    cfg.set("rotor.mass_kg", 6.0)  # the run holds its own resolved copy, not this Config
    worker.join()
    assert inside, "the run ended before the Config was changed"
    assert len(results) == 1 and len(results[0].t_s) == LONG["solver.samples"]
    assert cfg.get("rotor.mass_kg") == 6.0
