"""The transferability check of ``python -m nao_cpg.evolve --transfer N``: each generation's
best walks are walked again in MuJoCo, and each keeps the lower of the two engines' scores;
and of ``--transfer-kept``, the same check on what the search keeps only.

A genetic algorithm finds the places where its simulator is wrong (Koos, Mouret and Doncieux's
"transferability approach" answers it with a second, slower opinion on the few individuals that
matter). Here the few are the generation's best N: after the Rapier walks, the best N new
genomes by score are walked once in MuJoCo (nominal, the search's own walk spec) and each
scored by eq. 6 there (the search's γ and fall credit); a checked genome's fitness is the
smaller of its Rapier score and its MuJoCo score. Checking repeats until the best N after the
change are all checked, so each generation's best (and the run's best.json) is a genome both
engines score: a best carried on was checked in the generation that found it. Each check is a pure function of the genes, so the run stays reproducible from
its seed and resumes to the same end.

With ``--transfer-kept`` (and ``--keep-pushes``) selection is left to Rapier's scores and the
check is applied where the search keeps: a genome whose pushed walks held in Rapier is walked
once in MuJoCo and judged by the search's keep rule. By score, its keep score (what ranks the
elites and the reported best) becomes the lower of its Rapier keep score and its MuJoCo
score; by falls (or steps), the cross-check's verdict decides, as the falls decided the
pushes: it is kept, at its own score, if MuJoCo's walk does not fall and goes at least 60% of
Rapier's distance. With ``--transfer-runs R`` the verdict is the cross-check's over R runs
(the nominal walk and pushed runs 1 to R-1, the runs Rapier's keep check walked): the nominal
walk stands, at most one run falls, and the median distance is at least 60% of Rapier's
median; the pushed runs are walked only for a genome whose nominal walk passed. So the early,
small Rapier scores the search climbs on are untouched, and what it carries over and reports
is a genome both engines walk.
"""

from __future__ import annotations

import csv
import json
import math
import statistics
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .crosscheck import MAX_FALLS, MIN_DISTANCE_RATIO, perturbations, rapier_walks
from .mujoco_nao import CONTACTS, Contact
from .spec import Shaping

#: What a run's folder records of its check, so that ``--resume`` checks as the run began.
SETTINGS_FILE = "transfer.json"
#: One row per MuJoCo walk: generation, the Rapier and MuJoCo scores, the walk, the genes,
#: which check walked it, the distance of the same walk in Rapier and which perturbed run it
#: is (0: the nominal walk).
LOG_FILE = "transfer.csv"
LOG_HEADER = ["generation", "rapier_fitness", "mujoco_fitness", "mujoco_distance_m",
              "mujoco_lateral_deviation_m", "mujoco_fell", "genes", "check", "rapier_distance_m",
              "run"]

#: A MuJoCo walk to take: the genes, the perturbed run (0: the nominal walk) and the distance
#: of the same walk in Rapier if the search walked it (else the worker walks it).
Job = tuple[list[float], int, float | None]
Checker = Callable[[list[Job]], list[dict[str, Any]]]


@dataclass(frozen=True)
class TransferSettings:
    """How many of a generation's best are checked (0: none), whether what the search keeps is
    checked, under which MuJoCo contact, and over how many runs the check of the kept judges
    (the nominal walk and pushed runs 1 to ``runs`` - 1)."""

    best: int
    contact: Contact = "rigid"
    kept: bool = False
    runs: int = 1

    def __post_init__(self) -> None:
        if self.best < (0 if self.kept else 1):
            raise ValueError(f"--transfer must be at least 1, got {self.best}")
        if self.contact not in CONTACTS:
            raise ValueError(f"--transfer-contact must be one of {CONTACTS}, got {self.contact!r}")
        if self.runs < 1:
            raise ValueError(f"--transfer-runs must be at least 1, got {self.runs}")
        if self.runs > 1 and not self.kept:
            raise ValueError("--transfer-runs judges what the search keeps: it needs"
                             " --transfer-kept")

    def options(self) -> str:
        """The options of ``nao-cpg evolve`` that start this check."""
        parts = [f"--transfer {self.best}"] if self.best > 0 else []
        if self.kept:
            parts.append("--transfer-kept")
        if self.runs > 1:
            parts.append(f"--transfer-runs {self.runs}")
        if self.contact != "rigid":
            parts.append(f"--transfer-contact {self.contact}")
        return " ".join(parts)

    def to_json(self) -> str:
        d: dict[str, Any] = {"best": self.best, "contact": self.contact}
        if self.kept:
            d["kept"] = True
        if self.runs > 1:
            d["runs"] = self.runs
        return json.dumps(d, indent=2) + "\n"

    @staticmethod
    def read(out: Path) -> TransferSettings | None:
        """The settings a run in ``out`` was started with, if it checked transfers."""
        path = out / SETTINGS_FILE
        if not path.exists():
            return None
        try:
            d = json.loads(path.read_text(encoding="utf-8"))
            kept, runs = d.get("kept", False), d.get("runs", 1)
            if not isinstance(kept, bool):
                raise TypeError(f"kept must be true or false, got {kept!r}")
            if not isinstance(runs, int) or isinstance(runs, bool):
                raise TypeError(f"runs must be a whole number, got {runs!r}")
            return TransferSettings(best=int(d["best"]), contact=d["contact"], kept=kept,
                                    runs=runs)
        except (OSError, ValueError, KeyError, TypeError) as e:
            raise ValueError(f"{path} is not a transfer check's settings: {e}") from None


def drop_rows_from(log: Path, generation: int) -> None:
    """Keeps the log's rows of the generations before `generation` (a resumed run checks
    that one again)."""
    if not log.exists():
        return
    with log.open(newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    kept = [r for r in rows[1:] if r and r[0].isdigit() and int(r[0]) < generation]
    tmp = log.with_name(f".{log.name}.tmp")
    with tmp.open("w", newline="", encoding="utf-8") as f:
        csv.writer(f).writerows([LOG_HEADER, *kept])
    tmp.replace(log)


def mujoco_score(metrics: dict[str, Any], gamma: float, fall_credit: float = 0.0,
                 seconds: float = 16.0) -> float:
    """Eq. 6 of a MuJoCo walk as the search scores a Rapier walk: ``80·vel − γ·dev``, and for a
    fall ``fall_credit·(80·d/T − γ·dev)`` floored at 0, ``T`` the walk's ``seconds`` (0 with
    the paper's fall credit of 0)."""
    dev = float(metrics["lateral_deviation_m"])
    if metrics["fell"]:
        if fall_credit == 0.0:
            return 0.0
        return max(0.0, fall_credit * (80.0 * float(metrics["distance_m"]) / seconds - gamma * dev))
    return 80.0 * float(metrics["velocity_mps"]) - gamma * dev


def transfers(runs: Sequence[dict[str, Any]]) -> bool:
    """The cross-check's verdict on a genome's MuJoCo runs, the nominal walk first: that walk
    does not fall, at most ``MAX_FALLS`` runs do, and the median distance is at least
    ``MIN_DISTANCE_RATIO`` of Rapier's median of the same runs, forward. (Of one walk: it
    stands and goes 60% of Rapier's way.)"""
    rapier = statistics.median(float(m["rapier_distance_m"]) for m in runs)
    mujoco = statistics.median(float(m["distance_m"]) for m in runs)
    return (not runs[0]["fell"] and sum(1 for m in runs if m["fell"]) <= MAX_FALLS
            and rapier > 0 and mujoco >= MIN_DISTANCE_RATIO * rapier)


# The MuJoCo robot of each worker process, built once per (settings, contact).
_SIM: dict[tuple[str, str], Any] = {}


def walk_chunk(spec: tuple[str, str, bool], jobs: list[Job]) -> list[dict[str, Any]]:
    """A worker's job: the MuJoCo walks of ``jobs`` under the search's walk spec, each with
    its run's pushes (``spec`` is the run's settings JSON, the contact, and whether the
    verdict needs Rapier's walk), each, when it does, with the distance of the same walk in
    Rapier (``rapier_distance_m``), which the cross-check's ratio compares with."""
    from . import mujoco_nao
    from .spec import Experiment

    settings, contact, with_rapier = spec
    key = (settings, contact)
    if key not in _SIM:
        _SIM.clear()
        c: Contact = contact  # type: ignore[assignment]
        _SIM[key] = (Experiment.from_json(settings).walk,
                     mujoco_nao.NaoMujoco(contact=c, dt=mujoco_nao.step_for(c)))
    walk, sim = _SIM[key]
    runs = perturbations(1 + max((k for _, k, _ in jobs), default=0))
    walks = [mujoco_nao.walk_mujoco(g, spec=walk, pushes=runs[k], sim=sim) for g, k, _ in jobs]
    if with_rapier:
        for (g, k, known), m in zip(jobs, walks):
            m["rapier_distance_m"] = (known if known is not None
                                      else float(rapier_walks(g, walk, [runs[k]])[0]["distance_m"]))
    return walks


def _unknown(genes: list[float], run: int) -> float | None:
    return None


@dataclass
class TransferCheck:
    """The check of one run: its settings, the search's fitness shaping (γ and a fall's credit
    apply to the MuJoCo walk too) and walk duration, the function that walks genomes in MuJoCo
    (here or on a cluster), the log it appends to, and the distance of a Rapier walk (genes,
    run) the search already made, or None (``EvolveJob.walked_distance``)."""

    settings: TransferSettings
    shaping: Shaping
    seconds: float
    walk: Checker
    log: Path | None = None
    known: Callable[[list[float], int], float | None] = _unknown
    checked: int = field(default=0, init=False)

    def adjust(self, generation: int, genes: Sequence[Sequence[float]],
               values: Sequence[float]) -> list[float]:
        """The generation's fitnesses after the check (see the module's docstring)."""
        out = [float(v) for v in values]
        done: set[int] = set()
        while True:
            order = sorted(range(len(out)), key=lambda i: (-out[i], i))
            todo = [i for i in order[: self.settings.best] if out[i] > 0 and i not in done]
            if not todo:
                return out
            nominal = [(i, 0) for i in todo]
            for i, _, score in self._check(generation, genes, out, nominal, "best"):
                out[i] = min(out[i], score) if math.isfinite(score) else 0.0
                done.add(i)

    def adjust_kept(self, generation: int, genes: Sequence[Sequence[float]],
                    keep_scores: Sequence[float]) -> list[float]:
        """The keep scores after the check of what the search keeps: each that held in Rapier
        (above 0) is judged by the search's keep rule (see the module's docstring)."""
        out = [float(v) for v in keep_scores]
        todo = [i for i, v in enumerate(out) if v > 0]
        nominal = self._check(generation, genes, out, [(i, 0) for i in todo], "kept")
        if self.shaping.keep_by == "score":
            for i, _, score in nominal:
                out[i] = min(out[i], score) if math.isfinite(score) else 0.0
            return out
        runs = {i: [m] for i, m, _ in nominal if transfers([m])}
        pushed = [(i, k) for i in runs for k in range(1, self.settings.runs)]
        for i, m, _ in self._check(generation, genes, out, pushed, "kept"):
            runs[i].append(m)
        for i in todo:
            out[i] = out[i] if i in runs and transfers(runs[i]) else 0.0
        return out

    def _check(self, generation: int, genes: Sequence[Sequence[float]], rapier: list[float],
               todo: list[tuple[int, int]], check: str
               ) -> list[tuple[int, dict[str, Any], float]]:
        """Walks ``todo`` (genome, perturbed run) in MuJoCo and logs each beside its Rapier
        value: per walk, the genome's index, MuJoCo's metrics and MuJoCo's eq. 6 score, in
        the order of ``todo``."""
        if not todo:
            return []
        jobs = [(g, run, self.known(g, run))
                for g, run in ((list(map(float, genes[i])), run) for i, run in todo)]
        walks = self.walk(jobs)
        out = []
        rows = []
        for (i, run), m in zip(todo, walks):
            score = mujoco_score(m, self.shaping.gamma, self.shaping.fall_credit, self.seconds)
            rows.append([generation, rapier[i], score, m["distance_m"], m["lateral_deviation_m"],
                         m["fell"], json.dumps(list(genes[i])), check,
                         m.get("rapier_distance_m", ""), run])
            out.append((i, m, score))
        self.checked += len(todo)
        self._append(rows)
        return out

    def _append(self, rows: list[list[Any]]) -> None:
        if self.log is None:
            return
        new = not self.log.exists()
        with self.log.open("a", newline="", encoding="utf-8") as f:
            w = csv.writer(f)
            if new:
                w.writerow(LOG_HEADER)
            w.writerows(rows)
