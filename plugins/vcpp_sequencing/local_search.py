"""Drop / swap / merge local search on the viewpoint set of a tour, trading views for travel.

Moves keep the coverage requirement and are judged on omega_0 * k + tour time (the cost
matrix as it stands):
- drop  : remove a viewpoint the others make redundant (saves omega_0 and its detour);
- swap  : replace one viewpoint by an unvisited candidate, inserted where it is cheapest;
- merge : replace two viewpoints at most MERGE_WINDOW places apart in the tour by one
          candidate (one view fewer).
"""

from __future__ import annotations

import itertools
import time

import numpy as np

from vcpp_sequencing.instance import Instance

EPS_S = 1e-9
MERGE_WINDOW = 6
"""Merge only views at most this many places apart in the tour (they see neighbouring parts)."""


class Tour:
    """candidates and nodes in visiting order; ``path`` adds home at both ends."""

    def __init__(self, inst: Instance, candidates: np.ndarray, nodes: np.ndarray):
        self.inst = inst
        self.candidates = [int(c) for c in candidates]
        self.nodes = [int(n) for n in nodes]

    @property
    def path(self) -> np.ndarray:
        return np.array([-1] + self.nodes + [-1], int)

    def cost(self) -> float:
        path = self.path
        return self.inst.inspection_s * len(self.nodes) + float(self.inst.costs.matrix[path[:-1], path[1:]].sum())


def improve_set(tour: Tour, max_moves: int = 200, merge: bool = True, deadline: float = np.inf) -> int:
    """Apply best-improving moves until none helps (or ``max_moves``, or time.perf_counter()
    passes ``deadline``); returns moves made."""
    moves = 0
    while moves < max_moves and time.perf_counter() <= deadline:
        move = _best_drop(tour) or _best_swap(tour) or (_best_merge(tour) if merge else None)
        if move is None:
            break
        move()
        moves += 1
    return moves


def insertion_costs(matrix: np.ndarray, path: np.ndarray, nodes: np.ndarray) -> np.ndarray:
    """(F, l, gaps) extra travel for putting node nodes[f, j] between path[g] and path[g + 1]."""
    a, b = path[:-1], path[1:]
    return matrix[a[None, None, :], nodes[:, :, None]] + matrix[nodes[:, :, None], b[None, None, :]] - matrix[a, b]


def _removal_gain(matrix: np.ndarray, path: np.ndarray, positions: tuple[int, ...]) -> float:
    """Travel saved by removing tour positions (0-based, in ``path`` at +1) from the path."""
    keep = np.ones(len(path), bool)
    keep[[p + 1 for p in positions]] = False
    short = path[keep]
    return float(matrix[path[:-1], path[1:]].sum() - matrix[short[:-1], short[1:]].sum())


def _best_drop(tour: Tour):
    inst, cov = tour.inst, tour.inst.coverage
    if len(tour.candidates) <= 1:
        return None
    satisfied = cov.satisfied(np.array(tour.candidates))
    lose = cov.redundancy(np.array(tour.candidates))
    matrix, path = inst.costs.matrix, tour.path
    best, best_i = EPS_S, None
    for i in np.flatnonzero(satisfied - lose >= cov.needed):
        gain = inst.inspection_s + _removal_gain(matrix, path, (int(i),))
        if gain > best:
            best, best_i = gain, int(i)
    if best_i is None:
        return None

    def apply():
        del tour.candidates[best_i], tour.nodes[best_i]
    return apply


def _best_swap(tour: Tour):
    return _best_replace(tour, [(i,) for i in range(len(tour.candidates))], saved_views=0)


def _best_merge(tour: Tour, window: int = MERGE_WINDOW):
    k = len(tour.candidates)
    if k < 3:
        return None
    pairs = [(i, j) for i, j in itertools.combinations(range(k), 2) if j - i <= window]
    return _best_replace(tour, pairs, saved_views=1)


def _best_replace(tour: Tour, removals: list[tuple[int, ...]], saved_views: int):
    """Best move: remove the positions of one tuple, insert one unvisited candidate (any of its
    nodes, best gap) such that the requirement still holds."""
    inst, cov = tour.inst, tour.inst.coverage
    matrix, path = inst.costs.matrix, tour.path
    chosen = np.array(tour.candidates)
    rows = cov.rows_int[chosen].toarray()
    counts = rows.sum(axis=0)
    outside = np.ones(inst.n, bool)
    outside[chosen] = False
    outside &= inst.sizes > 0
    # all removals at once: counts after each, and how many patches each candidate would lift
    removed = np.zeros((len(removals), len(chosen)), np.int32)
    for r, rem in enumerate(removals):
        removed[r, list(rem)] = 1
    after = counts[None, :] - removed @ rows  # (R, m)
    satisfied = np.count_nonzero(after >= cov.gamma, axis=1)
    lift = np.asarray(cov.rows_int @ (after == cov.gamma - 1).T.astype(np.int32))  # (n, R)
    ok = outside[:, None] & (satisfied[None, :] + lift >= cov.needed)
    best = (-EPS_S, None)
    for r in np.flatnonzero(ok.any(axis=0)):
        rem = removals[r]
        feasible = np.flatnonzero(ok[:, r])
        gain = _removal_gain(matrix, path, rem) + inst.inspection_s * saved_views
        keep = np.ones(len(path), bool)
        keep[[p + 1 for p in rem]] = False
        nodes = inst.members[feasible]  # (F, l), padded with repeats of the first member
        ins = insertion_costs(matrix, path[keep], nodes)
        f, member, gap = np.unravel_index(int(np.argmin(ins)), ins.shape)
        delta = float(ins[f, member, gap]) - gain
        if delta < best[0]:
            best = (delta, (rem, int(feasible[f]), int(nodes[f, member]), int(gap)))
    if best[1] is None:
        return None
    rem, cand, node, gap = best[1]

    def apply():
        keep = [i for i in range(len(tour.candidates)) if i not in rem]
        cands = [tour.candidates[i] for i in keep]
        nodes = [tour.nodes[i] for i in keep]
        cands.insert(gap, cand)
        nodes.insert(gap, node)
        tour.candidates, tour.nodes = cands, nodes
    return apply
