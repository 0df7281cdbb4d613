"""LKH-3 (through elkai) for tours from home: TSP, and GTSP by the Noon-Bean transformation."""

from __future__ import annotations

import itertools

import numpy as np
# elkai's private module: its public DistanceMatrix.solve_tsp passes only RUNS, and we need SEED,
# MAX_TRIALS and PRECISION. `_elkai.solve_problem(params, problem)` is elkai 2.0.1's own entry
# (LKH-3.0.8); pyproject.toml pins elkai to that version so a change of it cannot go unnoticed.
from elkai import _elkai

SCALE_MAX = 100_000
"""Largest integer edge weight handed to LKH for a TSP (its weights are integers)."""
LKH_PRECISION = 100
"""LKH's default PRECISION: it works on PRECISION x weight + penalties in C ints."""
WEIGHT_TIMES_PRECISION_MAX = (2**31 - 1) // 4
"""Largest weight x PRECISION that LKH-3.0.8 takes without overflow. It clips weights at
INT_MAX / 2 / PRECISION and its ATSP transform adds the largest weight to every edge, so above
that its C-int gains wrap and `LinKernighan.c:139: Assertion 'Gain % Precision == 0'` aborts the
process (measured: an ATSP with half its weights at 2e7 aborts at PRECISION 100, runs at 10; at
1e7 it runs). A further factor 2 is kept as margin."""
BRUTE_FORCE_MAX = 7
"""Tours over at most this many nodes (besides home) are enumerated exactly instead."""


def tsp_order(matrix: np.ndarray, *, runs: int = 1, max_trials: int | None = None,
              seed: int = 1) -> np.ndarray:
    """Visiting order of nodes 0..k-1 for a tour home -> ... -> home.

    matrix : (k + 1, k + 1) float seconds, home at the last index (may be asymmetric)
    """
    k = len(matrix) - 1
    if k <= BRUTE_FORCE_MAX:
        return brute_force_order(matrix)
    weights = _integer_weights(matrix, SCALE_MAX)
    tour = _solve(weights, runs=runs, max_trials=max_trials, seed=seed)
    return _from_home(tour, k)


def brute_force_order(matrix: np.ndarray) -> np.ndarray:
    """Exact order by enumeration (k! tours; small k only)."""
    k = len(matrix) - 1
    if k == 0:
        return np.zeros(0, int)
    perms = np.array(list(itertools.permutations(range(k))), int)
    path = np.concatenate([np.full((len(perms), 1), k), perms, np.full((len(perms), 1), k)], axis=1)
    costs = matrix[path[:, :-1], path[:, 1:]].sum(axis=1)
    return perms[int(np.argmin(costs))]


def gtsp_tour(matrix: np.ndarray, clusters: list[np.ndarray], *, runs: int = 1,
              max_trials: int | None = None, seed: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """One node from each cluster, and their order, for the shortest tour from home.

    matrix   : (N + 1, N + 1) float over all nodes, home last
    clusters : node index arrays (disjoint, home excluded)
    Returns (cluster order, chosen node per visited cluster). Noon & Bean (1993): each cluster
    becomes a zero-cost cycle and leaving it is charged from the node it was entered at, plus a
    large M so that every cluster is visited in one stretch; LKH solves the resulting ATSP.
    """
    if all(len(c) == 1 for c in clusters):
        nodes = np.array([c[0] for c in clusters], int)
        sub = matrix[np.ix_(np.r_[nodes, -1], np.r_[nodes, -1])]
        order = tsp_order(sub, runs=runs, max_trials=max_trials, seed=seed)
        return order, nodes[order]
    home = len(matrix) - 1
    nodes = np.concatenate([np.concatenate(clusters), [home]]).astype(int)
    owner = np.concatenate([np.full(len(c), i) for i, c in enumerate(clusters)] + [[len(clusters)]])
    succ = np.arange(len(nodes))
    start = 0
    for c in clusters:
        succ[start:start + len(c)] = start + (np.arange(len(c)) + 1) % len(c)
        start += len(c)
    top = min(SCALE_MAX, WEIGHT_TIMES_PRECISION_MAX // (4 * (len(clusters) + 3)))
    base = _integer_weights(matrix[np.ix_(nodes, nodes)], top)  # 4 big_m stays in range
    big_m = int(base.max()) * (len(clusters) + 2) + 1
    weights = base[succ, :] + big_m  # leaving i costs as leaving the node entered (succ(i))
    same = owner[:, None] == owner[None, :]
    weights[same] = 4 * big_m  # never move inside a cluster except along its cycle
    weights[np.arange(len(nodes)), succ] = 0
    np.fill_diagonal(weights, 0)
    tour = _solve(weights, runs=runs, max_trials=max_trials, seed=seed)
    tour = np.roll(tour, -int(np.flatnonzero(tour == len(nodes) - 1)[0]))[1:]
    entries = tour[np.r_[True, owner[tour[1:]] != owner[tour[:-1]]]]
    order = owner[entries]
    if sorted(order.tolist()) != list(range(len(clusters))):  # LKH broke a cluster: fall back
        raise RuntimeError("GTSP transformation produced a split cluster")
    return order, nodes[entries]


def best_members(matrix: np.ndarray, clusters_in_order: list[np.ndarray]) -> np.ndarray:
    """For a fixed cluster order, the node per cluster minimising home -> ... -> home, on a full
    matrix with home last (``cheapest_members``)."""
    return cheapest_members(lambda a, b: matrix[a, b], clusters_in_order)


def cheapest_members(cost, clusters_in_order: list[np.ndarray], home: int = -1) -> np.ndarray:
    """For a fixed cluster order, the node per cluster minimising home -> ... -> home (exact DP
    over the layered graph, O(k l^2)). ``cost(a, b)``: travel between equal-shape node arrays
    (a platform's lower-bound or exact times, or a matrix lookup); ties go to the lowest index."""
    if not clusters_in_order:
        return np.zeros(0, int)
    prev, best, back = np.array([home]), np.zeros(1), []
    for group in clusters_in_order:
        a, b = np.meshgrid(prev, group, indexing="ij")
        total = best[:, None] + cost(a, b)
        arg = np.argmin(total, axis=0)
        back.append(arg)
        best, prev = total[arg, np.arange(len(group))], group
    k = int(np.argmin(best + cost(prev, np.full(len(prev), home))))
    picks = []
    for group, arg in zip(reversed(clusters_in_order), reversed(back)):
        picks.append(group[k])
        k = int(arg[k])
    return np.array(picks[::-1], int)


def _integer_weights(matrix: np.ndarray, top: int) -> np.ndarray:
    """Integer weights for LKH: the 99th percentile maps to top / 10 and anything dearer than
    ten times it (e.g. a platform's "unreachable" time) is clipped, so that one huge entry does not
    wipe out the resolution of all the others."""
    if matrix.size == 0:
        return np.zeros(matrix.shape, np.int64)
    typical = float(np.percentile(matrix, 99))
    peak = min(float(np.max(matrix)), 10.0 * typical) if typical > 0 else float(np.max(matrix))
    scale = top / peak if peak > 0 else 1.0
    return np.rint(np.minimum(matrix, peak) * scale).astype(np.int64)


def lkh_precision(weights: np.ndarray) -> int:
    """LKH's PRECISION for these weights: its default 100, lowered so that the largest weight
    times it stays in LKH's int range. Raises ValueError (instead of letting LKH abort the
    process) when even PRECISION 1 would overflow."""
    peak = int(weights.max()) if weights.size else 0
    if peak < 0 or int(weights.min()) < 0:
        raise ValueError(f"LKH weights must be >= 0, got a minimum of {int(weights.min())}")
    if peak > WEIGHT_TIMES_PRECISION_MAX:
        raise ValueError(f"LKH weight {peak} exceeds {WEIGHT_TIMES_PRECISION_MAX}, the largest LKH-3 "
                         "can add without overflowing its C ints")
    return max(1, min(LKH_PRECISION, WEIGHT_TIMES_PRECISION_MAX // max(peak, 1)))


def _solve(weights: np.ndarray, *, runs: int, max_trials: int | None, seed: int) -> np.ndarray:
    n = len(weights)
    symmetric = bool(np.array_equal(weights, weights.T))
    params = (f"RUNS = {runs}\nPROBLEM_FILE = :stdin:\nSEED = {seed}\n"
              f"PRECISION = {lkh_precision(weights)}\n")
    if max_trials is not None:
        params += f"MAX_TRIALS = {max_trials}\n"
    rows = "\n".join(" ".join(map(str, r)) for r in weights.tolist())
    problem = (f"TYPE : {'TSP' if symmetric else 'ATSP'}\nDIMENSION : {n}\n"
               "EDGE_WEIGHT_TYPE : EXPLICIT\nEDGE_WEIGHT_FORMAT : FULL_MATRIX\n"
               f"EDGE_WEIGHT_SECTION\n{rows}\nEOF\n")
    tour = np.asarray(_elkai.solve_problem(params, problem), int) - 1
    if sorted(tour.tolist()) != list(range(n)):
        raise RuntimeError("LKH returned an incomplete tour")
    return tour


def _from_home(tour: np.ndarray, k: int) -> np.ndarray:
    """Rotate an LKH cycle over 0..k (k = home) to start after home."""
    at = int(np.flatnonzero(tour == k)[0])
    return np.roll(tour, -at)[1:]
