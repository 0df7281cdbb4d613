"""The cover step of the two-step methods: any registered cover solver, named by an option,
declared in the calling solver's ``uses`` and handed over by the pipeline through the context."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from vcpp.errors import StageError
from vcpp.stages.base import StageContext
from vcpp.stages.solver import CoverProblem
from vcpp_sequencing.instance import Instance


def cover_by_name(name: str, problem: CoverProblem, inst: Instance, ctx: StageContext) -> np.ndarray:
    """Candidates chosen by the cover solver ``name`` (default options, resolved by the pipeline)
    on the candidates a node realises; checked against the requirement."""
    solver = ctx.stage("solvers", name)
    reachable = sp.diags((inst.sizes > 0).astype(np.int8), dtype=np.int8)
    visibility = sp.csr_matrix(reachable @ problem.visibility.astype(np.int8)) > 0
    sub = CoverProblem(visibility=sp.csr_matrix(visibility), requirement=problem.requirement,
                       candidates=problem.candidates, travel=problem.travel)
    chosen = np.asarray(solver.solve(sub, ctx).chosen, int)
    chosen = np.unique(chosen) if len(np.unique(chosen)) != len(chosen) else chosen
    if len(chosen) == 0 or not inst.coverage.is_met(chosen):
        raise StageError(f"cover solver '{name}' returned a selection that misses the requirement")
    if np.any(inst.sizes[chosen] == 0):
        raise StageError(f"cover solver '{name}' chose a candidate the platform cannot reach")
    return chosen
