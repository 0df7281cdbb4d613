"""Dominated candidates and patches of a multi-cover: a smaller model with the same optimum.

HiGHS's presolve removes neither kind (set inclusion is not one of its reductions): on Table 3.3's
real-surface dilation instances (2,400 x 2,999) this keeps 808-1,176 candidates and 1,795-2,444
patches, and the LP relaxation takes 1.2-3.6 s instead of 3.8-5.4 s (one core, load 8).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from vcpp_algorithms.multicover import CoverTarget

MAX_NONZEROS = 1_000_000
"""Above this many visibility nonzeros the reduction is skipped (Table 3.4's statue, 2.9 M:
row generation handles those)."""


DENSE_SHARE = 0.05
"""Share of nonzeros above which the pairwise overlaps are a dense product."""


@dataclass(frozen=True)
class Reduced:
    """``vis``: the kept candidates ``cols`` (indices into the original rows) x the kept patches
    ``rows`` (original columns; all seeable ones for delta < 1); ``target``: the requirement on
    it (every kept patch for a full cover, the same count for delta < 1). A cover of ``vis``
    meeting ``target`` maps (``cols[chosen]``) to one meeting the original target, and the
    smallest such cover is as small as the original optimum."""

    vis: sp.csr_matrix
    cols: np.ndarray
    rows: np.ndarray
    target: CoverTarget


def reduce_cover(vis: sp.csr_matrix, target: CoverTarget, rounds: int = 2) -> Reduced:
    """Drop candidates seen-set-included in at least ``gamma`` kept others (a cover using one
    can swap it for a superset it lacks, or, holding them all, does not need it) and, for a full
    cover, patches whose viewers include all viewers of another patch (covering that one covers
    them). Valid for delta < 1 too (candidates only)."""
    cols = np.arange(vis.shape[0])
    rows = np.flatnonzero(target.seeable)
    full = target.needed == len(rows)
    if vis.nnz <= MAX_NONZEROS:
        cols, rows = _reduce(vis, target, cols, rows, rounds)
    sub = vis[cols][:, rows].tocsr()
    seeable = np.ones(len(rows), bool)
    needed = len(rows) if full else target.needed
    return Reduced(vis=sub, cols=cols, rows=rows,
                   target=dataclasses.replace(target, seeable=seeable, needed=needed))


def _reduce(vis, target, cols, rows, rounds):
    """(kept candidates, kept patches) after ``rounds`` of candidate then patch domination."""
    full = target.needed == len(rows)
    for _ in range(rounds):
        m = vis[cols][:, rows].astype(np.int32).tocsr()  # kept candidates x kept patches
        keep = _undominated(m, target.gamma, superset_wins=True)
        cols = cols[keep]
        if not full:
            break
        m = m[keep].T.tocsr()  # patches x candidates
        rkeep = _undominated(m, 1, superset_wins=False)
        if rkeep.all() and keep.all():
            break
        rows = rows[rkeep]
    return cols, rows


def _undominated(m: sp.csr_matrix, gamma: int, superset_wins: bool) -> np.ndarray:
    """(rows,) bool: rows of ``m`` kept. ``superset_wins``: a row goes when ``gamma`` rows ranked
    before it (larger, or equal and earlier) contain its set; else a row goes when some row
    ranked before it (smaller, or equal and earlier) is contained in it. Removing all at once is
    safe: a dropped row's dominators are dominated by kept ones, transitively. The pairwise
    overlaps are one product, dense float32 (BLAS) above DENSE_SHARE nonzeros: on Table 3.3's
    (100, 90) dilation instance (9.4 % nonzeros, load 10) 1.4 + 1.8 s where the sparse products
    took 3.0 + 5.2 s; at (50, 90) (3.4 %) sparse is the faster."""
    size = np.diff(m.indptr)
    if m.nnz >= DENSE_SHARE * m.shape[0] * m.shape[1]:
        d = m.astype(np.float32).toarray()
        overlap = d @ d.T  # exact: integer counts far below 2**24
    else:
        overlap = (m @ m.T).toarray().astype(np.float32)
    order = np.lexsort((np.arange(len(size)), -size if superset_wins else size))
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    earlier = rank[None, :] < rank[:, None]  # [i, j]: j ranked before i (never i itself)
    if superset_wins:  # j contains i, ranked before i: a dominator of i
        hit = (overlap == size[:, None].astype(np.float32)) & earlier
        return hit.sum(axis=1) < gamma
    hit = (overlap == size[None, :].astype(np.float32)) & earlier  # j inside i, ranked before: i implied
    return ~hit.any(axis=1)
