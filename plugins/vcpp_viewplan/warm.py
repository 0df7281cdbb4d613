"""Greedy warm starts: the installed `greedy` solver by name, else this plugin's own greedy."""

from __future__ import annotations

import numpy as np

from vcpp.errors import StageError, UnknownStageError
from vcpp.stages.base import StageContext
from vcpp.stages.solver import CoverProblem

from vcpp_algorithms.multicover import CoverTarget, as_csr, greedy


def greedy_start(problem: CoverProblem, ctx: StageContext, target: CoverTarget) -> tuple[np.ndarray, str]:
    """A cover meeting ``target`` and where it came from ('greedy' solver or 'internal')."""
    vis = as_csr(problem.visibility)
    try:
        from vcpp.plugins import load_plugins

        cls = load_plugins().solvers.get("greedy")
        chosen = np.asarray(cls().solve(problem, ctx).chosen, int)
        if target.met(vis, chosen):
            return chosen, "greedy"
    except (UnknownStageError, StageError):  # not installed, or it refuses an unreachable target
        pass
    return greedy(vis, target), "internal"
