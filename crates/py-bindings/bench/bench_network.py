"""Times stepping the paper's network N times (default 1e6) from Python in
one batch call, `Network.run`, against the same loop in Rust, in the same
process and the same run, and prints both and their ratio.

    python crates/py-bindings/bench/bench_network.py [N] [repeats]

The Rust figures come from `nao_cpg._nao_cpg._bench_rust_loop`, which runs
the loop without the GIL and times it in Rust:

- "rows", the same loop: every step's 13 outputs, 24 joint targets and the
  pacemaker's output written into zeroed buffers allocated for the run,
  then the times, as `Network.run` fills its numpy arrays;
- "rows-touched": the same into buffers written once before the clock
  starts, so that the first touch of their pages does not count;
- "bare": the steps alone, keeping nothing.

`Network.run` allocates its arrays with `numpy.zeros`, and numpy asks the
kernel for transparent huge pages for arrays of 4 MiB or more, which makes
their first touch cheaper than the 4 KiB pages of a Rust `vec!`. The
headline ratio therefore compares the two under the same memory policy
(numpy's huge-page hint off, as Rust has it); the run with numpy's default
is printed too. A Python loop of `Network.step` calls is timed on N/100
steps for scale. The variants take turns for `repeats` rounds (default 9)
and each figure is the best of its rounds, so that other load on the
machine counts least. Speed is reported, never asserted.
"""

import sys
import time
from collections.abc import Callable

import numpy as np

import nao_cpg
from nao_cpg._nao_cpg import _bench_rust_loop

DT = 0.01


def set_huge_pages(on: bool) -> bool:
    """Turns numpy's huge-page hint on or off; False if this numpy has no
    switch for it."""
    for module in ("numpy._core.multiarray", "numpy.core.multiarray"):
        try:
            switch = getattr(__import__(module, fromlist=["_"]), "_set_madvise_hugepage")
        except (ImportError, AttributeError):
            continue
        switch(on)
        return True
    return False


def python_batch(n: int, huge_pages: bool) -> float:
    set_huge_pages(huge_pages)
    net = nao_cpg.Network()
    started = time.perf_counter()
    run = net.run(n, dt=DT)
    elapsed = time.perf_counter() - started
    set_huge_pages(True)
    assert run.targets.shape == (n, 24) and run.outputs.shape == (n, 13)
    assert run.t.dtype == np.float64
    return elapsed


def python_loop(n: int) -> float:
    net = nao_cpg.Network()
    started = time.perf_counter()
    for _ in range(n):
        net.step(DT)
    return time.perf_counter() - started


def main() -> None:
    n = int(float(sys.argv[1])) if len(sys.argv) > 1 else 1_000_000
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 9
    loop_n = max(n // 100, 1)
    switchable = set_huge_pages(True)
    variants: dict[str, Callable[[], float]] = {
        "batch": lambda: python_batch(n, huge_pages=False),
        "batch-huge": lambda: python_batch(n, huge_pages=True),
        "rows": lambda: _bench_rust_loop(n, DT, "rows"),
        "touched": lambda: _bench_rust_loop(n, DT, "rows-touched"),
        "bare": lambda: _bench_rust_loop(n, DT, "bare"),
        "loop": lambda: python_loop(loop_n) * n / loop_n,
    }
    times: dict[str, list[float]] = {name: [] for name in variants}
    for _ in range(repeats):
        for name, f in variants.items():
            times[name].append(f())
    best = {name: min(t) for name, t in times.items()}

    def line(name: str, key: str) -> str:
        seconds = best[key]
        return f"{name:<50} {seconds:8.4f} s  {seconds / n * 1e9:7.1f} ns/step"

    print(f"network steps: {n}, dt = {DT} s, Table 4, RK4; best of {repeats} rounds")
    if not switchable:
        print("(this numpy has no huge-page switch: both python figures use its default)")
    print(line("python: Network.run(n), numpy huge pages off", "batch"))
    print(line("rust:   the same loop", "rows"))
    print(line("python: Network.run(n), numpy's default", "batch-huge"))
    print(line("rust:   the same loop, pages touched beforehand", "touched"))
    print(line("rust:   the steps alone, keeping nothing", "bare"))
    print(line(f"python: a loop of Network.step (x{n // loop_n})", "loop"))
    ratio = best["batch"] / best["rows"]
    print(f"ratio python batch / rust same loop: {ratio:.3f}")
    print(f"ratio with numpy's default huge pages: {best['batch-huge'] / best['rows']:.3f}")
    verdict = "within" if ratio <= 1.10 else "NOT within"
    print(f"python batch is {verdict} 10% of the same loop in Rust")


if __name__ == "__main__":
    main()
