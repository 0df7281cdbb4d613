"""Greedy warm starts: the `greedy` solver the pipeline resolved (``GREEDY_USE``), else this
plugin's own greedy."""

from __future__ import annotations

import numpy as np

from vcpp.errors import StageError
from vcpp.stages.base import StageContext, Uses
from vcpp.stages.solver import CoverProblem

from vcpp_algorithms.multicover import CoverTarget, as_csr, greedy


GREEDY_USE = Uses("solvers", name="greedy", optional=True)
"""What a solver warm-started here declares in its ``uses``."""


def greedy_start(problem: CoverProblem, ctx: StageContext, target: CoverTarget) -> tuple[np.ndarray, str]:
    """A cover meeting ``target`` and where it came from ('greedy' solver or 'internal')."""
    vis = as_csr(problem.visibility)
    if ctx.has_stage("solvers", "greedy"):
        try:
            chosen = np.asarray(ctx.stage("solvers", "greedy").solve(problem, ctx).chosen, int)
            if target.met(vis, chosen):
                return chosen, "greedy"
        except StageError:  # it refuses an unreachable target
            pass
    return greedy(vis, target), "internal"
