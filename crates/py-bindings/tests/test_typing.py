"""The shipped stubs type a real use of the package under `mypy --strict`,
reject misuse, and match the native module (`mypy.stubtest`)."""

import pathlib
import subprocess
import sys

import pytest

HERE = pathlib.Path(__file__).parent / "typing"


def mypy(path: pathlib.Path) -> subprocess.CompletedProcess[str]:
    pytest.importorskip("mypy")
    return subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--no-incremental", str(path)],
        capture_output=True,
        text=True,
        cwd=HERE,
    )


def test_typed_usage_passes_mypy_strict() -> None:
    r = mypy(HERE / "usage.py")
    assert r.returncode == 0, r.stdout + r.stderr


def test_misuse_is_rejected() -> None:
    r = mypy(HERE / "misuse.py")
    assert r.returncode == 1, r.stdout + r.stderr
    # One error per line of misuse.
    for line in (6, 7, 8, 9, 10, 11):
        assert f"misuse.py:{line}:" in r.stdout, r.stdout


def test_stubs_match_the_native_module() -> None:
    pytest.importorskip("mypy")
    r = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "nao_cpg._nao_cpg"],
        capture_output=True,
        text=True,
        cwd=HERE,
    )
    assert r.returncode == 0, r.stdout + r.stderr
