"""A quick closed tour from home: nearest neighbour, then 2-opt on the full cost matrix.

Kept beside the LKH wrapper (``vcpp_algorithms.lkh.tsp_order``) for the multirotor's route of an
unordered selection, so that the shipped plans stay as they are. Measured by
``tools/bench_tours.py`` (record ``tools/results/tours.json``; random Euclidean instances, 10
seeds per size): LKH's tours are shorter, by a median 2.0 % at 20 viewpoints and 4.0-4.9 % at
50-200, never longer, and take 7-150x the wall time (median 0.49 s against 0.07 s at 100
viewpoints). Switching the multirotor to LKH is a behaviour change (every plan's order) left
for its own change; the arm's ordering already uses LKH.
"""

from __future__ import annotations

import numpy as np


def nearest_neighbour_2opt(cost: np.ndarray, max_passes: int = 50) -> np.ndarray:
    """Order of nodes 1..n for a tour starting and ending at node 0 of the (n+1)^2 ``cost``."""
    n = cost.shape[0] - 1
    if n <= 0:
        return np.zeros(0, int)
    tour = [0]
    free = np.ones(n + 1, bool)
    free[0] = False
    for _ in range(n):
        row = np.where(free, cost[tour[-1]], np.inf)
        nxt = int(np.argmin(row))
        tour.append(nxt)
        free[nxt] = False
    tour = np.array(tour + [0])
    for _ in range(max_passes):
        if not _two_opt_pass(tour, cost):
            break
    return tour[1:-1] - 1


def _two_opt_pass(tour: np.ndarray, cost: np.ndarray) -> bool:
    improved = False
    m = len(tour)
    for i in range(1, m - 2):
        a, b = tour[i - 1], tour[i]
        c, d = tour[i + 1:m - 1], tour[i + 2:m]
        delta = cost[a, c] + cost[b, d] - cost[a, b] - cost[c, d]
        k = int(np.argmin(delta)) if len(delta) else -1
        if k >= 0 and delta[k] < -1e-9:
            j = i + 1 + k
            tour[i:j + 1] = tour[i:j + 1][::-1]
            improved = True
    return improved
