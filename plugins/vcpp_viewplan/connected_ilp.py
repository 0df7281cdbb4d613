"""`connected-ilp` solver: the exact cover with lazy connectivity cuts, started from connected-greedy."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from vcpp.options import Annotated, Ge, Gt
from vcpp.stages.base import StageBase, StageContext
from vcpp.stages.solver import CoverProblem, Selection

from vcpp_viewplan.adjacency import adjacency, components
from vcpp_viewplan.connected_greedy import ConnectedGreedySolver, ConnectivityOptions
from vcpp_algorithms.multicover import CoverTarget, as_csr
from vcpp_viewplan.highs_cover import cover_model, run_mip


class ConnectedIlpSolver(StageBase):
    """Minimum gamma/delta cover whose viewpoints form one connected set of the adjacency graph.

    Solve the plain cover MIP; while its answer splits into components, add for every component
    S, every u in S and every v in another component the cut  x_u + x_v - 1 <= sum_{w in N(S)} x_w
    (a connected selection holding u and v must hold a neighbour of S), and solve again. The
    connected-greedy cover is the warm start and the fallback, so the result is never worse; the
    MIP bound with cuts is a valid lower bound for the connected problem.

    Not exact in seconds on missions 14/15, measured (tools/bench_connected_bound.py, raw record
    tools/results/viewplan/connected_bound.json): the plain cover optimum is 10 (mission 15) and
    the best connected cover known 26 (30 before the real-surface patches of issue 13), because
    ~2/3 of a connected cover are bridges between viewpoints that each see much. Cuts do not
    close that gap: the LP with rooted node-separator cuts separated at fractional points (max
    flow) rises from 9.2 to 9.74 in 125 rounds and 3,196 cuts (90 s; 9.79 after 200 rounds in a
    longer run this session; a prototype arc/arborescence formulation: 9.53 to 9.87 in 240 s),
    and the hop-diameter bound (farthest pair of patches) is 11, so no bound within reach
    proves more than ~11 against 26. The fractional LP spreads small x over the dense adjacency (16
    neighbours per candidate) and pays almost nothing for connectivity. Exact answers are
    shown only on small instances (tests, against brute force); on the missions the status is
    "timeout" with the bound reported.
    """

    name: ClassVar[str] = "connected-ilp"
    sequencing: ClassVar[bool] = False
    conformance_options: ClassVar[dict] = {"distance_m": 15.0, "min_shared": 3, "time_limit_s": 5.0}

    @dataclass(frozen=True, kw_only=True)
    class Options(ConnectivityOptions):
        time_limit_s: Annotated[float, Gt(0)] = 60.0
        """wall time for all MIP rounds together; the connected-greedy cover is kept if none finishes"""
        max_rounds: Annotated[int, Ge(1)] = 30
        """MIP solves at most, each adding connectivity cuts for the components of the last answer"""
        ipm_root: bool = False
        """solve HiGHS's root LP with the interior-point method instead of simplex"""

    def solve(self, problem: CoverProblem, ctx: StageContext) -> Selection:
        start = time.perf_counter()
        o = self.options
        vis = as_csr(problem.visibility)
        target = CoverTarget.of(vis, problem.requirement)
        adj = adjacency(problem.candidates.positions_m, vis, o.distance_m, o.min_shared)
        greedy_opts = ConnectedGreedySolver.Options(distance_m=o.distance_m, min_shared=o.min_shared)
        seed = ConnectedGreedySolver(greedy_opts).solve(problem, ctx)
        best = np.asarray(seed.chosen, int)
        best_ok = target.met(vis, best) and len(components_of(adj, best)) == 1
        cuts: list[tuple[dict, float]] = []
        bound, rounds, status = 0.0, 0, "timeout"
        while rounds < o.max_rounds:
            left = o.time_limit_s - (time.perf_counter() - start)
            if left <= 0.2:
                break
            rounds += 1
            # presolve on, no warm start: a start turns HiGHS presolve off (see ilp_solver), and
            # connected-greedy's cover stays the fallback anyway
            out = run_mip(cover_model(vis, target, cuts), vis.shape[0], None, left, ipm_root=o.ipm_root)
            bound = max(bound, out.lower_bound)
            parts = components_of(adj, out.chosen)
            if len(parts) == 1 and target.met(vis, out.chosen):
                if not best_ok or len(out.chosen) <= len(best):
                    best, best_ok = out.chosen, True
                status = out.status
                break
            if out.status != "optimal":  # time ran out inside this round
                break
            cuts += connectivity_cuts(adj, parts)
        if best_ok and len(best) <= bound:
            status = "optimal"
        elif status == "optimal":
            status = "feasible"
        met = best_ok and not target.capped
        return Selection(
            chosen=best, status=status if met else "infeasible", objective=float(len(best)),
            lower_bound=float(min(bound, len(best))),
            info={"components": len(components_of(adj, best)), "connected": len(components_of(adj, best)) == 1,
                  "rounds": rounds, "cuts": len(cuts), "warm_start_n": int(len(seed.chosen)),
                  "requirement_capped": target.capped, "time_s": time.perf_counter() - start},
        )


def components_of(adj, chosen: np.ndarray) -> list[np.ndarray]:
    chosen = np.asarray(chosen, int)
    labels = components(adj, chosen)
    return [chosen[labels == k] for k in range(int(labels.max()) + 1)] if len(chosen) else []


def connectivity_cuts(adj, parts: list[np.ndarray]) -> list[tuple[dict, float]]:
    """Rows  sum_{w in N(S)} x_w - x_u - x_v >= -1  for each component S, u in S, v outside S."""
    rows = []
    for i, s in enumerate(parts):
        ring = np.flatnonzero(np.asarray(adj[s].sum(axis=0)).ravel() > 0)
        ring = np.setdiff1d(ring, s)
        others = np.concatenate([p for j, p in enumerate(parts) if j != i])
        for u in s:
            for v in others:
                coeffs = {int(w): 1.0 for w in ring}
                coeffs[int(u)] = coeffs.get(int(u), 0.0) - 1.0
                coeffs[int(v)] = coeffs.get(int(v), 0.0) - 1.0
                rows.append((coeffs, -1.0))
    return rows
