"""`connected-greedy` solver (thesis ch. 5, Alg. 4): a cover grown through the viewpoint adjacency."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import ClassVar, Literal

import numpy as np
from scipy.sparse.csgraph import connected_components, dijkstra

from vcpp.options import Annotated, Ge, Gt, Options
from vcpp.stages.base import StageBase, StageContext
from vcpp.stages.solver import CoverProblem, Selection

from vcpp_viewplan.adjacency import adjacency, components, is_connected
from vcpp_algorithms.multicover import CoverState, CoverTarget, as_csr, prune


@dataclass(frozen=True, kw_only=True)
class ConnectivityOptions(Options):
    """distance_m: D_th, the farthest two connected viewpoints may be; min_shared: lambda_min,
    the patches both must see (thesis Table 5.1: 10 m, 5 patches)."""

    distance_m: Annotated[float, Gt(0)] = 10.0
    """D_th: two viewpoints farther apart than this are not adjacent"""
    min_shared: Annotated[int, Ge(0)] = 5
    """lambda_min: patches two adjacent viewpoints must both see"""


class ConnectedGreedySolver(StageBase):
    """Neighbourhood greedy: start from one viewpoint, then repeatedly add the candidate adjacent
    to the selection that covers the most still-needed patches, until gamma-coverage of delta of
    the patches holds; where no neighbour adds coverage, the shortest adjacency path to the
    best gain-per-hop candidate is added (the thesis's Alg. 4 has no rule for that case). The selection is one connected component of the adjacency graph
    (``info["components"] == 1``). The thesis starts at a random candidate; ``start = "best"``
    starts at the highest-gain ones, ``starts`` > 1 keeps the smallest of several runs, and
    ``prune`` drops viewpoints the cover does not need whose removal keeps it connected."""

    name: ClassVar[str] = "connected-greedy"
    sequencing: ClassVar[bool] = False
    conformance_options: ClassVar[dict] = {"distance_m": 15.0, "min_shared": 3}

    @dataclass(frozen=True, kw_only=True)
    class Options(ConnectivityOptions):
        start: Literal["best", "random"] = "best"
        """first viewpoint of each run: the highest-gain candidates, or random ones (the thesis)"""
        starts: Annotated[int, Ge(1)] = 3
        """runs from different first viewpoints; the smallest connected cover is kept"""
        prune: bool = True
        """drop viewpoints the cover does not need when the rest stays connected"""
        when_stuck: Literal["bridge", "stop"] = "bridge"
        """What to do when no neighbour of the selection adds coverage: "bridge" adds the shortest
        adjacency path to the best gain-per-hop candidate; "stop" ends there, as the thesis's
        Alg. 4 is written (the cover may then fall short of the requirement: status infeasible)."""

    def solve(self, problem: CoverProblem, ctx: StageContext) -> Selection:
        t0 = time.perf_counter()
        vis = as_csr(problem.visibility)
        target = CoverTarget.of(vis, problem.requirement)
        o = self.options
        adj = adjacency(problem.candidates.positions_m, vis, o.distance_m, o.min_shared)
        pool = reachable_pool(vis, adj, target)
        best, starts = connected_cover(vis, adj, target, self._starts(vis, target, pool, ctx), o.prune,
                                       bridge_when_stuck=o.when_stuck == "bridge")
        met = target.met(vis, best)
        labels = components(adj, best)
        return Selection(
            chosen=best, status="heuristic" if met and not target.capped else "infeasible",
            objective=float(len(best)),
            info={"components": int(labels.max()) + 1 if len(labels) else 0,
                  "connected": is_connected(adj, best), "adjacency_edges": int(adj.nnz // 2),
                  "starts_tried": starts, "requirement_capped": target.capped,
                  "covered_patches": target.covered(vis, best), "needed_patches": target.needed,
                  "time_s": time.perf_counter() - t0},
        )

    def _starts(self, vis, target: CoverTarget, pool: np.ndarray, ctx: StageContext) -> np.ndarray:
        k = min(self.options.starts, len(pool))
        if self.options.start == "random":
            return ctx.child_rng().choice(pool, size=k, replace=False)
        gain = np.asarray(vis[pool][:, target.seeable].sum(axis=1)).ravel()
        return pool[np.argsort(-gain, kind="stable")[:k]]


def reachable_pool(vis, adj, target: CoverTarget) -> np.ndarray:
    """Candidates of the adjacency components that could meet the requirement on their own
    (a connected cover lies inside one component); if none can, the best-covering component."""
    _, labels = connected_components(adj, directed=False)
    covered = np.array([target.covered(vis, np.flatnonzero(labels == c)) for c in range(labels.max() + 1)])
    good = np.flatnonzero(covered >= target.needed)
    if len(good) == 0:
        good = np.array([int(np.argmax(covered))])
    return np.flatnonzero(np.isin(labels, good))


def connected_cover(vis, adj, target: CoverTarget, starts: np.ndarray, do_prune: bool,
                    bridge_when_stuck: bool = True) -> tuple[np.ndarray, int]:
    """The best (met first, then smallest) neighbourhood-greedy cover over the start points."""
    best, best_key = np.zeros(0, int), None
    for s in starts:
        chosen = grow(vis, adj, target, int(s), bridge_when_stuck)
        if do_prune:
            chosen = prune(vis, chosen, target, keep=lambda rest: is_connected(adj, rest))
        covered = target.covered(vis, chosen)
        key = (covered < target.needed, -covered if covered < target.needed else 0, len(chosen))
        if best_key is None or key < best_key:
            best, best_key = chosen, key
    return best, len(starts)


def grow(vis, adj, target: CoverTarget, start: int, bridge_when_stuck: bool = True) -> np.ndarray:
    """Alg. 4 from ``start``: add the best-gain neighbour of the selection. Where no neighbour
    adds coverage (Alg. 4 has no rule for it and would stop), bridge along the shortest adjacency
    path to the candidate with the most gain per hop, adding the path, or stop."""
    state = CoverState(vis, target)
    state.add(start)
    while not state.met:
        frontier = (np.asarray(adj[state.mask].sum(axis=0)).ravel() > 0) & ~state.mask
        pick, gain = state.best(frontier)
        if gain > 0:
            state.add(pick)
            continue
        path = bridge(adj, state) if bridge_when_stuck else []
        if not path:
            break
        for c in path:
            state.add(c)
    return np.array(state.chosen, int)


def bridge(adj, state: CoverState) -> list[int]:
    """Candidates from the selection (exclusive) to the best gain-per-hop candidate (inclusive)."""
    chosen = np.flatnonzero(state.mask)
    hops, pred, _ = dijkstra(adj, directed=False, indices=chosen, unweighted=True, min_only=True,
                          return_predecessors=True)
    useful = np.flatnonzero((state.gain > 0) & np.isfinite(hops) & ~state.mask)
    if len(useful) == 0:
        return []
    target = int(useful[np.argmax(state.gain[useful] / hops[useful])])
    path = [target]
    while not state.mask[pred[path[-1]]]:
        path.append(int(pred[path[-1]]))
    return path[::-1]
