"""Does a gait walk the same in MuJoCo as in Rapier?

Runs a gait in both engines over the same perturbed runs (the nominal walk and small
horizontal blows on the torso) and compares falls, distance, swings, clearance and
lateral deviation. The verdict, per MuJoCo contact setting: the gait *transfers* when
Rapier falls in at most 1 of the N runs, MuJoCo falls in at most 1 of N, and MuJoCo's
median distance is at least 60% of Rapier's (when Rapier's is forward: a ratio of a distance
that is not says nothing).

    python -m nao_cpg.crosscheck GAIT.json [--runs 7] [--open-loop | --closed-loop]
        [--gyro 0.06 --reset-method jump --no-phase-reset --no-pose-control --k1 10 --ki 0
        --pose-reference 2] [--seconds 16] [--contact soft|stiff|rigid|both|all]
        [--mujoco-dt 0.001] [--json] [--write]

Both engines walk what the gait replays (``nao-cpg walk --params GAIT.json``: the file's
own feedback and duration; for ``table4``, the paper's Table 4, phase resetting and pose
control); each option replaces its part, as ``nao-cpg walk``'s do. ``--write`` stores the
result in the gait file's ``crosscheck`` (``nao-cpg gaits`` shows it). Exit code 0 whatever
the verdict, 2 on bad input.

MuJoCo's contacts: ``soft`` (MuJoCo's default, time constant 20 ms), ``stiff`` (4 ms, elliptic
cone) and ``rigid`` (a time constant of 4 steps, at a step of at most 0.25 ms: 1 ms); ``both``
is the first two, ``all`` the three. A walk's distance in MuJoCo changes with the contact's
softness by up to half until the time constant is about 1 ms; ``rigid`` is that limit, and the
kind of contact Rapier's is (a velocity-level constraint). The rigid contacts walk at the
smaller of ``--mujoco-dt`` and 0.25 ms.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import statistics
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import nao_cpg
from nao_cpg import mujoco_nao
from nao_cpg.mujoco_nao import CONTACTS, Contact, GaitArg, Push
from nao_cpg._nao_cpg import spec_describe
from nao_cpg.spec import VERSION, Experiment, Feedback, WalkSpec

#: The verdict's thresholds; the distance bar is the one the search's keep check holds a
#: finer step to (``nao_cpg.MIN_FINE_SHARE``).
MAX_FALLS = 1
MIN_DISTANCE_RATIO = nao_cpg.MIN_FINE_SHARE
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


def summary(runs: list[dict[str, Any]]) -> dict[str, Any]:
    """The runs' falls and the medians of their metrics."""
    def median(key: str) -> float:
        return float(statistics.median(float(r[key]) for r in runs))

    return {
        "runs": len(runs),
        "falls": sum(1 for r in runs if r["fell"]),
        "distance_m": median("distance_m"),
        "swings": median("swings"),
        "swing_clearance_m": median("swing_clearance_m"),
        "forward_slip_m": median("forward_slip_m"),
        "swing_advance_m": median("swing_advance_m"),
        "lateral_deviation_m": median("lateral_deviation_m"),
        "phase_resets": median("phase_resets"),
    }


def disagreements(rapier: dict[str, Any], other: dict[str, Any], name: str) -> list[str]:
    """What keeps a second simulation from confirming Rapier, from the summaries of the same
    runs in both: more than :data:`MAX_FALLS` falls, or a median distance under
    :data:`MIN_DISTANCE_RATIO` of Rapier's. ``name`` ends each reason ("in MuJoCo")."""
    n = rapier["runs"]
    out = []
    if other["falls"] > MAX_FALLS:
        out.append(f"falls in {other['falls']} of {n} {name}")
    # A ratio of a distance that is not forward says nothing.
    need = MIN_DISTANCE_RATIO * rapier["distance_m"]
    if 0 < rapier["distance_m"] and other["distance_m"] < need:
        out.append(f"walks {other['distance_m']:.3f} m {name}, below {MIN_DISTANCE_RATIO:.0%}"
                   f" of Rapier's {rapier['distance_m']:.3f} m")
    return out


def verdict(rapier: dict[str, Any], mujoco: dict[str, Any]) -> tuple[bool, str]:
    """Whether the gait transfers, and why (not)."""
    n = rapier["runs"]
    reasons = []
    if rapier["falls"] > MAX_FALLS:
        reasons.append(f"Rapier itself falls in {rapier['falls']} of {n} runs")
    reasons += disagreements(rapier, mujoco, "in MuJoCo")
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
        "forward_slip_m": float(r.forward_slip_m),
        "swing_advance_m": float(r.swing_advance_m),
        "stepping": bool(r.stepping),
    }


def rapier_walks(
    genes: list[float] | None, spec: WalkSpec, pushes: Sequence[Sequence[Push]]
) -> list[dict[str, Any]]:
    """Rapier's walk of ``spec`` once per push list (each added to the spec's own pushes):
    the metrics of each run, as :func:`summary` takes them."""
    runs = []
    for p in pushes:
        perturbed = dataclasses.replace(spec, pushes=[
            *spec.pushes,
            *(nao_cpg.spec.Push(at, (float(j[0]), float(j[1]), float(j[2]))) for at, j in p),
        ])
        runs.append(_rapier_metrics(nao_cpg.walk(genes, perturbed)))
    return runs


def crosscheck(
    gait: GaitArg,
    runs: int = 7,
    *,
    spec: WalkSpec | None = None,
    contacts: Sequence[Contact] = ("soft",),
    mujoco_dt: float = mujoco_nao.PHYSICS_DT,
) -> dict[str, Any]:
    """Runs ``gait`` (see :func:`nao_cpg.mujoco_nao.load_genes`) ``runs`` times in Rapier
    and in MuJoCo under each of ``contacts``, with the same perturbations, as ``spec`` says
    (by default the walk the gait replays, :func:`nao_cpg.spec.replay`); ``mujoco_dt`` is
    MuJoCo's physics step (s; the rigid contacts walk at the smaller of it and
    :data:`~nao_cpg.mujoco_nao.RIGID_DT`). Returns ``{"rapier": summary, "mujoco": {contact:
    summary}, "verdict": {contact: {"transfers", "reason"}}, "per_run": ...}``, a summary
    being falls and medians (MuJoCo's with the ``dt`` it walked at). Raises
    :class:`InputError` on bad input."""
    for c in contacts:
        if c not in CONTACTS:
            raise InputError(f"contact must be one of {CONTACTS}, got {c!r}")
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
        if spec is None:
            spec = nao_cpg.spec.replay(mujoco_nao.load_gait_arg(gait))
        Experiment(walk=spec).to_json()  # both engines' checks, before any walk
        mujoco_nao.mujoco_pushes(spec)
    except (OSError, ValueError, TypeError) as e:
        raise InputError(str(e)) from None
    pushes = perturbations(runs)
    rapier_runs = rapier_walks(genes, spec, pushes)
    rapier = summary(rapier_runs)
    out: dict[str, Any] = {
        "gait": str(gait) if gait is not None else "table4",
        "walk": Experiment(walk=spec).to_dict()["walk"],
        "mujoco_dt": mujoco_dt,
        "perturbations": [[[at, list(j)] for at, j in p] for p in pushes],
        "rapier": rapier,
        "mujoco": {},
        "verdict": {},
        "per_run": {"rapier": rapier_runs, "mujoco": {}},
    }
    for contact in contacts:
        dt = mujoco_nao.step_for(contact, mujoco_dt)
        sim = mujoco_nao.NaoMujoco(contact=contact, dt=dt)
        mj_runs = [
            mujoco_nao.walk_mujoco(genes, spec=spec, pushes=p, sim=sim)
            for p in pushes
        ]
        mj = {**summary(mj_runs), "dt": dt}
        ok, reason = verdict(rapier, mj)
        out["mujoco"][contact] = mj
        out["verdict"][contact] = {"transfers": ok, "reason": reason}
        out["per_run"]["mujoco"][contact] = mj_runs
    return out


def format_table(result: dict[str, Any]) -> str:
    """The side-by-side table and the verdicts."""
    cols = [("Rapier", result["rapier"])] + [
        (f"MuJoCo {c}", s) for c, s in result["mujoco"].items()
    ]
    n = result["rapier"]["runs"]
    rapier_dt = float(result["walk"]["physics"]["dt"])
    rows: list[tuple[str, Callable[[dict[str, Any]], str]]] = [
        ("physics step (ms)", lambda s: f"{1000 * float(s.get('dt', rapier_dt)):g}"),
        ("falls", lambda s: f"{s['falls']} of {n}"),
        ("median distance (m)", lambda s: f"{s['distance_m']:.3f}"),
        ("median swings", lambda s: f"{s['swings']:.0f}"),
        ("median clearance (mm)", lambda s: f"{1000 * s['swing_clearance_m']:.1f}"),
        ("median forward slip (m)", lambda s: f"{s['forward_slip_m']:.3f}"),
        ("median swing advance (m)", lambda s: f"{s['swing_advance_m']:.3f}"),
        ("median lateral dev. (m)", lambda s: f"{s['lateral_deviation_m']:.3f}"),
        ("median phase resets", lambda s: f"{s['phase_resets']:.0f}"),
    ]
    width = max(len(r[0]) for r in rows)
    lines = [
        f"{result['gait']} ({describe_walk(result['walk'])}), {n} runs"
    ]
    lines.append(" " * width + "".join(f"  {name:>14}" for name, _ in cols))
    for label, cell in rows:
        lines.append(f"{label:<{width}}" + "".join(f"  {cell(s):>14}" for _, s in cols))
    for contact, v in result["verdict"].items():
        word = "transfers" if v["transfers"] else "does not transfer"
        lines.append(f"MuJoCo {contact}: {word} ({v['reason']})")
    return "\n".join(lines)


def describe_walk(w: dict[str, Any]) -> str:
    """A walk spec's JSON in a line, as ``nao-cpg gaits`` writes it (``WalkSpec.describe``)."""
    return spec_describe(json.dumps({"version": VERSION, "walk": w}))


def summary_line(result: dict[str, Any]) -> str:
    """The verdict in a line, as ``nao-cpg gaits`` shows it: ``yes`` (every contact setting
    transfers), ``stiff contacts only``, or ``no``, with the falls and distances."""
    n = result["rapier"]["runs"]
    rapier_d = result["rapier"]["distance_m"]
    ok = [c for c, v in result["verdict"].items() if v["transfers"]]
    word = ("yes" if len(ok) == len(result["verdict"])
            else f"{' and '.join(ok)} contacts only" if ok else "no")

    def cell(contact: str) -> str:
        m = result["mujoco"][contact]
        ratio = (f" at {m['distance_m'] / rapier_d:.0%} of Rapier's distance" if rapier_d > 0
                 else "")
        return f"{contact} {m['falls']}/{n}{ratio}"

    mujoco = ", ".join(cell(c) for c in result["mujoco"])
    return f"{word}: falls in Rapier {result['rapier']['falls']}/{n}, in MuJoCo {mujoco}"


def _gait_document(path: Path) -> dict[str, Any]:
    """The gait file's JSON object, which ``--write`` adds to: one with ``params``."""
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as e:
        raise InputError(f"gait file {path}: {e}") from None
    if not isinstance(doc, dict) or "params" not in doc:
        raise InputError(f"--write needs a gait file with `params`; {path} holds bare genes")
    return doc


def write_result(path: Path, result: dict[str, Any], argv: Sequence[str]) -> None:
    """Stores the result in the gait file's ``crosscheck``, every other field kept as it was;
    written to a temporary file and renamed, so a failed write leaves the file whole."""
    doc = _gait_document(path)
    command = " ".join(a for a in argv if a not in ("--write", "--json"))
    doc["crosscheck"] = {
        "transfers": summary_line(result),
        "how": f"python -m nao_cpg.crosscheck {command}: {result['rapier']['runs']}"
               f" runs, Rapier {describe_walk(result['walk'])}; MuJoCo "
               + ", ".join(f"{c} {1000 * float(m['dt']):g} ms"
                           for c, m in result["mujoco"].items()),
        "rapier": result["rapier"],
        "mujoco": result["mujoco"],
    }
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(json.dumps(doc, indent=2, ensure_ascii=False) + "\n", encoding="utf-8")
    tmp.replace(path)


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> Any:  # argparse's own exits 2 too, with usage
        self.print_usage(sys.stderr)
        raise InputError(message)


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="python -m nao_cpg.crosscheck", description=__doc__.split("\n\n")[0])
    p.add_argument("gait", help="a gait JSON file, or `table4`")
    p.add_argument("--runs", type=int, default=7, help="perturbed runs, the first nominal")
    loop = p.add_mutually_exclusive_group()
    loop.add_argument("--open-loop", action="store_true", help="no feedback")
    loop.add_argument("--closed-loop", action="store_true",
                      help="phase resetting and pose control on, the rest of the gait's own")
    p.add_argument("--reset-method", choices=("hold", "jump"), help="phase reset method")
    p.add_argument("--no-phase-reset", action="store_true")
    p.add_argument("--no-pose-control", action="store_true")
    p.add_argument("--k1", type=float, help="eq. 7's K1")
    p.add_argument("--ki", type=float, help="eq. 7's integral gain, 1/s")
    p.add_argument("--pose-reference", type=float, help="seconds")
    p.add_argument("--gyro", type=float, help="gyro feedback gain K_G, s")
    p.add_argument("--seconds", type=float, help="physics time per walk")
    p.add_argument("--contact", default="soft", choices=(*CONTACTS, "both", "all"),
                   help="MuJoCo contacts: both = soft and stiff, all = the three")
    p.add_argument("--mujoco-dt", type=float, default=mujoco_nao.PHYSICS_DT,
                   help="MuJoCo's physics step, s (divides the 10 ms control period; the"
                        " rigid contacts take the smaller of it and 0.00025)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("--write", action="store_true",
                   help="store the result in the gait file's `crosscheck`")
    return p


def walk_of_args(args: argparse.Namespace, gait: GaitArg) -> WalkSpec:
    """The gait's replay with each option given replacing its part."""
    spec = nao_cpg.spec.replay(mujoco_nao.load_gait_arg(gait))
    fb = Feedback() if args.open_loop else spec.feedback
    if args.open_loop and any(v is not None for v in (
            args.reset_method, args.k1, args.ki, args.pose_reference, args.gyro)):
        raise InputError("--open-loop takes no feedback options")
    if args.closed_loop:
        fb = dataclasses.replace(fb, phase_reset=True, pose_control=True)
    if args.no_phase_reset:
        fb = dataclasses.replace(fb, phase_reset=False)
    if args.no_pose_control:
        fb = dataclasses.replace(fb, pose_control=False)
    for name, field in (("reset_method", "reset_method"), ("k1", "k1"), ("ki", "ki"),
                        ("pose_reference", "pose_reference_s"), ("gyro", "gyro")):
        value = getattr(args, name)
        if value is not None:
            fb = dataclasses.replace(fb, **{field: value})
    spec = dataclasses.replace(spec, feedback=fb)
    if args.seconds is not None:
        spec = dataclasses.replace(spec, seconds=args.seconds)
    return spec


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    try:
        args = _parser().parse_args(argv)
        if args.runs < 1:
            raise InputError(f"--runs must be at least 1, got {args.runs}")
        contacts: tuple[Contact, ...] = (
            CONTACTS if args.contact == "all"
            else ("soft", "stiff") if args.contact == "both" else (args.contact,)
        )
        gait: GaitArg = None if args.gait == "table4" else Path(args.gait)
        if args.write and gait is None:
            raise InputError("--write needs a gait file, not table4")
        if args.write:
            assert isinstance(gait, Path)
            _gait_document(gait)  # refused before the walks, not after
        try:
            spec = walk_of_args(args, gait)
        except (OSError, ValueError) as e:
            raise InputError(str(e)) from None
        result = crosscheck(gait, args.runs, spec=spec, contacts=contacts,
                            mujoco_dt=args.mujoco_dt)
        if args.write:
            assert isinstance(gait, Path)
            write_result(gait, result, argv)
    except InputError as e:
        print(f"crosscheck: error: {e}", file=sys.stderr)
        return 2
    except (nao_cpg.NaoCpgError, ValueError, OSError) as e:
        print(f"crosscheck: error: {e}", file=sys.stderr)
        return 2
    print(json.dumps(result, indent=2) if args.json else format_table(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
