"""`ilp` solver: exact minimum-cardinality multi-cover / partial cover with HiGHS, its incumbent from `lp-round`."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from vcpp.options import Annotated, Ge, Gt, Interval, Options
from vcpp.stages.base import StageBase, StageContext, Uses
from vcpp.stages.solver import CoverProblem, Selection

from vcpp_algorithms.multicover import CoverTarget, as_csr, prune
from vcpp_viewplan import row_generation
from vcpp_viewplan.highs_cover import MipOutcome, cover_model, run_mip
from vcpp_viewplan.lp_round import lp_round
from vcpp_viewplan.warm import GREEDY_USE, greedy_start


class IlpSolver(StageBase):
    """min sum x s.t. every needed patch is seen gamma times (indicator variables for delta < 1).

    First the `lp-round` heuristic (greedy, LP relaxation, restricted MIP, local search) for up to
    ``heuristic_share`` of the time; a cover reaching the LP bound is optimal and ends the solve.
    Otherwise HiGHS solves the full MIP with presolve on and no warm start (HiGHS 1.16 maps some
    starts into the presolved model wrongly, and a start with presolve off made it 17-25 % worse
    at 10-30 s on Table 3.3's cells); the answer is the smaller of its cover and the heuristic's,
    judged by the vectors themselves, so never larger than greedy's.

    ``Selection.status``: "optimal" (the cover's size equals the proved bound), "timeout" (the
    time limit ended the search with a gap), "feasible" (stopped otherwise, with a gap),
    "infeasible" (too few patches are coverable: the cover is then for the coverable ones).
    ``lower_bound`` is the larger of the LP bound and HiGHS's dual bound, so ``gap`` is the
    remaining optimality gap.
    """

    name: ClassVar[str] = "ilp"
    uses: ClassVar[tuple[Uses, ...]] = (GREEDY_USE,)  # the warm start
    sequencing: ClassVar[bool] = False
    conformance_options: ClassVar[dict] = {"time_limit_s": 5.0}

    @dataclass(frozen=True, kw_only=True)
    class Options(Options):
        time_limit_s: Annotated[float, Gt(0)] = 60.0
        """wall time for the lp-round heuristic and the HiGHS MIP together"""
        heuristic_share: Annotated[float, Interval(gt=0, lt=1)] = 0.4
        """share of time_limit_s the lp-round heuristic may use before the full MIP"""
        ipm_root: bool = False
        """solve HiGHS's root LP with the interior-point method instead of simplex"""
        threads: Annotated[int, Ge(1)] = 1
        """HiGHS threads for the MIP"""

    def solve(self, problem: CoverProblem, ctx: StageContext) -> Selection:
        start = time.perf_counter()
        o = self.options
        vis = as_csr(problem.visibility)
        target = CoverTarget.of(vis, problem.requirement)
        if target.needed == 0:
            return Selection(chosen=np.zeros(0, int), status="optimal", objective=0.0, lower_bound=0.0)
        seed, seed_from = greedy_start(problem, ctx, target)
        seed = prune(vis, seed, target)
        heur = lp_round(vis, target, seed, o.heuristic_share * o.time_limit_s, ctx.child_rng())
        chosen, bound, info = heur.chosen, heur.lp_bound, {"model_status": "not run", "improvements": 0}
        status = "optimal" if len(chosen) <= bound else "timeout"
        left = o.time_limit_s - (time.perf_counter() - start)
        if status != "optimal" and left > 0.2:
            out = self._mip(vis, target, left)
            bound = max(bound, out.lower_bound)  # HiGHS's dual bound (ceil), valid with or without its cover
            if len(out.chosen) and len(out.chosen) < len(chosen) and target.met(vis, out.chosen):
                chosen = out.chosen
            status = "optimal" if len(chosen) <= bound else ("timeout" if out.status == "timeout" else "feasible")
            info = {"model_status": out.model_status, "improvements": out.improvements,
                    "abandoned": out.abandoned, "mip_n": int(len(out.chosen)), **out.info}
        return Selection(
            chosen=chosen, status="infeasible" if target.capped else status,
            objective=float(len(chosen)), lower_bound=float(min(bound, len(chosen))),
            info={"warm_start": seed_from, "warm_start_n": int(len(seed)), "heuristic_n": int(len(heur.chosen)),
                  "lp_value": heur.lp_value, "lp_bound": heur.lp_bound, **info,
                  "requirement_capped": target.capped, "time_s": time.perf_counter() - start},
        )

    def _mip(self, vis, target: CoverTarget, seconds: float) -> MipOutcome:
        """HiGHS on the full model, or for a dense full cover by row generation (each subset's bound
        is valid for the whole; its cover counts only once it meets every patch)."""
        o = self.options
        if not row_generation.worth(vis, target):
            return run_mip(cover_model(vis, target), vis.shape[0], None, seconds, ipm_root=o.ipm_root, threads=o.threads)
        runs: list[MipOutcome] = []

        def solve(sub, left):
            runs.append(run_mip(cover_model(vis, sub), vis.shape[0], None, left, ipm_root=o.ipm_root, threads=o.threads))
            x = np.zeros(vis.shape[0])
            x[runs[-1].chosen] = 1.0
            return x if len(runs[-1].chosen) else None

        _, _, rounds, complete = row_generation.generate(vis, target, solve, seconds)
        last = runs[-1] if runs else MipOutcome(chosen=np.zeros(0, int), lower_bound=0.0, status="timeout",
                                                model_status="not run", elapsed_s=0.0)
        last.lower_bound = max(r.lower_bound for r in runs) if runs else 0.0
        if not complete:
            last.chosen = np.zeros(0, int)
            last.status = "timeout"
        last.info = {**last.info, "row_rounds": rounds}
        return last
