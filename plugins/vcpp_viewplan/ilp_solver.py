"""`ilp` solver: exact minimum-cardinality multi-cover / partial cover with HiGHS, its incumbent from `lp-round`."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from vcpp.options import Annotated, Ge, Gt, Interval, Options
from vcpp.stages.base import StageBase, StageContext, Uses
from vcpp.stages.solver import CoverProblem, Selection

from vcpp_algorithms.multicover import CoverTarget, as_csr, greedy, prune
from vcpp_viewplan import row_generation
from vcpp_viewplan.highs_cover import cover_model, run_mip
from vcpp_viewplan.lp_round import lp_round
from vcpp_viewplan.warm import GREEDY_USE, greedy_start


LAZY_ADD_ROWS = 50
"""Patches added per round of the ILP's row generation (those its last cover leaves short)."""


def lazy_mip(vis, target: CoverTarget, incumbent_n: int, first_rows, seconds: float, threads: int = 1,
             ipm_root: bool = False) -> tuple[np.ndarray | None, float, dict]:
    """HiGHS on growing patch subsets (``row_generation``), from the LP's binding patches: each
    subset's optimum (or HiGHS's dual bound on it) bounds the whole problem from below, and a
    subset optimum that meets every patch is optimal. Each subset cover is also completed
    greedily into a cover of all patches. Stops when the bound reaches the best cover (incumbent
    ``incumbent_n`` or better), at the time limit, or when HiGHS ends a subset without an
    optimum. Returns (best cover found smaller than the incumbent or None, bound, info)."""
    state = {"best": None, "n": incumbent_n, "bound": 0.0, "ended": "time", "mip_s": 0.0}

    def solve(sub, left):
        out = run_mip(cover_model(vis, sub), vis.shape[0], None, left, ipm_root=ipm_root, threads=threads)
        state["bound"] = max(state["bound"], out.lower_bound)
        state["mip_s"] += out.elapsed_s
        state["model_status"] = out.model_status
        if len(out.chosen) == 0 and out.status != "optimal":  # (an empty cover can be a subset's optimum)
            return None
        done = target.met(vis, out.chosen)
        full = out.chosen if done else prune(vis, greedy(vis, target, start=out.chosen), target)
        if len(full) < state["n"]:
            state.update(best=np.asarray(full, int), n=len(full))
        if done and out.status == "optimal":
            state["bound"] = max(state["bound"], float(len(out.chosen)))
        if state["bound"] >= state["n"]:
            state["ended"] = "proved"
            return None
        if out.status != "optimal":
            state["ended"] = "time" if out.status == "timeout" else "gave up"
            return None
        x = np.zeros(vis.shape[0])
        x[out.chosen] = 1.0
        return x

    _, _, rounds, _ = row_generation.generate(vis, target, solve, seconds, first_rows, LAZY_ADD_ROWS)
    info = {"model_status": state.get("model_status", "not run"), "rounds": rounds, "ended": state["ended"],
            "mip_s": state["mip_s"]}
    return state["best"], state["bound"], info


class IlpSolver(StageBase):
    """min sum x s.t. every needed patch is seen gamma times (indicator variables for delta < 1).

    First the `lp-round` heuristic (dominated candidates and patches dropped, greedy, LP
    relaxation, restricted MIP, local search) for up to ``heuristic_share`` of the time; a cover
    reaching the LP bound is optimal and ends the solve. Otherwise HiGHS (presolve on, no warm
    start: HiGHS 1.16 maps some starts into the presolved model wrongly) solves the reduced model
    by row generation (``lazy_mip``) from the patches whose LP duals are positive: on Table 3.3's
    real-surface (50, 90) dilation instance the full MIP kept bound 21 for 200 s (2 nodes), the
    subsets proved the optimum 22 in 178 s (load 8). The answer is the smallest cover seen
    (greedy's, the heuristic's, every completed subset cover), checked on the original matrix.

    ``Selection.status``: "optimal" (the cover's size equals the proved bound), "timeout" (the
    time limit ended the search with a gap), "feasible" (stopped otherwise, with a gap),
    "infeasible" (too few patches are coverable: the cover is then for the coverable ones).
    ``lower_bound`` is the larger of the LP bound and the subsets' bounds, so ``gap`` is the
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
        heuristic_share: Annotated[float, Interval(gt=0, lt=1)] = 0.5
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
        chosen, bound, info = heur.chosen, heur.lp_bound, {"model_status": "not run", "rounds": 0}
        left = o.time_limit_s - (time.perf_counter() - start)
        if len(chosen) > bound and left > 0.2:
            red = heur.reduced
            found, mip_bound, info = lazy_mip(red.vis, red.target, len(chosen), heur.binding,
                                              left, o.threads, o.ipm_root)
            bound = max(bound, mip_bound)
            mapped = red.cols[found] if found is not None else None
            if mapped is not None and len(mapped) < len(chosen) and target.met(vis, mapped):
                chosen = mapped
        status = "optimal" if len(chosen) <= bound else ("timeout" if info.get("ended") != "gave up" else "feasible")
        return Selection(
            chosen=chosen, status="infeasible" if target.capped else status,
            objective=float(len(chosen)), lower_bound=float(min(bound, len(chosen))),
            info={"warm_start": seed_from, "warm_start_n": int(len(seed)), "heuristic_n": int(len(heur.chosen)),
                  "lp_value": heur.lp_value, "lp_bound": heur.lp_bound, **info,
                  "reduced_to": [int(len(heur.reduced.cols)), int(heur.reduced.target.needed)],
                  "requirement_capped": target.capped, "time_s": time.perf_counter() - start},
        )
