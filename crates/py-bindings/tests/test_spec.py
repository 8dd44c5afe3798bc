"""The experiment spec from Python: typed classes that read and write the same JSON as the
CLI, checked by the Rust side (a field of the wrong type named in a TypeError), the GA's
settings nested as ga::GaConfig's JSON nests them, and a walk given as a spec is the walk
its settings describe."""

import json
import pathlib

import pytest

import nao_cpg
from nao_cpg.spec import (
    Courses,
    Experiment,
    Feedback,
    BlendCrossover,
    Physics,
    Convergence,
    GaSettings,
    GaussianMutation,
    RandomCourse,
    SinglePointCrossover,
    SearchSpec,
    Shaping,
    WalkSpec,
    check,
)

GAITS = pathlib.Path(__file__).parents[3] / "gaits"


def test_a_spec_reads_back_what_it_writes() -> None:
    e = Experiment(
        walk=WalkSpec(seconds=8.0, feedback=Feedback(gyro=0.06), ground=RandomCourse(seed=3)),
        search=SearchSpec(
            courses=Courses(count=2, course=RandomCourse(obstacles=3, length_m=0.8)),
            fitness=Shaping(
                perturbed_runs=3,
                robust="worst",
                friction_spread=0.25,
                slip_penalty=1.0,
                credit="steps",
                keep_pushes=6,
                keep_by="falls",
                keep_fine_dt=0.001,
            ),
            ga=GaSettings(population=40, mutation=GaussianMutation(sigma=0.2)),
        ),
    )
    back = Experiment.from_json(e.to_json())
    assert back == e
    assert Experiment().walk == WalkSpec()


def test_every_shipped_gaits_spec_reads_as_typed_classes() -> None:
    for path in sorted(GAITS.glob("*.json")):
        gait = json.loads(path.read_text())
        if "spec" not in gait:
            continue
        text = json.dumps(gait["spec"])
        typed = Experiment.from_json(text)
        # The typed form writes the same canonical spec the file holds.
        assert check(typed.to_json()) == check(text), path.name


def test_a_bad_setting_is_named() -> None:
    with pytest.raises(nao_cpg.InvalidParameterError, match="seconds"):
        WalkSpec(seconds=-1.0).to_json()
    with pytest.raises(nao_cpg.InvalidParameterError, match="gamma"):
        Experiment(search=SearchSpec(fitness=Shaping(gamma=5000.0))).to_json()
    with pytest.raises(nao_cpg.InvalidParameterError, match="friction_spread"):
        Experiment(search=SearchSpec(fitness=Shaping(friction_spread=0.9))).to_json()
    with pytest.raises(nao_cpg.InvalidParameterError, match="slip_penalty"):
        Experiment(search=SearchSpec(fitness=Shaping(slip_penalty=float("nan")))).to_json()
    with pytest.raises(TypeError, match="fitness.credit must be 'torso' or 'steps'"):
        Experiment(search=SearchSpec(fitness=Shaping(credit="feet"))).to_json()  # type: ignore[arg-type]
    with pytest.raises(nao_cpg.InvalidParameterError, match="keep_by `falls` needs pushed walks"):
        Experiment(search=SearchSpec(fitness=Shaping(keep_by="falls"))).to_json()
    with pytest.raises(nao_cpg.InvalidParameterError, match="keep_by `steps` needs pushed walks"):
        Experiment(search=SearchSpec(fitness=Shaping(keep_by="steps"))).to_json()
    with pytest.raises(nao_cpg.InvalidParameterError, match="keep_fine_dt needs a keep rule"):
        Experiment(search=SearchSpec(fitness=Shaping(keep_pushes=2, keep_fine_dt=0.001))).to_json()
    steps = Shaping(keep_pushes=2, keep_by="steps", keep_fine_dt=0.002)
    with pytest.raises(nao_cpg.InvalidParameterError, match="keep_fine_dt 0.002 s is not finer"):
        Experiment(search=SearchSpec(fitness=steps)).to_json()
    with pytest.raises(nao_cpg.InvalidParameterError, match="select_by `kept` needs keep checks"):
        Experiment(search=SearchSpec(ga=GaSettings(select_by="kept"))).to_json()
    with pytest.raises(nao_cpg.InvalidParameterError, match="contact_frequency_hz"):
        WalkSpec(physics=Physics(contact_frequency_hz=float("nan"))).to_json()
    with pytest.raises(nao_cpg.InvalidParameterError, match="version"):
        check('{"version": 7}')
    with pytest.raises(nao_cpg.InvalidParameterError, match="secnds"):
        check('{"version": 1, "walk": {"secnds": 3}}')


def test_a_walk_describes_itself_as_the_cli_does() -> None:
    assert WalkSpec().describe() == "open loop, flat, dt 2 ms, 1 substep, 4 PGS, 10 ms control"
    closed = WalkSpec(seconds=8.0, feedback=Feedback(phase_reset=True, pose_control=True, ki=0.5,
                                                       pose_reference_s=2.0, gyro=0.06))
    assert closed.describe().startswith(
        "phase reset (hold), pose control K1 = 10, KI = 0.5, pose reference 2 s, gyro 0.06,"
        " flat, 8 s, dt 2 ms")
    rapier = WalkSpec(physics=Physics(contact_frequency_hz=60.0, contact_damping_ratio=10.0))
    assert rapier.describe() == ("open loop, flat, dt 2 ms, 1 substep, 4 PGS, Rapier's own"
                                 " contact (60 Hz, damping ratio 10), 10 ms control")
    other = WalkSpec(physics=Physics(contact_frequency_hz=240.0))
    assert other.describe() == ("open loop, flat, dt 2 ms, 1 substep, 4 PGS, 240 Hz contact"
                                " (damping ratio 1), 10 ms control")


def test_the_ga_settings_nest_as_the_rust_json_does() -> None:
    g = GaSettings(crossover=SinglePointCrossover(), mutation=GaussianMutation(sigma=0.3),
                   convergence=Convergence(epsilon=0.0, window=5))
    d = Experiment(search=SearchSpec(ga=g)).to_dict()["search"]["ga"]
    assert d["crossover"] == {"kind": "single_point"}
    assert d["mutation"] == {"kind": "gaussian", "sigma": 0.3}
    assert d["convergence"] == {"epsilon": 0.0, "window": 5}
    # The canonical form (Rust's) is the same object, and reads back as the same classes.
    canonical = json.loads(check(json.dumps(Experiment(search=SearchSpec(ga=g)).to_dict())))
    assert canonical["search"]["ga"] == d
    assert Experiment.from_json(json.dumps(canonical)).search == SearchSpec(ga=g)
    assert GaSettings().crossover == BlendCrossover(alpha=0.5)


def test_a_field_of_the_wrong_type_is_named() -> None:
    with pytest.raises(TypeError, match=r"walk\.seconds must be float, got str"):
        WalkSpec(seconds="long").to_json()  # type: ignore[arg-type]
    with pytest.raises(TypeError, match=r"search\.ga\.crossover must be BlendCrossover"):
        Experiment(search=SearchSpec(ga=GaSettings(crossover="blend"))).to_json()  # type: ignore[arg-type]
    with pytest.raises(TypeError, match=r"walk\.ground must be Flat or Course or RandomCourse"):
        WalkSpec(ground=3).to_json()  # type: ignore[arg-type]
    with pytest.raises(nao_cpg.InvalidParameterError, match=r"feedback\.gyro must be finite"):
        WalkSpec(feedback=Feedback(gyro=float("nan"))).to_json()


def test_a_walk_given_as_a_spec_is_the_walk_its_settings_describe() -> None:
    gait = str(GAITS / "step-credit-gait.json")
    spec = WalkSpec(seconds=4.0, feedback=Feedback(gyro=0.06))
    by_spec = nao_cpg.walk(gait, spec)
    by_text = nao_cpg.walk(gait, spec.to_json())
    assert by_spec.distance_m == by_text.distance_m
    assert (by_spec.joint_targets == by_text.joint_targets).all()
    assert not by_spec.open_loop and len(by_spec) == 400
    with pytest.raises(TypeError, match="spec must be a nao_cpg.spec.WalkSpec"):
        nao_cpg.walk(gait, 3)  # type: ignore[arg-type]
    with pytest.raises(nao_cpg.InvalidParameterError, match="spec"):
        nao_cpg.walk(gait, "{not json")
