"""From a fresh venv: the package's wheel (the one `scripts/python-test`
builds from ./crates/py-bindings, in $NAO_CPG_WHEEL) installs with its
dependencies, imports, reproduces the 2.28 Hz oscillator at kf = 0.2, runs a
walk of the simulated NAO and a tiny GA with the walk fitness."""

import json
import os
import pathlib
import subprocess
import sys
import venv

import pytest

SMOKE = r"""
import json, pathlib, sys
import numpy as np
import nao_cpg
from nao_cpg import ga
from nao_cpg.spec import Experiment, GaSettings, SearchSpec, WalkSpec

osc = nao_cpg.Oscillator(kf=0.2).run(20_000, dt=0.001)
x = osc.output.astype(np.float64)
i = np.nonzero((x[:-1] < 0) & (x[1:] >= 0))[0]
up = osc.t[i] - x[i] / (x[i + 1] - x[i]) * (osc.t[i + 1] - osc.t[i])
walked = nao_cpg.walk(None, WalkSpec(seconds=4.0))
small = SearchSpec(ga=GaSettings(population=6, generations=2, seed=1))
evolved = ga.run_walk(Experiment(walk=WalkSpec(seconds=1.0), search=small), threads=1)
print(json.dumps({
    "module": nao_cpg.__file__,
    "prefix": sys.prefix,
    "frequency": 1.0 / float(np.mean(np.diff(up[5:]))),
    "steps": len(walked),
    "duration_s": walked.duration_s,
    "distance_m": walked.distance_m,
    "torso_path": float(walked.torso[-1, 0] - walked.torso_start[0]),
    "generations": len(evolved.history),
    "best_fitness": evolved.best_fitness,
    "population": evolved.population.shape,
}))
"""


def test_fresh_venv_install_import_oscillate_walk_and_evolve(tmp_path: pathlib.Path) -> None:
    wheel = os.environ.get("NAO_CPG_WHEEL")
    if not wheel:
        pytest.skip("NAO_CPG_WHEEL is not set: run scripts/python-test, which builds the wheel")
    env_dir = tmp_path / "venv"
    venv.create(env_dir, with_pip=True, clear=True)
    python = env_dir / "bin" / "python"
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    install = subprocess.run(
        [str(python), "-m", "pip", "install", "--quiet", wheel],
        capture_output=True,
        text=True,
        env=env,
    )
    assert install.returncode == 0, install.stdout + install.stderr
    # Outside the source tree, so only the installed package can be imported.
    run = subprocess.run(
        [str(python), "-c", SMOKE], capture_output=True, text=True, env=env, cwd=tmp_path
    )
    assert run.returncode == 0, run.stdout + run.stderr
    got = json.loads(run.stdout)
    assert pathlib.Path(got["module"]).is_relative_to(env_dir)
    assert pathlib.Path(got["prefix"]).resolve() == env_dir.resolve() != pathlib.Path(sys.prefix).resolve()
    assert got["frequency"] == pytest.approx(2.28, rel=0.01)
    # A row per 10 ms control period, up to the fall (Table 4's gait falls at 2.9 s).
    assert got["steps"] == round(got["duration_s"] / 0.01) and 0 < got["steps"] <= 400
    assert got["distance_m"] == got["torso_path"]
    assert got["generations"] == 2 and got["population"] == [6, 11]
    assert got["best_fitness"] > 0
