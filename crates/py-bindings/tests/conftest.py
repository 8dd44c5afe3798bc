"""Shared helpers for the nao_cpg tests."""

import importlib
import importlib.util
import os
import pathlib
import signal
import subprocess
import time
from collections.abc import Iterator
from types import ModuleType

import numpy as np
import numpy.typing as npt
import pytest


def upward_crossings(t: npt.NDArray[np.float64], x: npt.NDArray[np.floating]) -> npt.NDArray[np.float64]:
    """Times where x crosses zero upwards, linearly interpolated."""
    x = x.astype(np.float64)
    i = np.nonzero((x[:-1] < 0) & (x[1:] >= 0))[0]
    frac = -x[i] / (x[i + 1] - x[i])
    return t[i] + frac * (t[i + 1] - t[i])


@pytest.fixture(scope="session")
def ray_cluster() -> Iterator[ModuleType]:
    """Ray, with a local two-CPU cluster started once for the session (the
    test is skipped where ray is not installed, and fails then with
    NAO_CPG_REQUIRE_TOOLS=1)."""
    if os.environ.get("NAO_CPG_REQUIRE_TOOLS") == "1":
        ray = importlib.import_module("ray")
    else:
        ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, configure_logging=False)
    try:
        yield ray
    finally:
        ray.shutdown()


@pytest.fixture(scope="session")
def nao_cpg_command() -> pathlib.Path:
    """The `nao-cpg` binary `cargo test` built (scripts/test runs it before these tests), or
    $NAO_CPG_COMMAND; skipped where there is none, failed then with NAO_CPG_REQUIRE_TOOLS=1."""
    if (named := os.environ.get("NAO_CPG_COMMAND")) is not None:
        return pathlib.Path(named)
    root = pathlib.Path(__file__).resolve().parents[3]
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", root / "target"))
    for profile in ["release-tests", "release", "debug"]:
        if (binary := target / profile / "nao-cpg").is_file():
            return binary
    problem = f"no nao-cpg binary in {target}: build it with `cargo build --release`"
    if os.environ.get("NAO_CPG_REQUIRE_TOOLS") == "1":
        pytest.fail(problem)
    pytest.skip(problem)


def kill_one_ray_worker(driver: "subprocess.Popen[str]", task: str, timeout_s: float = 300.0) -> int:
    """SIGKILLs the first Ray worker seen running `task` (a worker is titled ``ray::<task>``
    while it runs one) while `driver` runs; returns how many were killed (0 or 1)."""
    deadline = time.monotonic() + timeout_s
    while driver.poll() is None and time.monotonic() < deadline:
        ps = subprocess.run(["pgrep", "-f", f"ray::{task}"], capture_output=True, text=True)
        pids = [int(pid) for pid in ps.stdout.split()]
        if pids:
            os.kill(pids[0], signal.SIGKILL)
            return 1
        time.sleep(0.01)
    return 0


def load_example(name: str) -> ModuleType:
    """The module `examples/<name>.py`."""
    path = pathlib.Path(__file__).parent.parent / "examples" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(name, path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture
def sigint_raises() -> Iterator[None]:
    """Python's own SIGINT handler (KeyboardInterrupt) for the test.

    Python installs it only if SIGINT was not ignored when the interpreter
    started, and a shell without job control starts background commands
    with SIGINT ignored: there `_thread.interrupt_main()` does nothing and a
    Ctrl-C test would fail for a reason that is not the code's."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
