"""Calls the stubs must reject (tests/test_typing.py expects mypy errors)."""

import nao_cpg
from nao_cpg import ga

nao_cpg.Network().run("many")
nao_cpg.Oscillator(integrator="rk5")
ga.run(lambda genes: 1.0, [(0.0, 1.0)])
x: str = nao_cpg.CpgParams().kf
nao_cpg.walk(open_loop=True)
nao_cpg.walk_fitness([[0.3] * 11], seconds=1.0)
