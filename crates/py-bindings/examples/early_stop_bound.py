"""Could a walk that will score <= 0 be stopped early? Walks every genome of a checkpoint's last
generation (e.g. `evolve-out/checkpoint.json`) again for 16 s, open loop, and reports where the
simulated time goes and how much an optimistic bound on eq. 6 would let a search stop early.

The bound at time T: the forward distance so far plus `v` m/s for the rest of the walk, the
lateral deviation so far less `v` m/s of recovery (or none: a guess, not a bound); a walk whose
bound is <= 0 is stopped. A stop is "wrong" if the walk, walked to its end, scores above 0.

    python crates/py-bindings/examples/early_stop_bound.py evolve-out/checkpoint.json
"""

from __future__ import annotations

import json
import sys
from multiprocessing import Pool

import numpy as np

import nao_cpg
from nao_cpg.spec import WalkSpec

SECONDS = 16.0
MARKS = (2.0, 4.0, 6.0, 8.0)


def walk(genes: list[float]) -> dict[str, object]:
    r = nao_cpg.walk(genes, WalkSpec(seconds=SECONDS))
    t, torso, start = np.asarray(r.t), np.asarray(r.torso), np.asarray(r.torso_start)
    marks = {}
    for mark in MARKS:
        i = int(np.searchsorted(t, mark - 1e-9))
        if i < len(t):
            marks[mark] = (float(torso[i, 0] - start[0]), float(torso[i, 1] - start[1]))
    return {"fitness": r.fitness, "fell": r.fell, "duration": r.duration_s, "marks": marks}


def main(path: str) -> None:
    population = json.load(open(path))["population"]
    with Pool() as pool:
        walks = pool.map(walk, [ind["genes"] for ind in population])
    total = sum(float(w["duration"]) for w in walks)  # type: ignore[arg-type]
    fell = [w for w in walks if w["fell"]]
    standing = [w for w in walks if not w["fell"]]
    hopeless = [w for w in standing if float(w["fitness"]) <= 0]  # type: ignore[arg-type]
    print(f"{len(walks)} walks, {total:.0f} s simulated: {len(fell)} fell "
          f"({sum(float(w['duration']) for w in fell):.0f} s), "  # type: ignore[arg-type]
          f"{len(standing) - len(hopeless)} scored above 0, {len(hopeless)} walked to the end "
          f"and scored <= 0 ({16 * len(hopeless):.0f} s)")
    for v, recovery in ((0.1, 0.1), (0.2, 0.2), (0.3, 0.3), (0.1, 0.0), (0.3, 0.0)):
        for mark in MARKS:
            saved, wrong = 0.0, 0
            for w in walks:
                marks = w["marks"]
                assert isinstance(marks, dict)
                if mark not in marks:
                    continue
                x, y = marks[mark]
                rest = SECONDS - mark
                bound = 80 * (x + v * rest) / SECONDS - 100 * max(0.0, abs(y) - recovery * rest)
                if bound <= 0:
                    saved += float(w["duration"]) - mark  # type: ignore[arg-type]
                    wrong += float(w["fitness"]) > 0  # type: ignore[arg-type]
            print(f"v = {v} m/s, recovery {recovery} m/s, stop at {mark:.0f} s: saves {100 * saved / total:.0f}% of the "
                  f"simulated time, {wrong} wrong stops")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "evolve-out/checkpoint.json")
