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


NEAREST = 8
"""Before the final LKH-3 runs, exact legs are asked between each chosen node (and home) and its
NEAREST nearest chosen nodes on the bounds: the edges a good tour uses. Without them, re-solving
only on the legs of tours already tried left mission 30's rkga-sctsp set (98 viewpoints, legs
around buildings) 3.0 % above LKH-3 on all exact legs after 10 rounds."""
FINAL_ROUNDS = 40
"""LKH-3 re-solves at most this often on the refined matrix (while its tour's exact legs were
dearer than the bounds it searched on)."""


def lkh_tight(inst: Instance, candidates: np.ndarray, nodes: np.ndarray, *, seed: int = 1,
              rounds: int = FINAL_ROUNDS, opts: LkhOptions = FINAL_LKH) -> tuple[np.ndarray, np.ndarray, dict]:
    """The cheaper, in exact time home -> ... -> home, of the solver's own tour and LKH-3's tour
    of the same viewpoints (node choice re-optimised for clusters). LKH searches the current
    matrix (exact where known, lower bounds elsewhere); its tour's legs are made exact and it
    re-solves while they were dearer than assumed (``rounds`` at most)."""
    candidates, nodes = np.asarray(candidates, int), np.asarray(nodes, int)
    own_s = inst.costs.tour_exact_s(nodes)
    best = (own_s, candidates, nodes)
    _refine_nearest(inst, nodes, NEAREST)
    lkh_s, used = np.inf, 0
    for _ in range(rounds if len(candidates) > 1 else 0):
        used += 1
        cands, tour_nodes = tour_for_set(inst, candidates, opts, seed)
        searched = inst.costs.tour_s(tour_nodes)
        exact = inst.costs.tour_exact_s(tour_nodes)
        lkh_s = min(lkh_s, exact)
        if exact < best[0] - 1e-9:
            best = (exact, cands, tour_nodes)
        if exact <= searched + 1e-9:
            break
    info = {"own_tour_travel_s": own_s, "final_lkh_rounds": used, "lkh_tour_travel_s": None if not np.isfinite(lkh_s) else lkh_s,
            "final_tour": "own" if best[1] is candidates else "lkh"}
    return best[1], best[2], info


def _refine_nearest(inst: Instance, nodes: np.ndarray, k: int) -> None:
    """Exact legs both ways between each node (and home) and its ``k`` nearest on the matrix."""
    ids = np.r_[np.asarray(nodes, int), -1]
    if len(ids) < 3:
        return
    sub = inst.costs.matrix[np.ix_(ids, ids)] + np.diag(np.full(len(ids), np.inf))
    near = np.argsort(sub, axis=1)[:, :min(k, len(ids) - 1)]
    a = np.repeat(ids, near.shape[1])
    b = ids[near.ravel()]
    inst.costs.refine(np.r_[a, b], np.r_[b, a])


def final_selection(inst: Instance, candidates: np.ndarray, nodes: np.ndarray, *, seed: int = 1,
                    info: Mapping[str, Any] | None = None) -> Selection:
    """:func:`vcpp_sequencing.instance.selection` of the :func:`lkh_tight` tour."""
    cands, tour_nodes, extra = lkh_tight(inst, candidates, nodes, seed=seed)
    return selection(inst, cands, tour_nodes, info={**(info or {}), **extra})
