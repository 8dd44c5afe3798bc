"""Times stepping the paper's network N times (default 1e6) from Python in
one batch call, against the same loop in Rust in the same process, and
prints both and their ratio.

    python crates/py-bindings/bench/bench_network.py [N] [repeats]

Three Rust figures, all from `nao_cpg._nao_cpg._bench_rust_loop`, which
runs the loop without the GIL: the bare loop that keeps nothing, and the
loop keeping every step's outputs and targets in vectors (what a Rust caller
wanting the trajectory pays). `Network.run` does the latter and hands the
arrays to numpy. Each figure is the best of `repeats` runs, so that other
load on the machine does not count. A Python loop of `Network.step` calls
is timed on N/100 steps for scale. Speed is reported, never asserted.
"""

import sys
import time

import nao_cpg
from nao_cpg._nao_cpg import _bench_rust_loop


def best(f: "object", repeats: int) -> float:
    times = []
    for _ in range(repeats):
        times.append(f())  # type: ignore[operator]
    return min(times)


def python_batch(n: int) -> float:
    net = nao_cpg.Network()
    started = time.perf_counter()
    run = net.run(n, dt=0.01)
    elapsed = time.perf_counter() - started
    assert run.targets.shape == (n, 24)
    return elapsed


def python_loop(n: int) -> float:
    net = nao_cpg.Network()
    started = time.perf_counter()
    for _ in range(n):
        net.step(0.01)
    return time.perf_counter() - started


def main() -> None:
    n = int(float(sys.argv[1])) if len(sys.argv) > 1 else 1_000_000
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    batch = best(lambda: python_batch(n), repeats)
    bare = best(lambda: _bench_rust_loop(n, 0.01, False), repeats)
    recording = best(lambda: _bench_rust_loop(n, 0.01, True), repeats)
    loop_n = max(n // 100, 1)
    loop = best(lambda: python_loop(loop_n), 3) * n / loop_n

    def line(name: str, seconds: float) -> str:
        return f"{name:<38} {seconds:8.3f} s  {seconds / n * 1e9:8.1f} ns/step"

    print(f"network steps: {n}, best of {repeats}")
    print(line("python Network.run (one batch call)", batch))
    print(line("rust loop, keeping nothing", bare))
    print(line("rust loop, keeping outputs+targets", recording))
    print(line(f"python loop of Network.step (x{n // loop_n})", loop))
    print(f"ratio python batch / rust loop keeping nothing:      {batch / bare:.3f}")
    print(f"ratio python batch / rust loop keeping the same data: {batch / recording:.3f}")
    verdict = "within" if batch <= 1.10 * recording else "NOT within"
    print(f"python batch is {verdict} 10% of the Rust loop keeping the same data")


if __name__ == "__main__":
    main()
