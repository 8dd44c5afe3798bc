"""The GA with a Python fitness improves on its first generation, is
reproducible from its seed, resumes from checkpoints exactly, and evaluates
a population as a pure function that Ray reproduces bit for bit."""

import pathlib
import threading
from types import ModuleType

import numpy as np
import numpy.typing as npt
import pytest

import nao_cpg
from nao_cpg import ga

BOUNDS = [(-1.0, 1.0), (-1.0, 1.0), (0.0, 2.0)]
TARGET = np.array([0.3, -0.5, 1.2])


def sphere(genes: npt.NDArray[np.float64], seed: int) -> float:
    return float(3.0 - np.sum((genes - TARGET) ** 2))


def noisy(genes: npt.NDArray[np.float64], seed: int) -> float:
    rng = np.random.default_rng(seed)
    return sphere(genes, seed) + 0.01 * float(rng.standard_normal())


def test_a_tiny_ga_improves() -> None:
    result = ga.run(sphere, BOUNDS, population=20, generations=5, seed=3)
    assert len(result.history) == 5
    assert result.best_fitness > result.history[0].best
    best_so_far = [h.best_so_far for h in result.history]
    assert best_so_far == sorted(best_so_far)
    assert result.population.shape == (20, 3) and result.fitness.shape == (20,)
    assert sphere(result.best_genes, 0) == result.best_fitness
    lower, upper = np.array(BOUNDS).T
    assert np.all((result.population >= lower) & (result.population <= upper))


def test_the_seed_fixes_the_run() -> None:
    a = ga.run(noisy, BOUNDS, population=20, generations=5, seed=11)
    b = ga.run(noisy, BOUNDS, population=20, generations=5, seed=11)
    c = ga.run(noisy, BOUNDS, population=20, generations=5, seed=12)
    np.testing.assert_array_equal(a.population, b.population)
    np.testing.assert_array_equal(a.fitness, b.fitness)
    assert a.best_fitness == b.best_fitness
    assert not np.array_equal(a.population, c.population)


def test_the_fitness_runs_on_the_calling_thread_with_the_ga_seeds() -> None:
    threads: set[int] = set()
    seeds: list[int] = []

    def fitness(genes: npt.NDArray[np.float64], seed: int) -> float:
        threads.add(threading.get_ident())
        seeds.append(seed)
        return sphere(genes, seed)

    ga.run(fitness, BOUNDS, population=6, generations=2, seed=5)
    assert threads == {threading.get_ident()}
    expected = [ga.evaluation_seed(5, g, i) for g in range(2) for i in range(6)]
    assert seeds == expected


def test_callback_sees_every_generation() -> None:
    seen: list[nao_cpg.ga.GenerationStats] = []
    ga.run(sphere, BOUNDS, population=10, generations=4, callback=seen.append)
    assert [s.generation for s in seen] == [0, 1, 2, 3]
    assert all(s.evaluations == 10 for s in seen)


def test_a_resumed_run_ends_as_an_uninterrupted_one(tmp_path: pathlib.Path) -> None:
    whole = ga.run(noisy, BOUNDS, population=12, generations=6, seed=2)
    ga.run(noisy, BOUNDS, population=12, generations=6, seed=2, checkpoint_dir=tmp_path)
    assert (tmp_path / "checkpoint.json").is_file()
    # Cut the run short: a checkpoint of generation 3, unfinished.
    partial = tmp_path / "partial"
    calls = 0

    def stops_in_generation_4(genes: npt.NDArray[np.float64], seed: int) -> float:
        nonlocal calls
        calls += 1
        if calls > 12 * 4:
            raise KeyboardInterrupt
        return noisy(genes, seed)

    with pytest.raises(KeyboardInterrupt):
        ga.run(stops_in_generation_4, BOUNDS, population=12, generations=6, seed=2, checkpoint_dir=partial)
    resumed = ga.resume(noisy, partial)
    np.testing.assert_array_equal(resumed.population, whole.population)
    assert resumed.best_fitness == whole.best_fitness
    assert [h.best for h in resumed.history] == [h.best for h in whole.history]


def test_evaluate_population_is_the_ga_evaluation() -> None:
    genes = np.random.default_rng(0).uniform(-1, 1, (9, 3))
    got = ga.evaluate_population(noisy, genes, 7, 3)
    seeds = ga.evaluation_seeds(7, 3, len(genes))
    assert seeds.dtype == np.uint64
    expected = [noisy(g, int(s)) for g, s in zip(genes, seeds)]
    assert got.tolist() == expected
    # A non-finite fitness counts as 0.
    nan = ga.evaluate_population(lambda g, s: float("nan"), genes, 7, 3)
    assert nan.tolist() == [0.0] * 9


def test_cpg_params_bounds_drive_the_ga() -> None:
    def fitness(genes: npt.NDArray[np.float64], seed: int) -> float:
        p = nao_cpg.CpgParams(genes)  # raises if the GA left the bounds
        return -abs(p.kf - 0.3)

    result = ga.run(fitness, nao_cpg.CpgParams.bounds(), population=10, generations=3)
    assert result.best_genes.shape == (11,)


def test_ray_reproduces_the_in_process_evaluation(ray_cluster: ModuleType) -> None:
    ray = ray_cluster
    genes = np.random.default_rng(1).uniform(-1, 1, (16, 3))
    seed, generation = 21, 4
    local = ga.evaluate_population(noisy, genes, seed, generation)

    def fitness(g: npt.NDArray[np.float64], s: int) -> float:
        rng = np.random.default_rng(s)
        return float(3.0 - np.sum((g - np.array([0.3, -0.5, 1.2])) ** 2)) + 0.01 * float(
            rng.standard_normal()
        )

    evaluate = ray.remote(lambda f, g, s: f(g, s))
    seeds = ga.evaluation_seeds(seed, generation, len(genes))
    remote = ray.get([evaluate.remote(fitness, g, int(s)) for g, s in zip(genes, seeds)])
    assert np.array_equal(np.array(remote), local)
    # The same individuals, evaluated here with the pickled-by-value fitness.
    assert ga.evaluate_population(fitness, genes, seed, generation).tolist() == local.tolist()
