"""Typed use of nao_cpg, checked with `mypy --strict` against the installed
package's stubs (tests/test_typing.py and scripts/python-test)."""

import numpy as np
import numpy.typing as npt

import nao_cpg
from nao_cpg import ga
from nao_cpg.spec import (
    Course,
    Experiment,
    Feedback,
    GaSettings,
    GaussianMutation,
    Physics,
    Push,
    RandomCourse,
    SearchSpec,
    Shaping,
    WalkSpec,
)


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

    walked: nao_cpg.WalkResult = nao_cpg.walk(
        params,
        WalkSpec(
            seconds=2.0,
            ground=RandomCourse(seed=1, obstacles=3),
            physics=Physics(dt=0.01),
            stop_on_fall=False,
        ),
    )
    torso: npt.NDArray[np.float64] = walked.torso
    fsr: npt.NDArray[np.float32] = walked.fsr
    fell: bool = walked.fell
    fall_time: float | None = walked.fall_time_s
    pushed: nao_cpg.WalkResult = nao_cpg.walk(
        params,
        WalkSpec(
            seconds=1.0,
            feedback=Feedback(phase_reset=True, pose_control=True, k1=0.5, ki=2.0,
                              pose_reference_s=0.3),
            pushes=[Push(0.5, (0.2, 0.0, 0.0)), Push(0.6, (0.0, 1.0, 0.0), 0.2)],
            ground=Course(obstacles=[]),
        ),
        urdf=None,
    )
    pilot = nao_cpg.Pilot("gaits/gyro-gait.json", Feedback(gyro=0.06))
    step: npt.NDArray[np.float32] = pilot.step(10.0, 10.0, 0.0, 0.0)
    pitch: npt.NDArray[np.float32] = pushed.trunk_pitch
    population = np.tile(params.genes.astype(np.float64), (2, 1))
    small = Experiment(
        walk=WalkSpec(seconds=0.5),
        search=SearchSpec(
            fitness=Shaping(fall_credit=0.5),
            ga=GaSettings(population=4, generations=1, mutation=GaussianMutation(0.2)),
        ),
    )
    walk_values: npt.NDArray[np.float64] = nao_cpg.walk_fitness(population, small, threads=1)
    evolved: ga.GaResult = ga.run_walk(small, threads=1, checkpoint_dir="/tmp/typing-walk-ga")
    resumed: ga.GaResult = ga.resume_walk("/tmp/typing-walk-ga", threads=1)
    urdf: str = nao_cpg.nao_urdf()

    try:
        nao_cpg.walk(urdf="missing.urdf")
    except nao_cpg.InputFileNotFoundError as e:
        missing: str | None = e.filename
        print(missing)
    except nao_cpg.RobotModelError as e:
        where: str | None = e.path
        print(where)

    try:
        nao_cpg.CpgParams([float("nan")] * 11)
    except nao_cpg.GeneError as e:
        name: str = e.gene
        print(name)
    except nao_cpg.NaoCpgError:
        raise

    job = nao_cpg.EvolveJob(["--population", "4", "--generations", "1", "--seconds", "1", "--out", "/tmp/typing-evolve"])
    asked = job.ask()
    if asked is not None:
        generation, candidates = asked
        genomes: list[list[float]] = [genes for _, genes, _ in candidates]
        scores: list[float] = nao_cpg.EvolveFitness(job.settings, job.urdf).evaluate(genomes)
        job.tell(generation, scores)
    job.finish()

    print(output, t, state, targets, names, correction, resets, phase, best, history, values, seed)
    print(torso, fsr, fell, fall_time, walk_values, evolved, resumed, step, len(urdf))



def typed_spec() -> float:
    walk = WalkSpec(seconds=2.0, feedback=Feedback(gyro=0.06), ground=RandomCourse(seed=1))
    spec = Experiment(walk=walk, search=SearchSpec())
    back: Experiment = Experiment.from_json(spec.to_json())
    result = nao_cpg.walk(None, back.walk)
    return result.distance_m


if __name__ == "__main__":
    main()
