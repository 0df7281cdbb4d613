"""The last step of every sequencing solver: an LKH-3 tour of its chosen viewpoints on exact legs."""

from __future__ import annotations

from typing import Any, Mapping

import numpy as np

from vcpp.stages.solver import Selection
from vcpp_sequencing.instance import Instance, selection
from vcpp_sequencing.settings import LkhOptions
from vcpp_sequencing.tours import tour_for_set

FINAL_LKH = LkhOptions(runs=1, max_trials=None)
"""LKH-3 with its default trials (one per node) for the final tour: it runs once per solve."""


def lkh_tight(inst: Instance, candidates: np.ndarray, nodes: np.ndarray, *, seed: int = 1,
              rounds: int = 3, opts: LkhOptions = FINAL_LKH) -> tuple[np.ndarray, np.ndarray, dict]:
    """The cheaper, in exact time home -> ... -> home, of the solver's own tour and LKH-3's tour
    of the same viewpoints (node choice re-optimised for clusters). LKH searches the current
    matrix (exact where known, lower bounds elsewhere); its tour's legs are made exact and it
    re-solves while they were dearer than assumed (``rounds`` at most)."""
    candidates, nodes = np.asarray(candidates, int), np.asarray(nodes, int)
    own_s = inst.costs.tour_exact_s(nodes)
    best = (own_s, candidates, nodes)
    lkh_s = np.inf
    for _ in range(rounds if len(candidates) > 1 else 0):
        cands, tour_nodes = tour_for_set(inst, candidates, opts, seed)
        searched = inst.costs.tour_s(tour_nodes)
        exact = inst.costs.tour_exact_s(tour_nodes)
        lkh_s = min(lkh_s, exact)
        if exact < best[0] - 1e-9:
            best = (exact, cands, tour_nodes)
        if exact <= searched + 1e-9:
            break
    info = {"own_tour_travel_s": own_s, "lkh_tour_travel_s": None if not np.isfinite(lkh_s) else lkh_s,
            "final_tour": "own" if best[1] is candidates else "lkh"}
    return best[1], best[2], info


def final_selection(inst: Instance, candidates: np.ndarray, nodes: np.ndarray, *, seed: int = 1,
                    info: Mapping[str, Any] | None = None) -> Selection:
    """:func:`vcpp_sequencing.instance.selection` of the :func:`lkh_tight` tour."""
    cands, tour_nodes, extra = lkh_tight(inst, candidates, nodes, seed=seed)
    return selection(inst, cands, tour_nodes, info={**(info or {}), **extra})
