"""Shared helpers for the nao_cpg tests."""

import numpy as np
import numpy.typing as npt


def upward_crossings(t: npt.NDArray[np.float64], x: npt.NDArray[np.floating]) -> npt.NDArray[np.float64]:
    """Times where x crosses zero upwards, linearly interpolated."""
    x = x.astype(np.float64)
    i = np.nonzero((x[:-1] < 0) & (x[1:] >= 0))[0]
    frac = -x[i] / (x[i + 1] - x[i])
    return t[i] + frac * (t[i + 1] - t[i])
