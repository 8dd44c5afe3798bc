"""The paper's genetic algorithm (section 2.3) over bounded real genes.

``run(fitness, bounds, ...)`` maximises ``fitness(genes, seed) -> float``,
where ``genes`` is a float64 array and ``seed`` an int derived from the run's
seed, the generation and the individual (:func:`evaluation_seed`). The same
seed gives the same result, bit for bit; a run with ``checkpoint_dir``
writes a checkpoint after each generation and :func:`resume` continues it.

A Python fitness is called serially on the calling thread, with the GIL
held. To spread a generation over processes or machines, evaluate it
elsewhere and compare with :func:`evaluate_population`, a pure function of
the fitness, the genes, the seed and the generation::

    seeds = evaluation_seeds(seed, generation, len(genes))
    values = [fitness(g, int(s)) for g, s in zip(genes, seeds)]  # e.g. with Ray
    values = [v if math.isfinite(v) else 0.0 for v in values]
    assert values == list(evaluate_population(fitness, genes, seed, generation))

:func:`run_walk` runs the search of a :class:`nao_cpg.spec.Experiment`
instead, exactly as ``nao-cpg evolve --spec`` runs it (its walk, courses,
shaping and ``search.ga`` settings; by default the paper's: eq. 6 on an
open-loop walk of the simulated NAO), in parallel on ``threads`` Rust
threads with the GIL released; :func:`resume_walk` continues such a run
from its checkpoint folder, which keeps the experiment as ``evolve.json``::

    from nao_cpg.spec import Experiment, GaSettings, SearchSpec, WalkSpec
    search = Experiment(walk=WalkSpec(seconds=4.0),
                        search=SearchSpec(ga=GaSettings(population=20, generations=5)))
    best = run_walk(search, checkpoint_dir="runs/short").best_genes

:func:`nao_cpg.walk_fitness` evaluates a population with an experiment's
fitness, a pure function of the genes: ``examples/ray_evaluate.py`` spreads
it over a Ray cluster and gets exactly the in-process values.

Exceptions raised by the fitness or the callback stop the run and propagate
unchanged; bad settings raise :class:`nao_cpg.InvalidParameterError`, bad
checkpoints :class:`nao_cpg.CheckpointError`.
"""

from ._nao_cpg import GaResult, GenerationStats
from ._nao_cpg import ga_evaluate_population as evaluate_population
from ._nao_cpg import ga_evaluation_seed as evaluation_seed
from ._nao_cpg import ga_evaluation_seeds as evaluation_seeds
from ._nao_cpg import ga_resume as resume
from ._nao_cpg import ga_resume_walk as resume_walk
from ._nao_cpg import ga_run as run
from ._nao_cpg import ga_run_walk as run_walk

__all__ = [
    "GaResult",
    "GenerationStats",
    "evaluate_population",
    "evaluation_seed",
    "evaluation_seeds",
    "resume",
    "resume_walk",
    "run",
    "run_walk",
]
