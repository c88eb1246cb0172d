"""Benchmarks of the Python package (not a test: it times, and prints the figures).

    python python/benchmarks/bench.py [--repeats N] [--cli PATH]

1. Python overhead on one default run: ``motordyn.run()`` from Python (arguments, the
   configuration built from the defaults, the GIL released and taken back, the summary
   serialised, the Result made) against the library call ``motordyn::run(&Config::default())``
   timed in Rust inside the same native module (same build, same process, interleaved with the
   Python calls). With ``--cli``, the command line's own time for the same run is printed too: its
   ``solver.wall_s`` (integration and analysis) and its whole process time.
2. The arrays of a 40,000-sample record: ``t_s``, ``x_um`` and ``y_um`` made from the record (the
   record is in metres, so the µm arrays are computed once, into buffers numpy then owns).
3. Two default runs in two Python threads against one run in one thread (the GIL is released
   while each integrates, so on two free cores the pair takes about as long as one).

Medians over ``--repeats`` runs; on a shared machine the spread is printed too.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import threading
import time
from typing import Callable, List

import motordyn
from motordyn import _core


def timed(f: Callable[[], object]) -> float:
    start = time.perf_counter()
    f()
    return time.perf_counter() - start


def summary(label: str, seconds: List[float], unit: str = "ms", scale: float = 1e3) -> float:
    m = statistics.median(seconds)
    lo, hi = min(seconds), max(seconds)
    print(f"  {label:<44} median {m * scale:9.3f} {unit}  (min {lo * scale:.3f}, max {hi * scale:.3f}, n={len(seconds)})")
    return m


def overhead(repeats: int, cli: str | None) -> None:
    print("1. one default run: Python call against the library call")
    default = motordyn.Config()._native
    motordyn.run()  # warm up: page in the module, the allocator
    python, library = [], []
    for _ in range(repeats):
        python.append(timed(motordyn.run))
        library.extend(_core.time_library_run(default, 1))
    p = summary("motordyn.run() from Python", python)
    r = summary("motordyn::run(&Config::default()) in Rust", library)
    print(f"  overhead: {(p - r) * 1e3:.3f} ms = {100 * (p / r - 1):+.2f} % of the library call (target ≤ 3 %)")
    if cli:
        walls, processes = [], []
        for _ in range(max(3, repeats // 2)):
            start = time.perf_counter()
            out = subprocess.run([cli, "run", "--json"], capture_output=True, text=True, check=True)
            processes.append(time.perf_counter() - start)
            walls.append(json.loads(out.stdout)["solver"]["wall_s"])
        summary("motordyn run --json: solver.wall_s", walls)
        summary("motordyn run --json: the whole process", processes)


def arrays(repeats: int) -> None:
    print("2. the arrays of a 40,000-sample record")
    r = motordyn.run()
    assert len(r.t_s) == 40_000
    native = r._native
    made = [timed(native.arrays) for _ in range(max(repeats, 50))]
    summary("t_s, x_um, y_um made from the record", made, "µs", 1e6)
    fresh = []
    for _ in range(max(repeats, 50)):
        result = motordyn.Result(native)
        fresh.append(timed(lambda: (result.t_s, result.x_um, result.y_um)))
    m = summary("first access of r.t_s, r.x_um, r.y_um", fresh, "µs", 1e6)
    print(f"  target ≤ 1 ms: {'met' if m <= 1e-3 else 'NOT met'}")


def threads(repeats: int) -> None:
    print("3. two runs in two threads against one run (interleaved, so that both see the same load)")

    def pair() -> None:
        ts = [threading.Thread(target=motordyn.run) for _ in range(2)]
        for t in ts:
            t.start()
        for t in ts:
            t.join()

    one, two = [], []
    for _ in range(repeats):
        one.append(timed(motordyn.run))
        two.append(timed(pair))
    a = summary("one run, one thread", one)
    b = summary("two runs, two threads", two)
    ratios = sorted(y / x for x, y in zip(one, two))
    print(f"  ratio of the medians {b / a:.2f} × one run; per pair: median {statistics.median(ratios):.2f}, "
          f"best {ratios[0]:.2f}, worst {ratios[-1]:.2f} (target < 1.6 ×; 2.0 × if the GIL were held)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=20, help="runs per figure (default 20)")
    parser.add_argument("--cli", help="the motordyn command line, to print its time for the same run")
    args = parser.parse_args()
    print(f"motordyn {motordyn.__version__}, {args.repeats} repeats")
    overhead(args.repeats, args.cli)
    arrays(args.repeats)
    threads(args.repeats)


if __name__ == "__main__":
    main()
