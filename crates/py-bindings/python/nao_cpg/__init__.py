"""nao_cpg: the Central Pattern Generator of Cristiano, Puig and García,
*Locomotion Control of a Biped Robot through a Feedback CPG Network*
(ROBOT 2013), for a NAO humanoid, from Python.

- :class:`OscillatorParams`, :class:`Oscillator`: Matsuoka's oscillator
  (eqs. 1-5, Table 1).
- :class:`CpgParams`: the 11 genes (Table 3 bounds, Table 4 values);
  :class:`Network`: the 13-oscillator network of Fig. 3 and its joint targets.
- :class:`PoseController` (eq. 7), :class:`PhaseResetter` (section 3.1),
  :class:`CpgController`: the closed loop, stepped from sensor arrays.
- :func:`walk`: the CPG walking the simulated NAO (Rapier physics, built from
  URDF) as a :class:`nao_cpg.spec.WalkSpec` describes the walk (feedback,
  ground, pushes, physics); a :class:`WalkResult` with the walk's metrics
  and numpy trajectories.
- :mod:`nao_cpg.spec`: the experiment spec as typed classes (what a walk is,
  what a search is), the JSON of ``nao-cpg`` gait files and run folders.
- :func:`walk_fitness`: the fitness of a population of genes as an
  experiment's search scores it (by default the paper's eq. 6), evaluated in
  parallel in Rust, the GIL released (one call per Ray task);
  :func:`nao_urdf`: the built-in NAO's URDF, to edit and walk with.
- :class:`Pilot`: the walk's controller stepped by hand, to drive another
  physics engine (:mod:`nao_cpg.crosscheck` drives MuJoCo with it);
  :func:`servo_model`, :func:`locked_joints`, :func:`stand_pose`,
  :func:`perturbations`: what that engine needs to build the same robot.
- :mod:`nao_cpg.ga`: the paper's genetic algorithm with a Python fitness, or
  an experiment's search with the built-in walk fitness
  (:func:`nao_cpg.ga.run_walk`).
- :class:`EvolveJob`: ``nao-cpg evolve`` itself (its options, its output
  folder) as ask and tell; :mod:`nao_cpg.evolve` runs it on this machine or
  on a Ray cluster (``python -m nao_cpg.evolve --ray auto ...``), where each
  task rebuilds the job's fitness as an :class:`EvolveFitness`;
  :class:`RobustnessJob` and :mod:`nao_cpg.robustness` do the same for
  ``nao-cpg robustness``'s courses.

Signals are ``float32`` arrays (the values the Rust core computes), times
``float64``; batch runs release the GIL. Every error of the package's own is
a :class:`NaoCpgError`; bad values are also ``ValueError``
(:class:`InvalidParameterError`, :class:`RobotModelError`,
:class:`TerrainError`), unreadable files ``OSError``
(:class:`InputFileError`, :class:`InputFileNotFoundError`, also a
``FileNotFoundError``), wrong types ``TypeError``.
"""

from . import ga, spec
from ._nao_cpg import (
    GENE_NAMES,
    GYRO_LIMIT_RAD,
    INTEGRAL_LIMIT_RAD,
    JOINT_NAMES,
    MAX_SLIP_SHARE,
    MIN_SWING_RATE_HZ,
    MIN_FINE_SHARE,
    CheckpointError,
    ControllerRun,
    CpgController,
    CpgParams,
    EvolveFitness,
    EvolveJob,
    FitnessError,
    GeneError,
    InputFileError,
    InputFileNotFoundError,
    InvalidParameterError,
    NaoCpgError,
    Network,
    NetworkRun,
    NoOscillationError,
    Oscillator,
    OscillatorParams,
    OscillatorRun,
    PhaseResetConfig,
    Pilot,
    PhaseResetter,
    PoseController,
    PoseCorrection,
    ResetStep,
    ResetTriggerConfig,
    RobotModelError,
    RobustnessJob,
    SupportDetector,
    TerrainError,
    WalkResult,
    gait_genes,
    locked_joints,
    nao_urdf,
    perturbations,
    servo_model,
    stand_pose,
    walk,
    walk_fitness,
)

__all__ = [
    "GENE_NAMES",
    "GYRO_LIMIT_RAD",
    "INTEGRAL_LIMIT_RAD",
    "JOINT_NAMES",
    "MAX_SLIP_SHARE",
    "MIN_SWING_RATE_HZ",
    "MIN_FINE_SHARE",
    "CheckpointError",
    "ControllerRun",
    "CpgController",
    "CpgParams",
    "EvolveFitness",
    "EvolveJob",
    "FitnessError",
    "GeneError",
    "InputFileError",
    "InputFileNotFoundError",
    "InvalidParameterError",
    "NaoCpgError",
    "Network",
    "NetworkRun",
    "NoOscillationError",
    "Oscillator",
    "OscillatorParams",
    "OscillatorRun",
    "Pilot",
    "PhaseResetConfig",
    "PhaseResetter",
    "PoseController",
    "PoseCorrection",
    "ResetStep",
    "ResetTriggerConfig",
    "RobotModelError",
    "RobustnessJob",
    "SupportDetector",
    "TerrainError",
    "WalkResult",
    "ga",
    "spec",
    "gait_genes",
    "locked_joints",
    "nao_urdf",
    "perturbations",
    "servo_model",
    "stand_pose",
    "walk",
    "walk_fitness",
]

__version__ = "0.1.0"
