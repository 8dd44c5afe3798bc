"""The experiment spec from Python: typed classes that read and write the same JSON as the
CLI, checked by the Rust side, and a walk given as a spec is the walk given as keywords."""

import json
import pathlib

import pytest

import nao_cpg
from nao_cpg.spec import (
    Courses,
    Experiment,
    Feedback,
    GaSettings,
    RandomCourse,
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
            fitness=Shaping(perturbed_runs=3, robust="worst"),
            ga=GaSettings(population=40, mutation="gaussian", mutation_sigma=0.2),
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
    with pytest.raises(nao_cpg.InvalidParameterError, match="version"):
        check('{"version": 7}')
    with pytest.raises(nao_cpg.InvalidParameterError, match="secnds"):
        check('{"version": 1, "walk": {"secnds": 3}}')


def test_a_walk_given_as_a_spec_is_the_walk_given_as_keywords() -> None:
    gait = str(GAITS / "gyro-gait.json")
    by_spec = nao_cpg.walk(gait, spec=WalkSpec(seconds=4.0, feedback=Feedback(gyro=0.06)))
    by_keywords = nao_cpg.walk(
        gait, seconds=4.0, phase_reset=False, pose_control=False, gyro=0.06
    )
    assert by_spec.distance_m == by_keywords.distance_m
    assert (by_spec.joint_targets == by_keywords.joint_targets).all()
    assert not by_spec.open_loop
    # Both at once is ambiguous: refused.
    with pytest.raises(nao_cpg.InvalidParameterError, match="either"):
        nao_cpg.walk(gait, spec=WalkSpec(), seconds=3.0)
    with pytest.raises(nao_cpg.InvalidParameterError, match="spec"):
        nao_cpg.walk(gait, spec=3)  # type: ignore[arg-type]
