"""Bad input raises the documented exception, for each kind: wrong types
(TypeError), NaN and out-of-range genes (GeneError naming the gene), bad
settings (InvalidParameterError), corrupt checkpoints (CheckpointError)."""

import pathlib

import numpy as np
import numpy.typing as npt
import pytest

import nao_cpg
from nao_cpg import ga


def fitness(genes: npt.NDArray[np.float64], seed: int) -> float:
    return float(-np.sum(genes**2))


@pytest.mark.parametrize(
    "call",
    [
        lambda: nao_cpg.CpgParams("eleven genes"),  # type: ignore[arg-type]
        lambda: nao_cpg.Oscillator(kf="fast"),  # type: ignore[arg-type]
        lambda: nao_cpg.Network(params=3),  # type: ignore[arg-type]
        lambda: nao_cpg.Network().run("many"),  # type: ignore[arg-type]
        lambda: nao_cpg.CpgController().run("x", [1.0], [1.0]),
        lambda: ga.run(3, [(0.0, 1.0)]),  # type: ignore[arg-type]
        lambda: ga.run(fitness, [(0.0, 1.0)], callback=5),  # type: ignore[arg-type]
        lambda: ga.run(lambda g, s: "good", [(0.0, 1.0)], population=4, generations=1),  # type: ignore[arg-type, return-value]
    ],
)
def test_wrong_types_raise_type_error(call: object) -> None:
    with pytest.raises(TypeError):
        call()  # type: ignore[operator]


@pytest.mark.parametrize("gene", nao_cpg.GENE_NAMES)
def test_nan_gene_is_named(gene: str) -> None:
    genes = nao_cpg.CpgParams.table_4().genes.astype(float)
    genes[nao_cpg.GENE_NAMES.index(gene)] = np.nan
    with pytest.raises(nao_cpg.GeneError, match=f"gene {gene} ") as e:
        nao_cpg.CpgParams(genes)
    assert e.value.gene == gene
    assert isinstance(e.value, ValueError)


@pytest.mark.parametrize("gene", nao_cpg.GENE_NAMES)
def test_out_of_range_gene_is_named(gene: str) -> None:
    i = nao_cpg.GENE_NAMES.index(gene)
    upper = nao_cpg.CpgParams.bounds()[i, 1]
    genes = nao_cpg.CpgParams.table_4().genes.astype(float)
    genes[i] = upper + 0.5
    with pytest.raises(nao_cpg.GeneError, match=f"gene {gene} = .* outside its bounds") as e:
        nao_cpg.CpgParams(genes)
    assert e.value.gene == gene
    with pytest.raises(nao_cpg.GeneError, match=gene):
        nao_cpg.CpgParams.table_4().with_gene(gene, 1e300)


def test_wrong_gene_count_and_unknown_names() -> None:
    with pytest.raises(nao_cpg.InvalidParameterError, match="11 genes"):
        nao_cpg.CpgParams([0.3] * 10)
    with pytest.raises(nao_cpg.GeneError, match="unknown gene"):
        nao_cpg.CpgParams.from_dict({"GAIN7": 0.1})
    with pytest.raises(nao_cpg.GeneError, match="BIAS4 is missing"):
        d = nao_cpg.CpgParams.table_4().to_dict()
        del d["BIAS4"]
        nao_cpg.CpgParams.from_dict(d)


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: ga.run(fitness, [(0.0, 1.0)], population=1), "at least 2 individuals"),
        (lambda: ga.run(fitness, [(0.0, 1.0)], population=10**9), "population"),
        (lambda: ga.run(fitness, [(0.0, 1.0)], crossover_probability=1.5), "crossover probability"),
        (lambda: ga.run(fitness, [(0.0, 1.0)], mutation_probability=float("nan")), "mutation probability"),
        (lambda: ga.run(fitness, [(0.0, 1.0)], generations=0), "generations"),
        (lambda: ga.run(fitness, [(1.0, 0.0)]), "invalid bounds"),
        (lambda: ga.run(fitness, [(0.0, 1.0, 2.0)]), "shape"),
        (lambda: ga.run(fitness, [(0.0, 1.0)], crossover="two_point"), "crossover"),  # type: ignore[arg-type]
        (lambda: nao_cpg.Oscillator(kf=float("nan")), "kf"),
        (lambda: nao_cpg.Oscillator(kf=-0.2), "kf"),
        (lambda: nao_cpg.OscillatorParams(tau0=0.0), "tau0"),
        (lambda: nao_cpg.Network().run(10, dt=0.0), "time step"),
        (lambda: nao_cpg.Network().run(-1), "steps"),
        (lambda: nao_cpg.Network().run(10, bias1=float("inf")), "bias1"),
        (lambda: nao_cpg.PoseController(k1=float("nan")), "k1"),
        (lambda: nao_cpg.PhaseResetConfig(track_gain=1.5), "track_gain"),
        (lambda: nao_cpg.CpgController().run([1.0, 2.0], [1.0], [1.0]), "one length"),
        (lambda: nao_cpg.CpgController().run([np.nan], [1.0], [1.0]), r"left_force\[0\]"),
        (lambda: nao_cpg.PhaseResetter().request(0.0, 1.0), "lead time"),
    ],
)
def test_bad_values_raise_invalid_parameter_error(call: object, match: str) -> None:
    with pytest.raises(nao_cpg.InvalidParameterError, match=match) as e:
        call()  # type: ignore[operator]
    assert isinstance(e.value, ValueError) and isinstance(e.value, nao_cpg.NaoCpgError)


def test_no_oscillation() -> None:
    with pytest.raises(nao_cpg.NoOscillationError):
        nao_cpg.PhaseResetter(nao_cpg.OscillatorParams(beta=0.0, w0=0.0))


def test_corrupt_checkpoint_dir(tmp_path: pathlib.Path) -> None:
    (tmp_path / "checkpoint.json").write_text("{ not json")
    with pytest.raises(nao_cpg.CheckpointError, match="corrupt"):
        ga.resume(fitness, tmp_path)
    with pytest.raises(nao_cpg.CheckpointError, match="cannot read"):
        ga.resume(fitness, tmp_path / "missing")
    ga.run(fitness, [(0.0, 1.0)], population=4, generations=2, checkpoint_dir=tmp_path / "run", problem="a")
    with pytest.raises(nao_cpg.CheckpointError, match="another run"):
        ga.resume(fitness, tmp_path / "run", problem="b")
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(nao_cpg.CheckpointError):
        ga.run(fitness, [(0.0, 1.0)], population=4, generations=1, checkpoint_dir=blocker)


def test_fitness_exceptions_propagate_unchanged() -> None:
    class Boom(Exception):
        pass

    def bad(genes: npt.NDArray[np.float64], seed: int) -> float:
        raise Boom("from the fitness")

    with pytest.raises(Boom, match="from the fitness"):
        ga.run(bad, [(0.0, 1.0)], population=4, generations=2)
    with pytest.raises(Boom):
        ga.evaluate_population(bad, np.zeros((3, 1)), 0, 0)

    def bad_callback(stats: nao_cpg.ga.GenerationStats) -> None:
        raise Boom("from the callback")

    with pytest.raises(Boom, match="from the callback"):
        ga.run(fitness, [(0.0, 1.0)], population=4, generations=3, callback=bad_callback)
