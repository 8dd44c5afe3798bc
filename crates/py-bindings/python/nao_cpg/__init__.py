"""nao_cpg: the Central Pattern Generator of Cristiano, Puig and García,
*Locomotion Control of a Biped Robot through a Feedback CPG Network*
(ROBOT 2013), for a NAO humanoid, from Python.

- :class:`OscillatorParams`, :class:`Oscillator`: Matsuoka's oscillator
  (eqs. 1-5, Table 1).
- :class:`CpgParams`: the 11 genes (Table 3 bounds, Table 4 values);
  :class:`Network`: the 13-oscillator network of Fig. 3 and its joint targets.
- :class:`PoseController` (eq. 7), :class:`PhaseResetter` (section 3.1),
  :class:`CpgController`: the closed loop, stepped from sensor arrays.
- :mod:`nao_cpg.ga`: the paper's genetic algorithm with a Python fitness.

Signals are ``float32`` arrays (the values the Rust core computes), times
``float64``; batch runs release the GIL. Every error of the package's own is
a :class:`NaoCpgError`; bad values are also ``ValueError``
(:class:`InvalidParameterError`), wrong types ``TypeError``.
"""

from . import ga
from ._nao_cpg import (
    GENE_NAMES,
    JOINT_NAMES,
    CheckpointError,
    ControllerRun,
    CpgController,
    CpgParams,
    FitnessError,
    GeneError,
    InvalidParameterError,
    NaoCpgError,
    Network,
    NetworkRun,
    NoOscillationError,
    Oscillator,
    OscillatorParams,
    OscillatorRun,
    PhaseResetConfig,
    PhaseResetter,
    PoseController,
    PoseCorrection,
    ResetStep,
    ResetTriggerConfig,
    SupportDetector,
)

__all__ = [
    "GENE_NAMES",
    "JOINT_NAMES",
    "CheckpointError",
    "ControllerRun",
    "CpgController",
    "CpgParams",
    "FitnessError",
    "GeneError",
    "InvalidParameterError",
    "NaoCpgError",
    "Network",
    "NetworkRun",
    "NoOscillationError",
    "Oscillator",
    "OscillatorParams",
    "OscillatorRun",
    "PhaseResetConfig",
    "PhaseResetter",
    "PoseController",
    "PoseCorrection",
    "ResetStep",
    "ResetTriggerConfig",
    "SupportDetector",
    "ga",
]

__version__ = "0.1.0"
