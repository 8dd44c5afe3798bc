"""Typed use of nao_cpg, checked with `mypy --strict` against the installed
package's stubs (tests/test_typing.py and scripts/python-test)."""

import numpy as np
import numpy.typing as npt

import nao_cpg
from nao_cpg import ga


def fitness(genes: npt.NDArray[np.float64], seed: int) -> float:
    params = nao_cpg.CpgParams(genes)
    run = nao_cpg.Network(params).run(100, dt=0.01)
    swing: float = float(np.ptp(run.target("LHipPitch")))
    return swing


def main() -> None:
    osc = nao_cpg.Oscillator(kf=0.2, params=nao_cpg.OscillatorParams(beta=2.5))
    trace: nao_cpg.OscillatorRun = osc.run(1000, dt=0.001)
    output: npt.NDArray[np.float32] = trace.output
    t: npt.NDArray[np.float64] = trace.t
    state: npt.NDArray[np.float32] = osc.state

    params = nao_cpg.CpgParams.table_4()
    bounds: npt.NDArray[np.float64] = nao_cpg.CpgParams.bounds()
    genes: dict[str, float] = params.to_dict()
    again: nao_cpg.CpgParams = nao_cpg.CpgParams.from_dict(genes).with_gene("kf", 0.3)

    net = nao_cpg.Network(again, integrator="euler")
    run = net.run(500)
    targets: npt.NDArray[np.float32] = run.targets
    names: list[str] = run.joint_names

    correction: float = nao_cpg.PoseController(k1=10.0).correct(-0.6, 0.01).bias1
    ctl = nao_cpg.CpgController(params, pose=nao_cpg.PoseController(), phase_reset=True)
    n = 200
    closed = ctl.run(np.zeros(n), np.full(n, 20.0), np.zeros(n), dt=0.01)
    resets: npt.NDArray[np.bool_] = closed.resets
    phase: npt.NDArray[np.float32] = closed.phase

    result: ga.GaResult = ga.run(
        fitness, bounds, population=4, generations=1, seed=0, crossover="uniform"
    )
    best: npt.NDArray[np.float64] = result.best_genes
    history: list[ga.GenerationStats] = result.history
    values: npt.NDArray[np.float64] = ga.evaluate_population(fitness, result.population, 0, 0)
    seed: int = ga.evaluation_seed(0, 0, 1)

    try:
        nao_cpg.CpgParams([float("nan")] * 11)
    except nao_cpg.GeneError as e:
        name: str = e.gene
        print(name)
    except nao_cpg.NaoCpgError:
        raise

    print(output, t, state, targets, names, correction, resets, phase, best, history, values, seed)


if __name__ == "__main__":
    main()
