"""Does a searched gait walk, by the project's acceptance, and do a finer step and MuJoCo
believe it?

    python -m nao_cpg.acceptance RUN_OR_GAIT [...] [--runs 7] [--fine-dt 0.001] [--json]

Each argument is a gait file or a search's output folder (its ``best.json``), walked as it
replays (its own feedback, the default physics) over the cross-check's ``--runs`` perturbed
runs, the first nominal. A gait meets the acceptance when

- its nominal walk in Rapier lasts the 16 s without a fall, at 0.10 m/s or more and at most
  0.05 m off the line;
- it falls in none of the perturbed runs in Rapier;
- rigid MuJoCo (``python -m nao_cpg.crosscheck --contact rigid``) falls in at most 1 of them
  with a median distance of at least 60% of Rapier's;
- and Rapier at the finer step (1 ms, all else the same) is held to the same rule as MuJoCo:
  a gait that only the default step believes is an artifact of it.

Prints one Markdown row per gait and what each failing gait misses, and notes what the
acceptance does not ask but a reader should know: a gait that slides in Rapier rather than
stepping, pushed runs that stop stepping in Rapier, and pushed runs that veer in MuJoCo (the
first two by the search's ``--keep-by steps`` rule). Exit code 0 when every gait meets it, 1
when one does not, 2 on bad input.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import nao_cpg
from nao_cpg import crosscheck
from nao_cpg.crosscheck import InputError

#: The nominal walk's bar.
SECONDS = 16.0
MIN_VELOCITY_MPS = 0.10
MAX_LATERAL_M = 0.05
#: Rapier's falls allowed in the perturbed runs at the default step.
MAX_FALLS = 0
#: The finer step the walk must survive, s.
FINE_DT = 0.001


def gait_file(arg: str | Path) -> Path:
    """The gait a command-line argument names: a file, or a search folder's ``best.json``."""
    path = Path(arg)
    if path.is_dir():
        path = path / "best.json"
    if not path.is_file():
        raise InputError(f"no gait file at {path}")
    return path


def judge(nominal: dict[str, Any], seconds: float, rapier: dict[str, Any],
          fine: dict[str, Any], mujoco: dict[str, Any]) -> list[str]:
    """What a gait misses of the acceptance (empty when it meets it), from its nominal run's
    metrics, the walk's duration (s) and the summaries (:func:`crosscheck.summary`) of the
    perturbed runs in Rapier, Rapier at the finer step and rigid MuJoCo."""
    missing = []
    n = rapier["runs"]
    velocity = nominal["distance_m"] / seconds
    if seconds < SECONDS:
        missing.append(f"walks {seconds:g} s, not {SECONDS:g}")
    if nominal["fell"]:
        missing.append("the nominal walk falls")
    elif velocity < MIN_VELOCITY_MPS:
        missing.append(f"{velocity:.3f} m/s, below {MIN_VELOCITY_MPS:.2f}")
    if nominal["lateral_deviation_m"] > MAX_LATERAL_M:
        missing.append(f"{nominal['lateral_deviation_m']:.3f} m off the line, more than"
                       f" {MAX_LATERAL_M:.2f}")
    if rapier["falls"] > MAX_FALLS:
        missing.append(f"falls in {rapier['falls']} of {n} runs in Rapier")
    missing += crosscheck.disagreements(rapier, fine, "at the finer step")
    missing += crosscheck.disagreements(rapier, mujoco, "in MuJoCo")
    return missing


def notes(runs: list[dict[str, Any]], mujoco: dict[str, Any]) -> list[str]:
    """What the acceptance does not ask but a reader of its verdict should know, from Rapier's
    runs (their metrics, the nominal first) and MuJoCo's summary: whether the nominal walk
    slides rather than steps, whether pushed runs that stay up stop stepping (each by the
    search's ``--keep-by steps`` rule, the runs' ``stepping``), and whether MuJoCo's runs veer
    off the line."""
    out = []
    nominal, pushed = runs[0], runs[1:]
    standing = [r for r in pushed if not r["fell"] and not r["stepping"]]
    if not nominal["fell"] and not nominal["stepping"]:
        out.append(f"slides in Rapier: {nominal['swings']} swings, forward slip"
                   f" {nominal['forward_slip_m']:.2f} of {nominal['distance_m']:.2f} m")
    elif standing:
        fewest = min(standing, key=lambda r: r["swings"])
        out.append(f"stops stepping in {len(standing)} of Rapier's {len(pushed)} pushed runs"
                   f" (fewest: {fewest['swings']} swings, {fewest['distance_m']:.2f} m)")
    if mujoco["lateral_deviation_m"] > MAX_LATERAL_M:
        out.append(f"veers in MuJoCo: {mujoco['lateral_deviation_m']:.2f} m off the line"
                   f" (median), {mujoco['swings']:.0f} swings")
    return out


def check(gait: Path, runs: int = 7, fine_dt: float = FINE_DT) -> dict[str, Any]:
    """Walks ``gait`` as :mod:`nao_cpg.acceptance` says and returns its figures: the nominal
    run, the three summaries, ``missing``, what it misses (empty: it meets the acceptance), and
    :func:`notes`.
    Raises :class:`InputError` on bad input."""
    if not fine_dt > 0:
        raise InputError(f"the finer step must be positive, got {fine_dt}")
    try:
        spec = nao_cpg.spec.replay(gait)
        genes = nao_cpg.gait_genes(gait)
    except (OSError, ValueError) as e:
        raise InputError(f"{gait}: {e}") from None
    if fine_dt >= spec.physics.dt:
        raise InputError(f"the finer step {fine_dt} s is not finer than the gait's"
                         f" {spec.physics.dt} s")
    cc = crosscheck.crosscheck(gait, runs, spec=spec, contacts=("rigid",))
    fine_spec = dataclasses.replace(spec, physics=dataclasses.replace(spec.physics, dt=fine_dt))
    try:
        fine = crosscheck.summary(
            crosscheck.rapier_walks(genes, fine_spec, crosscheck.perturbations(runs)))
    except ValueError as e:
        raise InputError(f"the finer step {fine_dt} s: {e}") from None
    nominal = cc["per_run"]["rapier"][0]
    rapier, mujoco = cc["rapier"], cc["mujoco"]["rigid"]
    return {
        "gait": str(gait),
        "walk": spec.describe(),
        "seconds": spec.seconds,
        "nominal": nominal,
        "velocity_mps": nominal["distance_m"] / spec.seconds,
        "rapier": rapier,
        "fine": {**fine, "dt": fine_dt},
        "mujoco": mujoco,
        "missing": judge(nominal, spec.seconds, rapier, fine, mujoco),
        "notes": notes(cc["per_run"]["rapier"], mujoco),
    }


HEADER = (
    "| gait | nominal walk in Rapier | Rapier, falls / median m | finer step | MuJoCo rigid |"
    " meets |\n|---|---|---|---|---|---|"
)


def row(result: dict[str, Any]) -> str:
    """The gait's figures as a row under :data:`HEADER`."""
    nominal, rapier = result["nominal"], result["rapier"]
    n = rapier["runs"]

    def cell(s: dict[str, Any]) -> str:
        ratio = (f" ({s['distance_m'] / rapier['distance_m']:.0%})"
                 if rapier["distance_m"] > 0 else "")
        return f"{s['falls']} of {n} / {s['distance_m']:.3f}{ratio}"

    walk = (f"{result['velocity_mps']:.3f} m/s, {nominal['lateral_deviation_m']:.3f} m off"
            f" the line, {nominal['swings']} swings, slip {nominal['forward_slip_m']:.2f} m")
    if nominal["fell"]:
        walk = f"falls; {walk}"
    return (f"| {result['gait']} ({result['walk']}) | {walk} | {rapier['falls']} of {n} / "
            f"{rapier['distance_m']:.3f} | {cell(result['fine'])} | {cell(result['mujoco'])} |"
            f" {'yes' if not result['missing'] else 'no'} |")


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> Any:
        self.print_usage(sys.stderr)
        raise InputError(message)


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="python -m nao_cpg.acceptance",
                description=__doc__.split("\n\n")[0].replace("\n", " "))
    p.add_argument("gaits", nargs="+", help="gait files or search output folders")
    p.add_argument("--runs", type=int, default=7, help="perturbed runs, the first nominal")
    p.add_argument("--fine-dt", type=float, default=FINE_DT,
                   help="the finer Rapier step the walks must survive, s")
    p.add_argument("--json", action="store_true", help="print the results as JSON")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    try:
        args = _parser().parse_args(sys.argv[1:] if argv is None else argv)
        if args.runs < 1:
            raise InputError(f"--runs must be at least 1, got {args.runs}")
        gaits = [gait_file(g) for g in args.gaits]  # every name checked before any walk
        results = []
        if not args.json:
            print(HEADER)
        for g in gaits:
            result = check(g, args.runs, args.fine_dt)
            results.append(result)
            if not args.json:
                print(row(result), flush=True)
    except (InputError, nao_cpg.NaoCpgError, ValueError, OSError) as e:
        print(f"acceptance: error: {e}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(results, indent=2))
    else:
        for r in results:
            if r["missing"]:
                print(f"{r['gait']}: misses " + "; ".join(r["missing"]))
            if r["notes"]:
                print(f"{r['gait']}: note: " + "; ".join(r["notes"]))
        print(f"{sum(not r['missing'] for r in results)} of {len(results)} meet the acceptance"
              f" (finer step {1000 * args.fine_dt:g} ms, MuJoCo rigid)")
    return 0 if all(not r["missing"] for r in results) else 1


if __name__ == "__main__":
    sys.exit(main())
