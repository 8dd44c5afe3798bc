"""Does a gait walk the same in MuJoCo as in Rapier?

Runs a gait in both engines over the same perturbed runs (the nominal walk and small
horizontal blows on the torso) and compares falls, distance, swings, clearance and
lateral deviation. The verdict, per MuJoCo contact setting: the gait *transfers* when
Rapier falls in at most 1 of the N runs, MuJoCo falls in at most 1 of N, and MuJoCo's
median distance is at least 60% of Rapier's.

    python -m nao_cpg.crosscheck GAIT.json [--runs 7] [--open-loop | --as-evaluated |
        --gyro 0.06 --reset-method jump --no-phase-reset --no-pose-control
        --pose-reference 2] [--contact soft|stiff|both] [--mujoco-dt 0.001] [--json]

``GAIT.json`` may be ``table4`` for the paper's Table 4; ``--as-evaluated`` takes the
controller from the file's ``evaluation``. Exit code 0 whatever the verdict, 2 on bad
input.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any


import nao_cpg
from nao_cpg import mujoco_nao
from nao_cpg.mujoco_nao import CONTACTS, Contact, ControlOptions, GaitArg, Push

#: The verdict's thresholds.
MAX_FALLS = 1
MIN_DISTANCE_RATIO = 0.6
RESET_METHODS = ("hold", "jump")


class InputError(Exception):
    """Bad input to the cross-check: the message names the problem."""


def perturbations(n: int) -> list[list[Push]]:
    """The ``n`` push lists of the Rapier side's perturbed runs (``nao_cpg.perturbations``),
    the first empty: the nominal walk."""
    if n < 1:
        raise InputError(f"runs must be at least 1, got {n}")
    return [
        [(float(at), tuple(float(v) for v in j)) for at, j in runs]
        for runs in nao_cpg.perturbations(n)
    ]


def _summary(runs: list[dict[str, Any]]) -> dict[str, Any]:
    def median(key: str) -> float:
        return float(statistics.median(float(r[key]) for r in runs))

    return {
        "runs": len(runs),
        "falls": sum(1 for r in runs if r["fell"]),
        "distance_m": median("distance_m"),
        "swings": median("swings"),
        "swing_clearance_m": median("swing_clearance_m"),
        "lateral_deviation_m": median("lateral_deviation_m"),
        "phase_resets": median("phase_resets"),
    }


def verdict(rapier: dict[str, Any], mujoco: dict[str, Any]) -> tuple[bool, str]:
    """Whether the gait transfers, and why (not)."""
    n = rapier["runs"]
    reasons = []
    if rapier["falls"] > MAX_FALLS:
        reasons.append(f"Rapier itself falls in {rapier['falls']} of {n} runs")
    if mujoco["falls"] > MAX_FALLS:
        reasons.append(f"MuJoCo falls in {mujoco['falls']} of {n} runs")
    need = MIN_DISTANCE_RATIO * rapier["distance_m"]
    if mujoco["distance_m"] < need:
        reasons.append(
            f"MuJoCo's median distance {mujoco['distance_m']:.3f} m is below"
            f" {MIN_DISTANCE_RATIO:.0%} of Rapier's {rapier['distance_m']:.3f} m"
        )
    if reasons:
        return False, "; ".join(reasons)
    return True, (
        f"both fall in at most {MAX_FALLS} of {n}, MuJoCo walks"
        f" {mujoco['distance_m'] / rapier['distance_m']:.0%} of Rapier's distance"
        if rapier["distance_m"] > 0
        else f"both fall in at most {MAX_FALLS} of {n}"
    )


def _rapier_metrics(r: Any) -> dict[str, Any]:
    return {
        "distance_m": float(r.distance_m),
        "lateral_deviation_m": float(r.lateral_deviation_m),
        "fell": bool(r.fell),
        "fall_time_s": r.fall_time_s,
        "swings": int(r.swings),
        "phase_resets": int(r.phase_resets),
        "swing_clearance_m": float(r.swing_clearance_m),
    }


def evaluated_options(path: Path) -> ControlOptions:
    """The controller a gait file was evaluated with (its ``evaluation``): open loop, or the
    ``feedback`` settings. Raises :class:`InputError` when the file does not say."""
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as e:
        raise InputError(f"gait file {path}: {e}") from None
    evaluation = doc.get("evaluation") if isinstance(doc, dict) else None
    if not isinstance(evaluation, dict) or "control" not in evaluation:
        raise InputError(f"gait file {path}: no `evaluation.control` to run it as evaluated")
    if evaluation["control"] == "open loop":
        return ControlOptions(open_loop=True)
    fb = evaluation.get("feedback")
    if not isinstance(fb, dict):
        raise InputError(f"gait file {path}: closed loop without `evaluation.feedback`")
    try:
        return ControlOptions(
            open_loop=False,
            reset_method=str(fb.get("reset_method", "hold")),
            phase_reset=bool(fb.get("phase_reset", True)),
            pose_control=bool(fb.get("pose_control", True)),
            pose_reference=float(fb.get("pose_reference_s", 0.0)),
            gyro=float(fb.get("gyro", 0.0)),
            k1=float(fb["k1"]) if "k1" in fb else None,
            ki=float(fb["ki"]) if "ki" in fb else None,
        )
    except (TypeError, ValueError) as e:
        raise InputError(f"gait file {path}: bad `evaluation.feedback` ({e})") from None


def crosscheck(
    gait: GaitArg,
    runs: int = 7,
    *,
    open_loop: bool = False,
    reset_method: str = "hold",
    phase_reset: bool = True,
    pose_control: bool = True,
    pose_reference: float = 0.0,
    gyro: float = 0.0,
    options: ControlOptions | None = None,
    contacts: Sequence[Contact] = ("soft",),
    seconds: float = 16.0,
    mujoco_dt: float = mujoco_nao.PHYSICS_DT,
) -> dict[str, Any]:
    """Runs ``gait`` (see :func:`nao_cpg.mujoco_nao.load_genes`) ``runs`` times in Rapier
    and in MuJoCo under each of ``contacts``, with the same perturbations. ``options``
    replaces the controller keywords; ``mujoco_dt`` is MuJoCo's physics step (s). Returns ``{"rapier": summary, "mujoco": {contact:
    summary}, "verdict": {contact: {"transfers", "reason"}}, "per_run": ...}``, a summary
    being falls and medians. Raises :class:`InputError` on bad input."""
    if options is None:
        options = ControlOptions(open_loop, reset_method, phase_reset, pose_control,
                                 pose_reference, gyro)
    if options.reset_method not in RESET_METHODS:
        raise InputError(
            f"reset_method must be one of {RESET_METHODS}, got {options.reset_method!r}"
        )
    for c in contacts:
        if c not in CONTACTS:
            raise InputError(f"contact must be one of {CONTACTS}, got {c!r}")
    for name, v in (("gyro", options.gyro), ("pose_reference", options.pose_reference),
                    ("k1", options.k1 or 0.0), ("ki", options.ki or 0.0)):
        if not math.isfinite(v):
            raise InputError(f"{name} must be finite, got {v}")
    if not (math.isfinite(seconds) and seconds > 0):
        raise InputError(f"seconds must be positive, got {seconds}")
    per_control = mujoco_nao.CONTROL_DT / mujoco_dt if mujoco_dt > 0 else 0.0
    if not (math.isfinite(per_control) and per_control >= 1
            and abs(per_control - round(per_control)) < 1e-6):
        raise InputError(f"the MuJoCo step {mujoco_dt} s does not divide the"
                         f" {mujoco_nao.CONTROL_DT} s control period")
    try:
        mujoco_nao.require_mujoco()
    except mujoco_nao.MujocoMissingError as e:
        raise InputError(str(e)) from None
    try:
        genes = mujoco_nao.load_genes(gait)
    except (OSError, ValueError) as e:
        raise InputError(str(e)) from None
    pushes = perturbations(runs)
    rapier_runs = []
    for p in pushes:
        walk_pushes = [nao_cpg.spec.Push(at, (float(j[0]), float(j[1]), float(j[2])))
                       for at, j in p]
        r = nao_cpg.walk(genes, nao_cpg.spec.WalkSpec(
            seconds=seconds, feedback=options.feedback(), pushes=walk_pushes))
        rapier_runs.append(_rapier_metrics(r))
    rapier = _summary(rapier_runs)
    out: dict[str, Any] = {
        "gait": str(gait) if gait is not None else "table4",
        "options": options.describe(),
        "mujoco_dt": mujoco_dt,
        "perturbations": [[[at, list(j)] for at, j in p] for p in pushes],
        "rapier": rapier,
        "mujoco": {},
        "verdict": {},
        "per_run": {"rapier": rapier_runs, "mujoco": {}},
    }
    for contact in contacts:
        sim = mujoco_nao.NaoMujoco(contact=contact, dt=mujoco_dt)
        mj_runs = [
            mujoco_nao.walk_mujoco(genes, pushes=p, seconds=seconds, sim=sim, options=options)
            for p in pushes
        ]
        summary = _summary(mj_runs)
        ok, reason = verdict(rapier, summary)
        out["mujoco"][contact] = summary
        out["verdict"][contact] = {"transfers": ok, "reason": reason}
        out["per_run"]["mujoco"][contact] = mj_runs
    return out


def format_table(result: dict[str, Any]) -> str:
    """The side-by-side table and the verdicts."""
    cols = [("Rapier", result["rapier"])] + [
        (f"MuJoCo {c}", s) for c, s in result["mujoco"].items()
    ]
    n = result["rapier"]["runs"]
    rows: list[tuple[str, Callable[[dict[str, Any]], str]]] = [
        ("falls", lambda s: f"{s['falls']} of {n}"),
        ("median distance (m)", lambda s: f"{s['distance_m']:.3f}"),
        ("median swings", lambda s: f"{s['swings']:.0f}"),
        ("median clearance (mm)", lambda s: f"{1000 * s['swing_clearance_m']:.1f}"),
        ("median lateral dev. (m)", lambda s: f"{s['lateral_deviation_m']:.3f}"),
        ("median phase resets", lambda s: f"{s['phase_resets']:.0f}"),
    ]
    width = max(len(r[0]) for r in rows)
    lines = [
        f"{result['gait']} ({_describe(result['options'])}), {n} runs,"
        f" MuJoCo step {1000 * result['mujoco_dt']:g} ms"
    ]
    lines.append(" " * width + "".join(f"  {name:>14}" for name, _ in cols))
    for label, cell in rows:
        lines.append(f"{label:<{width}}" + "".join(f"  {cell(s):>14}" for _, s in cols))
    for contact, v in result["verdict"].items():
        word = "transfers" if v["transfers"] else "does not transfer"
        lines.append(f"MuJoCo {contact}: {word} ({v['reason']})")
    return "\n".join(lines)


def _describe(o: dict[str, Any]) -> str:
    if o["open_loop"]:
        return "open loop"
    parts = ["closed loop", f"reset {o['reset_method']}"]
    parts.append("phase reset" if o["phase_reset"] else "no phase reset")
    parts.append("pose control" if o["pose_control"] else "no pose control")
    if o["gyro"]:
        parts.append(f"gyro {o['gyro']:g}")
    for gain in ("k1", "ki"):
        if o[gain] is not None:
            parts.append(f"{gain} {o[gain]:g}")
    if o["pose_reference"]:
        parts.append(f"pose reference {o['pose_reference']:g} s")
    return ", ".join(parts)


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> Any:  # argparse's own exits 2 too, with usage
        self.print_usage(sys.stderr)
        raise InputError(message)


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="python -m nao_cpg.crosscheck", description=__doc__.split("\n\n")[0])
    p.add_argument("gait", help="a gait JSON file (its `params`), or `table4`")
    p.add_argument("--runs", type=int, default=7, help="perturbed runs, the first nominal")
    p.add_argument("--open-loop", action="store_true", help="no feedback")
    p.add_argument("--reset-method", default="hold", help="phase reset method: hold or jump")
    p.add_argument("--no-phase-reset", dest="phase_reset", action="store_false")
    p.add_argument("--no-pose-control", dest="pose_control", action="store_false")
    p.add_argument("--pose-reference", type=float, default=0.0, help="seconds")
    p.add_argument("--gyro", type=float, default=0.0, help="gyro feedback gain")
    p.add_argument("--as-evaluated", action="store_true",
                   help="the controller the gait file's `evaluation` names")
    p.add_argument("--contact", default="soft", help="MuJoCo contacts: soft, stiff or both")
    p.add_argument("--seconds", type=float, default=16.0, help="physics time per walk")
    p.add_argument("--mujoco-dt", type=float, default=mujoco_nao.PHYSICS_DT,
                   help="MuJoCo's physics step, s (divides the 10 ms control period)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    try:
        args = _parser().parse_args(argv)
        if args.contact not in (*CONTACTS, "both"):
            raise InputError(f"--contact must be soft, stiff or both, got {args.contact!r}")
        if args.runs < 1:
            raise InputError(f"--runs must be at least 1, got {args.runs}")
        flags = (args.gyro != 0.0 or not args.phase_reset or not args.pose_control
                 or args.reset_method != "hold" or args.pose_reference != 0.0)
        if args.open_loop and flags:
            raise InputError("--open-loop takes no controller flags")
        contacts: tuple[Contact, ...] = CONTACTS if args.contact == "both" else (args.contact,)
        gait: GaitArg = None if args.gait == "table4" else Path(args.gait)
        options = ControlOptions(args.open_loop, args.reset_method, args.phase_reset,
                                 args.pose_control, args.pose_reference, args.gyro)
        if args.as_evaluated:
            if flags or args.open_loop:
                raise InputError("--as-evaluated takes no controller flags")
            if gait is None:
                raise InputError("--as-evaluated needs a gait file, not table4")
            options = evaluated_options(Path(args.gait))
        result = crosscheck(gait, args.runs, options=options, contacts=contacts,
                            seconds=args.seconds, mujoco_dt=args.mujoco_dt)
    except InputError as e:
        print(f"crosscheck: error: {e}", file=sys.stderr)
        return 2
    except (nao_cpg.NaoCpgError, ValueError) as e:
        print(f"crosscheck: error: {e}", file=sys.stderr)
        return 2
    print(json.dumps(result, indent=2) if args.json else format_table(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
