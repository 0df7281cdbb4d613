"""Tours through a fixed set of viewpoints with LKH-3: TSP, or GTSP when they have clusters."""

from __future__ import annotations

import numpy as np

from vcpp_algorithms.lkh import best_members, gtsp_tour, tsp_order
from vcpp_sequencing.instance import Instance
from vcpp_sequencing.settings import LkhOptions

GTSP_MAX_NODES = 1500
"""Above this many cluster nodes the Noon-Bean ATSP gets slow; alternate TSP and node choice."""
ALTERNATIONS = 5


def tour_for_set(inst: Instance, candidates: np.ndarray, opts: LkhOptions, seed: int,
                 quick: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """(candidates in visiting order, node per candidate) for the shortest tour from home found
    on the current cost matrix; node choice is re-optimised exactly for the final order.
    With clusters: the Noon-Bean GTSP, or (``quick``, or too many nodes) LKH tours over the
    current nodes alternated with exact node choice (cheaper; for inner loops)."""
    candidates = np.asarray(candidates, int)
    if len(candidates) == 0:
        return candidates, candidates.copy()
    matrix = inst.costs.matrix
    clusters = [inst.cluster(c) for c in candidates]
    kw = dict(runs=opts.runs, max_trials=opts.max_trials, seed=seed)
    if all(len(c) == 1 for c in clusters):
        nodes = np.array([c[0] for c in clusters], int)
        order = tsp_order(matrix[np.ix_(np.r_[nodes, -1], np.r_[nodes, -1])], **kw)
        return candidates[order], nodes[order]
    order = None
    if not quick and sum(len(c) for c in clusters) <= GTSP_MAX_NODES:
        try:
            order, _ = gtsp_tour(matrix, clusters, **kw)
        except RuntimeError:  # LKH split a cluster (weights too coarse): alternate instead
            order = None
    if order is None:
        order = _alternate(matrix, clusters, kw)
    ordered = [clusters[i] for i in order]
    return candidates[order], best_members(matrix, ordered)


def _alternate(matrix: np.ndarray, clusters: list[np.ndarray], kw: dict) -> np.ndarray:
    """Cluster order by alternating an LKH tour over the current nodes with exact node choice."""
    order = np.arange(len(clusters))
    nodes = best_members(matrix, clusters)
    best = np.inf
    for _ in range(ALTERNATIONS):
        sub = np.r_[nodes, -1]
        step = tsp_order(matrix[np.ix_(sub, sub)], **kw)
        order = order[step]
        nodes = best_members(matrix, [clusters[i] for i in order])
        path = np.r_[-1, nodes, -1]
        cost = float(matrix[path[:-1], path[1:]].sum())
        if cost >= best - 1e-9:
            break
        best = cost
    return order


def tour_cost(inst: Instance, nodes: np.ndarray) -> float:
    """omega_0 * k + travel on the current matrix."""
    return inst.inspection_s * len(nodes) + inst.costs.tour_s(nodes)
