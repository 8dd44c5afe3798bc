"""The GA with the built-in walk fitness from Python: a tiny run of an
experiment finds a gait, reports the fitness the walks have, is the same at
any thread count, resumes exactly from its folder, calls back on the calling
thread, stops on Ctrl-C; experiments that are not the paper's (closed loop,
courses, shaping) score as their spec says; and Ray
evaluates a population of walk fitnesses to exactly the in-process values
(the documented example, examples/ray_evaluate.py)."""

import _thread
import pathlib
import threading
import time
from types import ModuleType

import numpy as np
import numpy.typing as npt
import pytest
from conftest import load_example

import nao_cpg
from nao_cpg import ga
from nao_cpg.spec import (
    Courses,
    Experiment,
    Feedback,
    GaSettings,
    RandomCourse,
    SearchSpec,
    Shaping,
    WalkSpec,
)

BOUNDS = nao_cpg.CpgParams.bounds()
SECONDS = 2.0


def search(population: int = 8, generations: int = 3, seed: int = 10,
           seconds: float = SECONDS) -> Experiment:
    """The paper's search, small."""
    ga_settings = GaSettings(population=population, generations=generations, seed=seed)
    return Experiment(walk=WalkSpec(seconds=seconds), search=SearchSpec(ga=ga_settings))


@pytest.fixture(scope="module")
def tiny() -> ga.GaResult:
    return ga.run_walk(search(), threads=2)


def test_a_tiny_walk_ga_finds_a_gait(tiny: ga.GaResult) -> None:
    assert len(tiny.history) == 3 and [h.generation for h in tiny.history] == [0, 1, 2]
    assert tiny.population.shape == (8, 11) and tiny.fitness.shape == (8,)
    assert np.all((tiny.population >= BOUNDS[:, 0]) & (tiny.population <= BOUNDS[:, 1]))
    # A gait that walks forward without falling, in 24 walks of 2 s.
    assert tiny.best_fitness > 0
    assert tiny.best_fitness == max(h.best_so_far for h in tiny.history)
    # The fitness reported is that of the genes' walks.
    np.testing.assert_array_equal(nao_cpg.walk_fitness(tiny.population, search()), tiny.fitness)
    [best] = nao_cpg.walk_fitness([tiny.best_genes], search())
    assert best == tiny.best_fitness
    walked = nao_cpg.walk(tiny.best_genes, WalkSpec(seconds=SECONDS))
    assert walked.fitness == best and not walked.fell and walked.distance_m > 0


def test_any_thread_count_gives_the_same_run(tiny: ga.GaResult) -> None:
    one = ga.run_walk(search(), threads=1)
    np.testing.assert_array_equal(one.population, tiny.population)
    np.testing.assert_array_equal(one.fitness, tiny.fitness)
    other = ga.run_walk(search(generations=1, seed=3), threads=2)
    assert not np.array_equal(other.population, tiny.population)


def test_resume_continues_exactly(tiny: ga.GaResult, tmp_path: pathlib.Path) -> None:
    seen: list[tuple[int, int]] = []

    class Stop(Exception):
        pass

    def stop_after_generation_1(stats: ga.GenerationStats) -> None:
        seen.append((stats.generation, threading.get_ident()))
        if stats.generation == 1:
            raise Stop

    with pytest.raises(Stop):
        ga.run_walk(search(), checkpoint_dir=tmp_path, callback=stop_after_generation_1)
    # The callback runs on the calling thread, once per generation.
    assert seen == [(0, threading.get_ident()), (1, threading.get_ident())]
    # The folder keeps the experiment beside the checkpoint, as `nao-cpg evolve` does.
    assert Experiment.from_json((tmp_path / "evolve.json").read_text()) == search()
    resumed = ga.resume_walk(tmp_path)
    np.testing.assert_array_equal(resumed.population, tiny.population)
    np.testing.assert_array_equal(resumed.fitness, tiny.fitness)
    assert resumed.best_fitness == tiny.best_fitness
    # Another experiment in the folder is another problem than its checkpoint's.
    (tmp_path / "evolve.json").write_text(search(seconds=3.0).to_json())
    with pytest.raises(nao_cpg.CheckpointError, match="another run"):
        ga.resume_walk(tmp_path)


def test_an_experiment_scores_as_its_spec_says() -> None:
    genes = np.vstack([nao_cpg.CpgParams.table_4().genes, tiny_gait()])
    paper = nao_cpg.walk_fitness(genes)
    assert paper.tolist() == nao_cpg.walk_fitness(genes, Experiment(search=SearchSpec())).tolist()
    walk = WalkSpec(seconds=SECONDS, feedback=Feedback.paper())
    courses = Courses(count=2, course=RandomCourse(seed=7, obstacles=3, max_height_m=0.005))
    shaped = Experiment(
        walk=walk, search=SearchSpec(courses=courses, fitness=Shaping(fall_credit=0.5, gamma=10.0))
    )
    # Each individual walks both courses closed loop, scored with its fall credit and gamma:
    # what the command's fitness for the same spec gives.
    values = nao_cpg.walk_fitness(genes, shaped)
    assert values.tolist() == nao_cpg.EvolveFitness(shaped.to_json()).evaluate(genes.tolist())
    assert values.tolist() != nao_cpg.walk_fitness(genes, Experiment(walk=walk, search=SearchSpec())).tolist()
    # The same experiment as its JSON text.
    assert nao_cpg.walk_fitness(genes, shaped.to_json()).tolist() == values.tolist()


def tiny_gait() -> npt.NDArray[np.float64]:
    """A gait that walks a little: the paper's jittered."""
    rng = np.random.default_rng(6)
    jitter = nao_cpg.CpgParams.table_4().genes * (1 + 0.05 * rng.standard_normal(11))
    return np.clip(jitter, BOUNDS[:, 0], BOUNDS[:, 1]).astype(np.float64)


def test_ctrl_c_stops_a_walk_ga(sigint_raises: None) -> None:
    threading.Timer(0.3, _thread.interrupt_main).start()
    started = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        # About a minute of walks on two threads, were it not stopped.
        ga.run_walk(search(population=100, generations=20, seconds=16.0), threads=2)
    assert time.perf_counter() - started < 10.0


def test_ray_evaluates_walk_fitness_exactly(ray_cluster: ModuleType) -> None:
    example = load_example("ray_evaluate")
    genes = example.population(8, seed=5)
    # And the paper's gait jittered, which walks (to various fitnesses).
    rng = np.random.default_rng(6)
    jitter = nao_cpg.CpgParams.table_4().genes * (1 + 0.05 * rng.standard_normal((8, 11)))
    genes = np.vstack([genes, np.clip(jitter, BOUNDS[:, 0], BOUNDS[:, 1])])
    local = nao_cpg.walk_fitness(genes, search(seconds=4.0))
    remote = example.evaluate_with_ray(genes, search(seconds=4.0), chunks=4)
    assert remote.dtype == np.float64 and remote.shape == (16,)
    assert np.array_equal(remote, local)
    assert len(np.unique(local)) >= 4, local
