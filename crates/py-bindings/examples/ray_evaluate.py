"""Evaluates a population of CPG genes with the walk fitness on a Ray
cluster, and checks that the values are exactly those of the in-process
evaluation.

    pip install ./crates/py-bindings ray
    python crates/py-bindings/examples/ray_evaluate.py [individuals] [seconds]

`nao_cpg.walk_fitness` is a pure function of the genes (and of the
experiment and the robot): each Ray task evaluates one chunk of the population
on one thread, the driver puts the chunks back together. Without an
address, `ray.init()` starts a local cluster; on a real one, run this where
`ray.init(address="auto")` finds it and every node has nao_cpg installed.
"""

from __future__ import annotations

import sys
import time
from typing import Any

import numpy as np
import numpy.typing as npt

import nao_cpg
from nao_cpg.spec import Experiment, SearchSpec, WalkSpec


def evaluate_with_ray(
    genes: npt.ArrayLike, experiment: Experiment | None = None, *, chunks: int = 8
) -> npt.NDArray[np.float64]:
    """The walk fitness of each row of ``genes`` ((n, 11)) in ``experiment``'s
    search (default the paper's), one Ray task per chunk of rows;
    ``ray.init`` must have been called."""
    import ray

    population = np.asarray(genes, dtype=np.float64)
    # Its checked JSON: plain text for Ray to ship.
    spec = (experiment or Experiment(search=SearchSpec())).to_json()

    # Defined here, so that Ray ships it by value: a worker needs only
    # nao_cpg, not this file.
    @ray.remote(num_cpus=1)
    def evaluate(rows: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        return nao_cpg.walk_fitness(rows, spec, threads=1)

    parts = np.array_split(population, min(chunks, max(len(population), 1)))
    futures: list[Any] = [evaluate.remote(part) for part in parts]
    values: list[npt.NDArray[np.float64]] = ray.get(futures)
    return np.concatenate(values) if values else np.zeros(0)


def population(n: int, seed: int = 0) -> npt.NDArray[np.float64]:
    """n genomes drawn uniformly within Table 3's bounds; the first is the
    paper's Table 4."""
    bounds = nao_cpg.CpgParams.bounds()
    genes = np.random.default_rng(seed).uniform(bounds[:, 0], bounds[:, 1], (n, len(bounds)))
    genes[0] = nao_cpg.CpgParams.table_4().genes
    return genes


def main() -> None:
    import ray

    n = int(sys.argv[1]) if len(sys.argv) > 1 else 32
    seconds = float(sys.argv[2]) if len(sys.argv) > 2 else 16.0
    genes = population(n)
    experiment = Experiment(walk=WalkSpec(seconds=seconds), search=SearchSpec())

    started = time.perf_counter()
    local = nao_cpg.walk_fitness(genes, experiment)
    local_s = time.perf_counter() - started

    ray.init(include_dashboard=False, log_to_driver=False)
    try:
        started = time.perf_counter()
        remote = evaluate_with_ray(genes, experiment)
        remote_s = time.perf_counter() - started
    finally:
        ray.shutdown()

    print(f"{n} walks of {seconds} s: in process {local_s:.2f} s, on Ray {remote_s:.2f} s")
    print(f"Table 4: fitness {local[0]:.4f}; best {local.max():.4f} (individual {local.argmax()})")
    assert np.array_equal(remote, local), "Ray and in-process fitnesses differ"
    print("Ray's fitnesses are exactly the in-process ones")


if __name__ == "__main__":
    main()
