"""Bad input raises the documented exception, for each kind: wrong types
(TypeError), NaN and out-of-range genes (GeneError naming the gene), bad
settings (InvalidParameterError), corrupt checkpoints (CheckpointError),
URDF and terrain files that are missing or unreadable (InputFileError, an
OSError; InputFileNotFoundError, a FileNotFoundError) or malformed
(RobotModelError, TerrainError, both ValueError)."""

import errno
import pathlib

import numpy as np
import numpy.typing as npt
import pytest

import nao_cpg
from nao_cpg import ga
from nao_cpg.spec import (
    Course,
    Experiment,
    Feedback,
    GaSettings,
    GaussianMutation,
    Physics,
    Push,
    RandomCourse,
    SearchSpec,
    WalkSpec,
)

SMALL = Experiment(search=SearchSpec(ga=GaSettings(population=4, generations=1)))


def search(**ga_settings: object) -> Experiment:
    return Experiment(search=SearchSpec(ga=GaSettings(**ga_settings)))  # type: ignore[arg-type]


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
        (lambda: nao_cpg.PoseController(ki=float("inf")), "ki"),
        (lambda: nao_cpg.PoseController(ki=1.0).integrate(0.0, 0.1, -0.01), "dt"),
        (lambda: nao_cpg.PhaseResetConfig(track_gain=1.5), "track_gain"),
        (lambda: nao_cpg.CpgController().run([1.0, 2.0], [1.0], [1.0]), "one length"),
        (lambda: nao_cpg.CpgController().run([np.nan], [1.0], [1.0]), r"left_force\[0\]"),
        (lambda: nao_cpg.PhaseResetter().request(0.0, 1.0), "lead time"),
        (lambda: nao_cpg.CpgController(reset_method="snap"), "reset_method"),  # type: ignore[arg-type]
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


TABLE_4 = nao_cpg.CpgParams.table_4().genes.astype(float)


@pytest.mark.parametrize(
    "call",
    [
        lambda: nao_cpg.walk({"eleven", "genes"}),  # type: ignore[arg-type]
        lambda: nao_cpg.walk({"kf": 0.3}),  # type: ignore[arg-type]
        lambda: nao_cpg.walk(np.zeros((2, 11))),
        lambda: nao_cpg.walk(None, WalkSpec(seconds="long")),  # type: ignore[arg-type]
        lambda: nao_cpg.walk(None, WalkSpec(ground=RandomCourse(obstacles="many"))),  # type: ignore[arg-type]
        lambda: nao_cpg.walk(urdf=3),  # type: ignore[arg-type]
        lambda: nao_cpg.walk(None, WalkSpec(ground="flat")),  # type: ignore[arg-type]
        lambda: nao_cpg.walk(None, WalkSpec(pushes=5)),  # type: ignore[arg-type]
        lambda: nao_cpg.walk(None, WalkSpec(pushes=[(1.0,)])),  # type: ignore[list-item]
        lambda: nao_cpg.walk(None, WalkSpec(pushes=[Push(1.0, (0.5, 0.0))])),  # type: ignore[arg-type]
        lambda: nao_cpg.walk(None, WalkSpec(pushes=[Push("soon", (0.5, 0.0, 0.0))])),  # type: ignore[arg-type]
        lambda: nao_cpg.walk(None, WalkSpec(feedback=Feedback(k1="big"))),  # type: ignore[arg-type]
        lambda: nao_cpg.walk(None, 3),  # type: ignore[arg-type]
        lambda: nao_cpg.walk(None, Experiment()),  # type: ignore[arg-type]
        lambda: nao_cpg.Pilot(None, WalkSpec()),  # type: ignore[arg-type]
        lambda: nao_cpg.walk_fitness("abc"),
        lambda: nao_cpg.walk_fitness(TABLE_4),
        lambda: nao_cpg.walk_fitness([TABLE_4], WalkSpec()),  # type: ignore[arg-type]
        lambda: ga.run_walk(SMALL, callback=5),  # type: ignore[arg-type]
        lambda: ga.run_walk(3),  # type: ignore[arg-type]
        lambda: ga.run_walk(search(crossover="two_point")),
        lambda: ga.run(fitness, "bounds"),
        lambda: ga.evaluate_population(fitness, [1.0, 2.0], 0, 0),
    ],
)
def test_walk_wrong_types_raise_type_error(call: object) -> None:
    with pytest.raises(TypeError):
        call()  # type: ignore[operator]


@pytest.mark.parametrize("gene", nao_cpg.GENE_NAMES)
def test_walk_nan_and_out_of_range_genes_are_named(gene: str) -> None:
    i = nao_cpg.GENE_NAMES.index(gene)
    genes = TABLE_4.copy()
    genes[i] = np.nan
    with pytest.raises(nao_cpg.GeneError, match=f"gene {gene} is not a finite") as e:
        nao_cpg.walk(genes)
    assert e.value.gene == gene
    population = np.tile(TABLE_4, (3, 1))
    population[2, i] = nao_cpg.CpgParams.bounds()[i, 0] - 1.0
    with pytest.raises(nao_cpg.GeneError, match=f"individual 2: gene {gene} = .* outside") as e:
        nao_cpg.walk_fitness(population)
    assert e.value.gene == gene and isinstance(e.value, ValueError)


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: nao_cpg.walk([0.3] * 3), "11 genes"),
        (lambda: nao_cpg.walk(None, WalkSpec(seconds=float("nan"))), "seconds"),
        (lambda: nao_cpg.walk(None, WalkSpec(seconds=0.0)), "seconds"),
        (lambda: nao_cpg.walk(None, WalkSpec(seconds=1e6)), "seconds"),
        (lambda: nao_cpg.walk(None, WalkSpec(physics=Physics(dt=0.1))), "dt"),
        (lambda: nao_cpg.walk(None, WalkSpec(physics=Physics(dt=float("inf")))), "dt"),
        (lambda: nao_cpg.walk(None, WalkSpec(seconds=3000.0, physics=Physics(dt=0.001))),
         "steps a walk may record"),
        (lambda: nao_cpg.walk(None, WalkSpec(ground=RandomCourse(obstacles=-1))), "-1"),
        (lambda: nao_cpg.walk(None, WalkSpec(pushes=[Push(1.0, (np.nan, 0.0, 0.0))])), "impulse_n_s"),
        (lambda: nao_cpg.walk(None, WalkSpec(pushes=[Push(1.0, (1.0, 0.0, 0.0), -2.0)])),
         "push duration_s"),
        (lambda: nao_cpg.walk(None, WalkSpec(feedback=Feedback(pose_reference_s=-1.0))),
         "pose_reference_s"),
        (lambda: nao_cpg.walk(None, '{"version": 1, "walk": {"secnds": 3}}'), "secnds"),
        (lambda: nao_cpg.Pilot(None, Feedback(gyro=-0.1)), "k_g"),
        (lambda: nao_cpg.walk_fitness(np.zeros((2, 3))), "shape"),
        (lambda: nao_cpg.walk_fitness([TABLE_4], threads=0), "threads"),
        (lambda: nao_cpg.walk_fitness([TABLE_4], Experiment(walk=WalkSpec(seconds=-1.0), search=SearchSpec())),
         "seconds"),
        (lambda: nao_cpg.walk_fitness([TABLE_4], Experiment()), "no search"),
        (lambda: ga.run_walk(search(population=1)), "at least 2 individuals"),
        (lambda: ga.run_walk(search(population=10**9)), "population"),
        (lambda: ga.run_walk(Experiment(walk=WalkSpec(seconds=float("inf")), search=SearchSpec())),
         "seconds"),
        (lambda: ga.run_walk(search(mutation=GaussianMutation(float("nan")))), "sigma"),
    ],
)
def test_walk_bad_values_raise_invalid_parameter_error(call: object, match: str) -> None:
    with pytest.raises(nao_cpg.InvalidParameterError, match=match) as e:
        call()  # type: ignore[operator]
    assert isinstance(e.value, ValueError) and isinstance(e.value, nao_cpg.NaoCpgError)


def test_missing_and_unreadable_files(tmp_path: pathlib.Path) -> None:
    missing = tmp_path / "missing.urdf"
    for call in (
        lambda: nao_cpg.walk(urdf=missing),
        lambda: nao_cpg.walk_fitness([TABLE_4], urdf=missing),
        lambda: ga.run_walk(SMALL, urdf=missing),
    ):
        with pytest.raises(nao_cpg.InputFileNotFoundError, match="No such file") as e:
            call()
        assert isinstance(e.value, FileNotFoundError) and isinstance(e.value, nao_cpg.NaoCpgError)
        assert e.value.errno == errno.ENOENT and e.value.filename == str(missing)
    # A folder is not a file: an InputFileError, an OSError but not "not found".
    with pytest.raises(nao_cpg.InputFileError) as d:
        nao_cpg.walk(urdf=tmp_path)
    assert isinstance(d.value, OSError) and not isinstance(d.value, FileNotFoundError)
    assert d.value.errno == errno.EISDIR


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("<robot name='x'><link name='a'/><joint", "cannot parse the URDF"),
        ("not xml at all", "cannot parse the URDF"),
        (
            "<robot name='x'><link name='a'><inertial><mass value='1'/><inertia ixx='1' iyy='1'"
            " izz='1' ixy='0' ixz='0' iyz='0'/></inertial></link></robot>",
            "LShoulderPitch",
        ),
        (b"\xff\xfe not text", "not UTF-8"),
    ],
)
def test_bad_urdf_raises_robot_model_error(tmp_path: pathlib.Path, text: str | bytes, match: str) -> None:
    path = tmp_path / "robot.urdf"
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_text(text)
    with pytest.raises(nao_cpg.RobotModelError, match=match) as e:
        nao_cpg.walk(None, WalkSpec(seconds=0.1), urdf=path)
    assert e.value.path == str(path)
    assert isinstance(e.value, ValueError) and isinstance(e.value, nao_cpg.InvalidParameterError)
    with pytest.raises(nao_cpg.RobotModelError, match=match):
        ga.run_walk(SMALL, urdf=path)
    # A built-in NAO whose URDF lost a joint it walks with.
    broken = nao_cpg.nao_urdf().replace('name="LKneePitch"', 'name="LKnee"')
    path.write_text(broken)
    with pytest.raises(nao_cpg.RobotModelError, match="LKneePitch"):
        nao_cpg.walk(None, WalkSpec(seconds=0.1), urdf=path)


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("{ obstacles", "cannot parse the terrain"),
        ('{"obstacles": [{"shape": "square", "x": 0.3, "height": 0.01}]}', "square"),
        ('{"obstacles": [{"shape": "round", "x": 0.3, "height": -1}]}', "obstacle 0: `height`"),
    ],
)
def test_bad_terrain_raises_terrain_error(tmp_path: pathlib.Path, text: str, match: str) -> None:
    path = tmp_path / "course.json"
    path.write_text(text)
    with pytest.raises(nao_cpg.TerrainError, match=match) as e:
        Course.from_file(path)
    assert e.value.path == str(path) and isinstance(e.value, ValueError)


def test_walk_checkpoints(tmp_path: pathlib.Path) -> None:
    with pytest.raises(nao_cpg.CheckpointError, match="no .*evolve.json"):
        ga.resume_walk(tmp_path / "missing")
    (tmp_path / "evolve.json").write_text('{"version": 1}')
    with pytest.raises(nao_cpg.CheckpointError, match="describes no search"):
        ga.resume_walk(tmp_path)
    (tmp_path / "evolve.json").write_text(SMALL.to_json())
    with pytest.raises(nao_cpg.CheckpointError, match="cannot read"):
        ga.resume_walk(tmp_path)
    (tmp_path / "checkpoint.json").write_text("{ not json")
    with pytest.raises(nao_cpg.CheckpointError, match="corrupt"):
        ga.resume_walk(tmp_path)
    # A Python fitness's checkpoint is another run.
    ga.run(fitness, nao_cpg.CpgParams.bounds(), population=4, generations=1, checkpoint_dir=tmp_path / "py")
    (tmp_path / "py" / "evolve.json").write_text(SMALL.to_json())
    with pytest.raises(nao_cpg.CheckpointError, match="another run"):
        ga.resume_walk(tmp_path / "py")
