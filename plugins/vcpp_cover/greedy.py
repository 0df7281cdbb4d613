"""The `greedy` solver: thesis Alg. 3 (greedy set multi-cover), then redundant picks removed."""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import ClassVar

import numpy as np

from vcpp.model.plan import Coverage
from vcpp.options import Options
from vcpp.stages import CoverProblem, Selection, StageBase, StageContext

from vcpp_algorithms.multicover import CoverTarget, as_csr, greedy, prune


class GreedySolver(StageBase):
    """Picks the candidate meeting the most remaining demand until gamma-coverage of delta of the
    patches holds. Patches no candidate set can cover gamma times are reported in ``info``; when
    too few are coverable the result is the best greedy effort with status "infeasible"."""

    name: ClassVar[str] = "greedy"
    sequencing: ClassVar[bool] = False

    @dataclass(frozen=True, kw_only=True)
    class Options(Options):
        drop_redundant: bool = True
        """after the greedy picks, drop viewpoints the others make redundant"""

    def solve(self, problem: CoverProblem, ctx: StageContext) -> Selection:
        req = problem.requirement
        vis = as_csr(problem.visibility)
        target = CoverTarget.of(vis, req)
        picks = greedy(vis, target, stop_when_stuck=True)
        greedy_count = len(picks)
        if self.options.drop_redundant:  # against the whole requirement: nothing goes when it is unreachable
            whole = replace(target, needed=req.patches_needed(vis.shape[1]))
            picks = prune(vis, picks, whole, order="least-critical")
        chosen = np.array(picks, dtype=int)
        cov = Coverage.of(vis, chosen, req)
        return Selection(
            chosen=chosen, status="heuristic" if cov.met else "infeasible",
            objective=float(len(chosen)),
            info={"greedy_picks": greedy_count, "dropped_redundant": greedy_count - len(chosen),
                  "unseeable_patches": int((~cov.seeable).sum()), "covered_ratio": cov.covered_ratio},
        )
