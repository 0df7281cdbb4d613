"""Ordering an unordered selection: an LKH tour over the clusters, then the best node per cluster."""
from __future__ import annotations

import numpy as np

from vcpp.stages.travel import HOME, cluster_nodes

from vcpp_algorithms.lkh import cheapest_members, tsp_order


def order_and_pick(travel, chosen: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(order of ``chosen`` candidates, node per visited candidate), using lower-bound times
    between cluster representatives to order and a shortest path over the clusters to pick nodes."""
    chosen = np.asarray(chosen, int)
    clusters = cluster_nodes(travel)
    groups = [clusters[int(c)] for c in chosen]
    if not len(chosen):
        return chosen, np.zeros(0, int)
    cost = _cluster_costs(travel, groups)
    tour = tsp_order(cost, max_trials=100)  # exact up to 7 clusters; see vcpp_algorithms.tour
    ordered = [groups[i] for i in tour]
    return chosen[tour], pick_nodes(travel, ordered)


def pick_nodes(travel, ordered_groups: list[np.ndarray], exact: bool = False) -> np.ndarray:
    """For a fixed cluster order, the node per cluster minimising home -> ... -> home (DP)."""
    return cheapest_members(travel.travel_s if exact else travel.lower_bound_s, ordered_groups, HOME)


def _cluster_costs(travel, groups: list[np.ndarray]) -> np.ndarray:
    """(k+1, k+1) min lower-bound time between clusters; index k is home."""
    k = len(groups)
    members = groups + [np.array([HOME])]
    cost = np.zeros((k + 1, k + 1))
    for i in range(k + 1):
        for j in range(i + 1, k + 1):
            a, b = np.meshgrid(members[i], members[j], indexing="ij")
            cost[i, j] = cost[j, i] = float(travel.lower_bound_s(a, b).min())
    return cost
