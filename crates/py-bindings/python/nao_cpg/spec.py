"""The experiment spec as typed classes: what a walk is and what a search is.

They mirror ``nao_walk::spec`` field for field and serialise to the same versioned JSON that
``nao-cpg evolve --spec``, gait files and run folders (``evolve.json``) hold; the Rust side
checks every setting (:func:`check`). A field left at its default is the paper's choice::

    from nao_cpg.spec import Experiment, Feedback, SearchSpec, WalkSpec
    spec = Experiment(walk=WalkSpec(seconds=8.0, feedback=Feedback(gyro=0.06)))
    nao_cpg.walk("gaits/gyro-gait.json", spec.walk)
    nao_cpg.ga.run_walk(Experiment(search=SearchSpec()))   # the paper's search

A field of the wrong type is a ``TypeError`` naming it (``WalkSpec.seconds must be a float,
got str``), raised when the spec is written.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import types
import typing
from dataclasses import dataclass, field
from collections.abc import Sequence
from typing import Any, ClassVar, Literal, Union

from ._nao_cpg import (
    CpgParams,
    InvalidParameterError,
    TerrainError,
    replay_spec,
    spec_canonical,
    spec_describe,
)

VERSION = 1
"""The spec format's version."""

ResetMethod = Literal["hold", "jump"]
Robust = Literal["mean", "worst"]
Credit = Literal["torso", "steps"]
KeepBy = Literal["score", "falls", "steps"]


@dataclass
class Feedback:
    """The feedback around the CPG; all off (the default) is the paper's open-loop evaluation."""

    phase_reset: bool = False
    reset_method: ResetMethod = "hold"
    pose_control: bool = False
    k1: float = 10.0
    """Eq. 7's K1, rad of BIAS1 per rad of trunk pitch."""
    ki: float = 0.0
    """An integral term's gain, 1/s (0: eq. 7 as published)."""
    pose_reference_s: float = 0.0
    pitch_filter_s: float = 0.5
    gyro: float = 0.0
    """The gyro feedback's K_G, s (0: off)."""

    @staticmethod
    def paper() -> Feedback:
        """Phase resetting by holding, and eq. 7 with K1 = 10."""
        return Feedback(phase_reset=True, pose_control=True)


@dataclass
class RandomCourse:
    """A seeded random obstacle course."""

    KIND: ClassVar[str] = "random"
    seed: int = 0
    obstacles: int = 8
    max_height_m: float = 0.012
    length_m: float = 2.0


@dataclass
class Flat:
    """Flat ground, the paper's."""

    KIND: ClassVar[str] = "flat"


@dataclass
class Course:
    """Given obstacles, as nao-sim's terrain JSON has them."""

    KIND: ClassVar[str] = "course"
    obstacles: list[dict[str, Any]] = field(default_factory=list)

    @staticmethod
    def from_file(path: str | os.PathLike[str]) -> Course:
        """The course of a terrain file (nao-sim's JSON, ``{"obstacles": [...]}``), checked: a
        :class:`nao_cpg.TerrainError` (its ``path`` the file) names what is wrong."""

        def bad(why: str) -> TerrainError:
            e = TerrainError(f"terrain {os.fspath(path)}: {why}")
            e.path = os.fspath(path)
            return e

        with open(path, encoding="utf-8") as f:
            text = f.read()
        try:
            doc = json.loads(text)
        except ValueError as e:
            raise bad(f"cannot parse the terrain: {e}") from None
        if not isinstance(doc, dict) or not isinstance(doc.get("obstacles"), list):
            raise bad('cannot parse the terrain: no "obstacles" list')
        course = Course(obstacles=doc["obstacles"])
        try:
            WalkSpec(ground=course).to_json()
        except InvalidParameterError as e:
            raise bad(str(e)) from None
        return course


Ground = Union[Flat, Course, RandomCourse]


@dataclass
class Physics:
    """The simulation's numerical and servo settings."""

    dt: float = 0.002
    control_period_s: float = 0.01
    substeps: int = 1
    pgs_iterations: int = 4
    stabilization_iterations: int = 0
    friction_in_bias_pass: bool = True
    motor_stiffness: float = 60.0
    motor_damping: float = 0.6
    speed_limited: bool = True
    armature: float = 0.0
    friction: float = 1.0
    contact_frequency_hz: float = 160.0
    contact_damping_ratio: float = 1.0


@dataclass
class Push:
    """An impulse on the torso (N s, world frame) at ``at_s``, spread over ``duration_s``."""

    at_s: float
    impulse_n_s: tuple[float, float, float]
    duration_s: float = 0.0


@dataclass
class WalkSpec:
    """One walk, all of it but the genes."""

    seconds: float = 16.0
    feedback: Feedback = field(default_factory=Feedback)
    ground: Ground = field(default_factory=Flat)
    pushes: list[Push] = field(default_factory=list)
    physics: Physics = field(default_factory=Physics)
    cpg_warmup_s: float = 3.0
    ramp_s: float = 1.0
    stop_on_fall: bool = True

    def to_json(self) -> str:
        """This walk as a checked spec's JSON (what ``nao_cpg.walk(params, spec)`` reads)."""
        return Experiment(walk=self).to_json()

    def describe(self) -> str:
        """This walk in a line, as ``nao-cpg gaits`` writes it: ``gyro 0.06, flat, dt 2 ms,
        1 substep, 4 PGS, 10 ms control``."""
        return spec_describe(self.to_json())


@dataclass
class Courses:
    """``count`` random courses, course i of seed ``course.seed + i``."""

    count: int = 1
    course: RandomCourse = field(default_factory=RandomCourse)


@dataclass
class Shaping:
    """How a walk's metrics become a score: eq. 6 and what the project adds."""

    fall_credit: float = 0.0
    clearance_m: float = 0.0
    gamma: float = 100.0
    traverse_bonus: float = 0.0
    perturbed_runs: int = 1
    robust: Robust = "mean"
    friction_spread: float = 0.0
    slip_penalty: float = 0.0
    #: The distance eq. 6 credits: the torso's, or no more than the feet's swing advance.
    credit: Credit = "torso"
    #: Pushed walks (0 to 50) that the elites and the reported best must also stand: they are
    #: ranked by the worst of eq. 6 over their nominal walk and pushed runs 1 to N.
    keep_pushes: int = 0
    #: What each of those pushed walks must do: score (the worst eq. 6 ranks the kept), or
    #: only not fall ("falls": the nominal score ranks them; needs ``keep_pushes`` > 0), or
    #: step ("steps": as "falls", and the nominal walk and each pushed one must step:
    #: ``MIN_SWING_RATE_HZ`` swings per second or more, forward slip at most ``MAX_SLIP_SHARE``
    #: of its distance).
    keep_by: KeepBy = "score"
    #: A finer physics step, s, at which a "falls" or "steps" check walks the nominal and
    #: pushed walks again: each must hold there too and go at least ``MIN_FINE_SHARE`` of the
    #: nominal walk's distance (0: no second step).
    keep_fine_dt: float = 0.0


@dataclass
class BlendCrossover:
    """Blend crossover BLX-α (the default): each child gene drawn from the parents' interval
    widened by ``alpha`` times its length on both sides."""

    KIND: ClassVar[str] = "blend"
    alpha: float = 0.5


@dataclass
class ArithmeticCrossover:
    """Whole arithmetic crossover: children ``λa + (1-λ)b`` and ``(1-λ)a + λb``."""

    KIND: ClassVar[str] = "arithmetic"


@dataclass
class UniformCrossover:
    """Each gene swapped between the children with probability ½."""

    KIND: ClassVar[str] = "uniform"


@dataclass
class SinglePointCrossover:
    """The tails after a random cut swapped."""

    KIND: ClassVar[str] = "single_point"


Crossover = Union[BlendCrossover, ArithmeticCrossover, UniformCrossover, SinglePointCrossover]


@dataclass
class UniformMutation:
    """A mutated gene redrawn uniformly within its bounds (the default)."""

    KIND: ClassVar[str] = "uniform"


@dataclass
class GaussianMutation:
    """A normal deviate of ``sigma`` times the gene's range added, then clipped."""

    KIND: ClassVar[str] = "gaussian"
    sigma: float = 0.1


Mutation = Union[UniformMutation, GaussianMutation]


@dataclass
class Convergence:
    """Early stopping: the best fitness of the last ``window`` generations spans less than
    ``epsilon`` (0: never) and is positive."""

    epsilon: float = 0.01
    window: int = 25


@dataclass
class GaSettings:
    """The genetic algorithm's settings, ``ga::GaConfig`` field for field."""

    population: int = 200
    generations: int = 50
    crossover_probability: float = 0.8
    mutation_probability: float = 0.1
    elites: int = 1
    crossover: Crossover = field(default_factory=BlendCrossover)
    mutation: Mutation = field(default_factory=UniformMutation)
    negative_fitness: Literal["clamp", "shift"] = "clamp"
    select_by: Literal["fitness", "kept"] = "fitness"
    convergence: Convergence = field(default_factory=Convergence)
    seed: int = 0


@dataclass
class SearchSpec:
    """A search over the CPG's genes."""

    courses: Courses | None = None
    fitness: Shaping = field(default_factory=Shaping)
    ga: GaSettings = field(default_factory=GaSettings)


@dataclass
class Experiment:
    """A walk, and the search it is part of if it is one."""

    walk: WalkSpec = field(default_factory=WalkSpec)
    search: SearchSpec | None = None

    def to_dict(self) -> dict[str, Any]:
        """The spec's JSON object; a field of the wrong type is a ``TypeError`` naming it."""
        _check_types(self, "Experiment")
        out: dict[str, Any] = {"version": VERSION, "walk": _plain(self.walk)}
        if self.search is not None:
            out["search"] = _plain(self.search)
        return out

    def to_json(self) -> str:
        """The spec as JSON, checked by the Rust side (a bad setting raises ``InvalidParameterError``)."""
        return check(json.dumps(self.to_dict()))

    @staticmethod
    def from_json(text: str) -> Experiment:
        """Reads a spec (checked first), e.g. a run's ``evolve.json``."""
        d = json.loads(check(text))
        walk = _read(WalkSpec, d.get("walk", {}))
        search = _read(SearchSpec, d["search"]) if "search" in d else None
        return Experiment(walk=walk, search=search)


def replay(params: CpgParams | Sequence[float] | str | os.PathLike[str] | None = None) -> WalkSpec:
    """The walk a gait replays, what ``nao_cpg.walk(params)`` and ``nao-cpg walk --params``
    walk without a spec: a gait file's own, and for bare genes (Table 4 for ``None``) the
    paper's feedback for 16 s on flat ground. Edit it and pass it on::

        spec = replay("gaits/gyro-gait.json")
        spec.seconds = 30.0
        nao_cpg.walk("gaits/gyro-gait.json", spec)
    """
    return Experiment.from_json(replay_spec(params)).walk


def check(text: str) -> str:
    """The canonical form of a spec's JSON (every default written out); raises
    ``InvalidParameterError`` naming the first bad field."""
    return spec_canonical(text)


def _plain(value: Any, tp: Any = None) -> Any:
    """``value`` (of type ``tp``) as the spec's JSON has it: a dataclass as an object, with its
    ``kind`` where it is a variant of a tagged union (a ground, a GA operator); a tuple as a
    list."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        hints = _hints(type(value))
        out = {f.name: _plain(getattr(value, f.name), hints[f.name])
               for f in dataclasses.fields(value)}
        tagged = typing.get_origin(tp) in (Union, types.UnionType) and any(
            hasattr(a, "KIND") for a in typing.get_args(tp)
        )
        return {"kind": getattr(type(value), "KIND"), **out} if tagged else out
    if isinstance(value, (list, tuple)):
        args = typing.get_args(tp)
        return [_plain(v, args[0] if len(args) == 1 else None) for v in value]
    return value


def _hints(cls: type) -> dict[str, Any]:
    return typing.get_type_hints(cls)


def _read(tp: Any, value: Any) -> Any:
    """The typed form of ``value``, checked JSON of type ``tp``."""
    origin = typing.get_origin(tp)
    if origin in (Union, types.UnionType):
        options = [a for a in typing.get_args(tp) if a is not type(None)]
        if value is None:
            return None
        if isinstance(value, dict) and "kind" in value:
            for option in options:
                if getattr(option, "KIND", None) == value["kind"]:
                    return _read(option, {k: v for k, v in value.items() if k != "kind"})
        return _read(options[0], value)
    if dataclasses.is_dataclass(tp) and isinstance(tp, type):
        hints = _hints(tp)
        return tp(**{k: _read(hints[k], v) for k, v in value.items() if k != "kind"})
    if origin is tuple:
        return tuple(value)
    if origin is list:
        (item,) = typing.get_args(tp)
        return [_read(item, v) for v in value]
    return value


def _describe(tp: Any) -> str:
    origin = typing.get_origin(tp)
    if origin in (Union, types.UnionType):
        return " or ".join(_describe(a) for a in typing.get_args(tp))
    if origin is Literal:
        return " or ".join(repr(a) for a in typing.get_args(tp))
    if tp is type(None):
        return "None"
    if origin is not None:
        return str(tp).replace("typing.", "")
    return getattr(tp, "__name__", str(tp))


def _fits(tp: Any, value: Any, where: str) -> bool:
    """Whether ``value`` is of type ``tp``; a nested dataclass is checked field by field (its
    own error then names the field)."""
    origin = typing.get_origin(tp)
    if tp is Any:
        return True
    if tp is type(None):
        return value is None
    if origin in (Union, types.UnionType):
        for option in typing.get_args(tp):
            if isinstance(option, type) and dataclasses.is_dataclass(option) \
                    and isinstance(value, option):
                _check_types(value, where)
                return True
            if not dataclasses.is_dataclass(option) and _fits(option, value, where):
                return True
        return False
    if origin is Literal:
        return value in typing.get_args(tp)
    if dataclasses.is_dataclass(tp) and isinstance(tp, type):
        if not isinstance(value, tp):
            return False
        _check_types(value, where)
        return True
    if origin is list:
        (item,) = typing.get_args(tp)
        return isinstance(value, list) and all(
            _fits(item, v, f"{where}[{i}]") for i, v in enumerate(value)
        )
    if origin is tuple:
        items = typing.get_args(tp)
        return (isinstance(value, (tuple, list)) and len(value) == len(items)
                and all(_fits(t, v, where) for t, v in zip(items, value)))
    if origin is dict:
        return isinstance(value, dict)
    if tp is float:
        if not isinstance(value, (int, float)) or isinstance(value, bool):
            return False
        if not math.isfinite(value):
            # JSON holds no NaN or infinity: named here, not as a syntax error in Rust.
            raise InvalidParameterError(f"{where} must be finite, got {value}")
        return True
    if tp is int:
        return isinstance(value, int) and not isinstance(value, bool)
    return isinstance(value, tp)


def _check_types(obj: Any, where: str) -> None:
    """A ``TypeError`` naming the first field of ``obj`` (a spec dataclass, ``where``) whose
    value is not of its declared type."""
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        name = f"{where}.{f.name}"
        if not _fits(_hints(type(obj))[f.name], value, name):
            raise TypeError(
                f"{name} must be {_describe(_hints(type(obj))[f.name])}, "
                f"got {type(value).__name__} {value!r}"
            )
