"""The installed package imports, exposes its API under clean names, and
ships its stubs and py.typed marker."""

import pathlib

import nao_cpg
from nao_cpg import ga


def test_public_names_resolve() -> None:
    for name in nao_cpg.__all__:
        assert getattr(nao_cpg, name) is not None, name
    for name in ga.__all__:
        assert getattr(ga, name) is not None, name
    assert nao_cpg.Network.__name__ == "Network"
    assert nao_cpg.Network.__module__ == "nao_cpg"


def test_stubs_and_marker_are_installed() -> None:
    root = pathlib.Path(nao_cpg.__file__).parent
    assert (root / "py.typed").is_file()
    stub = (root / "_nao_cpg.pyi").read_text()
    assert "class Network" in stub and "def ga_run(" in stub


def test_exception_hierarchy() -> None:
    assert issubclass(nao_cpg.InvalidParameterError, nao_cpg.NaoCpgError)
    assert issubclass(nao_cpg.InvalidParameterError, ValueError)
    assert issubclass(nao_cpg.GeneError, nao_cpg.InvalidParameterError)
    assert issubclass(nao_cpg.NoOscillationError, nao_cpg.InvalidParameterError)
    assert issubclass(nao_cpg.CheckpointError, nao_cpg.NaoCpgError)
    assert issubclass(nao_cpg.FitnessError, nao_cpg.NaoCpgError)
    assert not issubclass(nao_cpg.CheckpointError, ValueError)
    for bad_file in (nao_cpg.RobotModelError, nao_cpg.TerrainError):
        assert issubclass(bad_file, nao_cpg.InvalidParameterError)
    assert issubclass(nao_cpg.InputFileError, nao_cpg.NaoCpgError)
    assert issubclass(nao_cpg.InputFileError, OSError)
    assert not issubclass(nao_cpg.InputFileError, ValueError)
    assert issubclass(nao_cpg.InputFileNotFoundError, nao_cpg.InputFileError)
    assert issubclass(nao_cpg.InputFileNotFoundError, FileNotFoundError)


def test_names_lists() -> None:
    assert len(nao_cpg.JOINT_NAMES) == 24 and "LHipPitch" in nao_cpg.JOINT_NAMES
    assert nao_cpg.GENE_NAMES[0] == "kf" and len(nao_cpg.GENE_NAMES) == 11
