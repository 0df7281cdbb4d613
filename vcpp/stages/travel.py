"""The travel model a platform hands to sequencing solvers: times between visit nodes."""

from __future__ import annotations

from typing import Protocol

import numpy as np

HOME = -1
"""Node index that stands for the platform's home (start and end of every tour)."""


class TravelModel(Protocol):
    """Travel times between *nodes*. A node is one way to realise a candidate viewpoint: for a UAV
    one node per candidate; for an arm one node per robot configuration (IK branch, turntable
    angle), so the nodes of one candidate form its cluster (GTSP).

    node_candidate : (n_nodes,) int   the candidate each node realises
    inspection_s   : float            time spent at each visited viewpoint (omega_0)

    Both cost functions take equal-shape int arrays of node indices (``HOME`` allowed) and return
    float seconds elementwise. ``lower_bound_s`` is cheap and never above ``travel_s``;
    ``travel_s`` may plan real motions (cached), so solvers call it only where it matters.
    """

    node_candidate: np.ndarray
    inspection_s: float

    def lower_bound_s(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """A cheap bound on the move a[i] -> b[i], never above ``travel_s``."""
        ...

    def travel_s(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """The planned move a[i] -> b[i] (may plan real motions; cached)."""
        ...


def tour_time_s(model: TravelModel, nodes: np.ndarray, exact: bool = True) -> float:
    """Home -> nodes in order -> home travel time plus inspection time."""
    nodes = np.asarray(nodes, int)
    path = np.concatenate([[HOME], nodes, [HOME]])
    cost = model.travel_s if exact else model.lower_bound_s
    return float(np.sum(cost(path[:-1], path[1:]))) + model.inspection_s * len(nodes)


def cluster_nodes(model: TravelModel) -> dict[int, np.ndarray]:
    """candidate -> its node indices."""
    order = np.argsort(model.node_candidate, kind="stable")
    cands, starts = np.unique(model.node_candidate[order], return_index=True)
    groups = np.split(order, starts[1:])
    return {int(c): g for c, g in zip(cands, groups)}
