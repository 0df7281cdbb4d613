"""Row generation for full covers: solve on the hardest patches only, add the patches left short, repeat.

Dense visibility (Table 3.4's statue: 3,600 candidates x 2,864 patches, 2.9 M nonzeros) makes the
LP relaxation alone take longer than a 30 s limit; a few hundred patches' rows bind at the
optimum, the rest are implied. A relaxation over a subset of the rows is a relaxation of the
full problem, so every bound it proves is valid for the full one, and a solution that meets
every row is optimal for the full problem when it is optimal for the subset.
"""

from __future__ import annotations

import dataclasses
import time
from typing import Callable

import numpy as np
import scipy.sparse as sp

from vcpp_algorithms.multicover import CoverTarget

FIRST_ROWS = 300
"""Patches in the first model: those the fewest candidates see."""
ADD_ROWS = 300
"""Most rows added per round (the most violated first)."""


MIN_NONZEROS = 1_000_000
"""Row generation only above this many visibility nonzeros. Measured side by side (load ~20):
Table 3.3 (50, 90), 209 k nonzeros: full LP 4.6 s, row generation 10.8 s; Table 3.4 (5, 80),
2.9 M nonzeros: row generation 4.6 s, the full LP unfinished in 24 s."""


def worth(vis: sp.csr_matrix, target: CoverTarget) -> bool:
    """A full cover (every seeable patch, no delta < 1 indicators) on dense visibility."""
    return target.needed == int(target.seeable.sum()) and vis.nnz >= MIN_NONZEROS


def subset_target(target: CoverTarget, rows: np.ndarray) -> CoverTarget:
    """The requirement on the patches ``rows`` only: all of them for a full cover; for delta < 1
    as many as the patches left out cannot make up (a relaxation either way)."""
    mask = np.zeros_like(target.seeable)
    mask[rows] = True
    mask &= target.seeable
    outside = int(target.seeable.sum()) - int(mask.sum())
    return dataclasses.replace(target, seeable=mask, needed=max(0, target.needed - outside))


def generate(vis: sp.csr_matrix, target: CoverTarget, solve: Callable[[CoverTarget, float], np.ndarray | None],
             time_limit_s: float, first_rows: np.ndarray | None = None, add_rows: int = ADD_ROWS,
             ) -> tuple[np.ndarray | None, CoverTarget, int, bool]:
    """Run ``solve(sub_target, seconds) -> x`` (candidate values, or None to stop) on growing row
    subsets until x meets the target (x may be fractional: rows checked on A x). The first
    subset: ``first_rows`` (e.g. the patches whose LP duals are positive), else the FIRST_ROWS
    patches the fewest candidates see. Returns (last x, last sub-target, rounds, complete: x
    meets the target). At most ``add_rows`` patches join per round, the most violated (then the
    fewest viewers) first."""
    deadline = time.perf_counter() + time_limit_s
    csc = vis.tocsc()
    viewers = np.diff(csc.indptr)
    seeable = np.flatnonzero(target.seeable)
    if first_rows is None or len(first_rows) == 0:
        rows = seeable[np.argsort(viewers[seeable], kind="stable")[:FIRST_ROWS]]
    else:
        rows = np.intersect1d(first_rows, seeable)
    x, sub, rounds = None, subset_target(target, rows), 0
    while True:
        left = deadline - time.perf_counter()
        if left <= 0.05:
            return x, sub, rounds, False
        sub = subset_target(target, rows)
        x = solve(sub, left)
        rounds += 1
        if x is None:
            return None, sub, rounds, False
        seen = np.asarray(vis.T @ np.asarray(x, float)).ravel()
        short = seeable[seen[seeable] < target.gamma - 1e-6]
        if len(seeable) - len(short) >= target.needed:
            return x, sub, rounds, True
        short = np.setdiff1d(short, rows)  # (a partial cover may leave some of its rows short)
        if len(short) == 0:
            return x, sub, rounds, False
        worst = short[np.lexsort((viewers[short], seen[short]))[:add_rows]]
        rows = np.union1d(rows, worst)
