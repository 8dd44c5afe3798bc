"""The experiment spec as typed classes: what a walk is and what a search is.

They mirror ``nao_walk::spec`` field for field and serialise to the same versioned JSON that
``nao-cpg evolve --spec``, gait files and run folders (``evolve.json``) hold; the Rust side
checks every setting (:func:`check`). A field left at its default is the paper's choice::

    from nao_cpg.spec import Experiment, Feedback, WalkSpec
    spec = Experiment(walk=WalkSpec(seconds=8.0, feedback=Feedback(gyro=0.06)))
    nao_cpg.walk("gaits/gyro-gait.json", spec=spec.walk)
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass, field
from typing import Any, Literal, Union

from ._nao_cpg import spec_canonical

VERSION = 1
"""The spec format's version."""

ResetMethod = Literal["hold", "jump"]
Robust = Literal["mean", "worst"]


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

    seed: int = 0
    obstacles: int = 8
    max_height_m: float = 0.012
    length_m: float = 2.0


@dataclass
class Flat:
    """Flat ground, the paper's."""


@dataclass
class Course:
    """Given obstacles, as nao-sim's terrain JSON has them."""

    obstacles: list[dict[str, Any]] = field(default_factory=list)


Ground = Union[Flat, Course, RandomCourse]


@dataclass
class Physics:
    """The simulation's numerical and servo settings."""

    dt: float = 0.002
    control_period_s: float = 0.01
    substeps: int = 1
    pgs_iterations: int = 4
    stabilization_iterations: int = 0
    motor_stiffness: float = 60.0
    motor_damping: float = 0.6
    speed_limited: bool = True
    armature: float = 0.0
    friction: float = 1.0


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
        """This walk as a checked spec's JSON (what ``nao_cpg.walk(spec=...)`` reads)."""
        return Experiment(walk=self).to_json()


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


@dataclass
class GaSettings:
    """The genetic algorithm's settings (``ga::GaConfig``); operators by name."""

    population: int = 200
    generations: int = 50
    crossover_probability: float = 0.8
    mutation_probability: float = 0.1
    elites: int = 1
    crossover: Literal["blend", "arithmetic", "uniform", "single_point"] = "blend"
    blend_alpha: float = 0.5
    mutation: Literal["uniform", "gaussian"] = "uniform"
    mutation_sigma: float = 0.1
    negative_fitness: Literal["clamp", "shift"] = "clamp"
    convergence_epsilon: float = 0.01
    convergence_window: int = 25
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
        """The spec's JSON object."""
        out: dict[str, Any] = {"version": VERSION, "walk": _walk_dict(self.walk)}
        if self.search is not None:
            out["search"] = _search_dict(self.search)
        return out

    def to_json(self) -> str:
        """The spec as JSON, checked by the Rust side (a bad setting raises ``InvalidInputError``)."""
        return check(json.dumps(self.to_dict()))

    @staticmethod
    def from_json(text: str) -> Experiment:
        """Reads a spec (checked first), e.g. a run's ``evolve.json``."""
        d = json.loads(check(text))
        walk = _walk_of(d.get("walk", {}))
        search = _search_of(d["search"]) if "search" in d else None
        return Experiment(walk=walk, search=search)


def check(text: str) -> str:
    """The canonical form of a spec's JSON (every default written out); raises
    ``InvalidInputError`` naming the first bad field."""
    return spec_canonical(text)


def _walk_dict(w: WalkSpec) -> dict[str, Any]:
    d = dataclasses.asdict(w)
    g = w.ground
    if isinstance(g, Flat):
        d["ground"] = {"kind": "flat"}
    elif isinstance(g, Course):
        d["ground"] = {"kind": "course", "obstacles": g.obstacles}
    else:
        d["ground"] = {"kind": "random", **dataclasses.asdict(g)}
    d["pushes"] = [
        {"at_s": p.at_s, "impulse_n_s": list(p.impulse_n_s), "duration_s": p.duration_s}
        for p in w.pushes
    ]
    return d


def _search_dict(s: SearchSpec) -> dict[str, Any]:
    g = s.ga
    crossover: dict[str, Any] = {"kind": g.crossover}
    if g.crossover == "blend":
        crossover["alpha"] = g.blend_alpha
    mutation: dict[str, Any] = {"kind": g.mutation}
    if g.mutation == "gaussian":
        mutation["sigma"] = g.mutation_sigma
    return {
        "courses": None if s.courses is None else dataclasses.asdict(s.courses),
        "fitness": dataclasses.asdict(s.fitness),
        "ga": {
            "population": g.population,
            "generations": g.generations,
            "crossover_probability": g.crossover_probability,
            "mutation_probability": g.mutation_probability,
            "elites": g.elites,
            "crossover": crossover,
            "mutation": mutation,
            "negative_fitness": g.negative_fitness,
            "convergence": {"epsilon": g.convergence_epsilon, "window": g.convergence_window},
            "seed": g.seed,
        },
    }


def _walk_of(d: dict[str, Any]) -> WalkSpec:
    g = d["ground"]
    ground: Ground
    if g["kind"] == "flat":
        ground = Flat()
    elif g["kind"] == "course":
        ground = Course(obstacles=g["obstacles"])
    else:
        ground = RandomCourse(**{k: v for k, v in g.items() if k != "kind"})
    return WalkSpec(
        seconds=d["seconds"],
        feedback=Feedback(**d["feedback"]),
        ground=ground,
        pushes=[
            Push(p["at_s"], _vector(p["impulse_n_s"]), p.get("duration_s", 0.0))
            for p in d["pushes"]
        ],
        physics=Physics(**d["physics"]),
        cpg_warmup_s=d["cpg_warmup_s"],
        ramp_s=d["ramp_s"],
        stop_on_fall=d["stop_on_fall"],
    )


def _vector(v: list[float]) -> tuple[float, float, float]:
    x, y, z = v
    return (x, y, z)


def _search_of(d: dict[str, Any]) -> SearchSpec:
    c = d.get("courses")
    ga = d["ga"]
    return SearchSpec(
        courses=None if c is None else Courses(c["count"], RandomCourse(**c["course"])),
        fitness=Shaping(**d["fitness"]),
        ga=GaSettings(
            population=ga["population"],
            generations=ga["generations"],
            crossover_probability=ga["crossover_probability"],
            mutation_probability=ga["mutation_probability"],
            elites=ga["elites"],
            crossover=ga["crossover"]["kind"],
            blend_alpha=ga["crossover"].get("alpha", 0.5),
            mutation=ga["mutation"]["kind"],
            mutation_sigma=ga["mutation"].get("sigma", 0.1),
            negative_fitness=ga["negative_fitness"],
            convergence_epsilon=ga["convergence"]["epsilon"],
            convergence_window=ga["convergence"]["window"],
            seed=ga["seed"],
        ),
    )
