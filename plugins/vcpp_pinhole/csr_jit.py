"""Occlusion results to a canonical CSR visibility matrix, compiled: two counting sorts, no row sort.

The candidate pairs arrive grouped by viewpoint (row) but in culling order inside a row. Sorting
the clear pairs by patch (stable, so rows stay ascending inside each patch) and then back by row
(walking the patches in ascending order) leaves every row's patches ascending, in O(pairs +
patches + viewpoints) with no comparison sort. In between, the duplicates of a (viewpoint, patch)
pair are adjacent, so a patch tested at several points counts as seen only when all are clear.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True, inline="always")
def _by_patch(offsets, points, hits, owner, n_patch):
    """Clear pairs counting-sorted by patch: (patch pointers, viewpoint of each pair)."""
    ptr = np.zeros(n_patch + 1, np.int64)
    for k in range(len(points)):
        if hits[k] == -1:
            ptr[owner[points[k]] + 1] += 1
    for c in range(n_patch):
        ptr[c + 1] += ptr[c]
    fill = ptr[:-1].copy()
    rows = np.empty(ptr[-1], np.int32)
    for i in range(len(offsets) - 1):
        for k in range(offsets[i], offsets[i + 1]):
            if hits[k] == -1:
                c = owner[points[k]]
                rows[fill[c]] = i
                fill[c] += 1
    return ptr, rows


@numba.njit(cache=True, inline="always")
def _whole_patches(ptr, rows, need):
    """Keep one entry per (patch, viewpoint) run of exactly ``need`` clear points."""
    out_ptr = np.zeros(len(ptr), np.int64)
    out = np.empty(len(rows), np.int32)
    n = 0
    for c in range(len(ptr) - 1):
        k = ptr[c]
        while k < ptr[c + 1]:
            run = k + 1
            while run < ptr[c + 1] and rows[run] == rows[k]:
                run += 1
            if run - k == need:
                out[n] = rows[k]
                n += 1
            k = run
        out_ptr[c + 1] = n
    return out_ptr, out[:n]


@numba.njit(cache=True, inline="always")
def _by_viewpoint(ptr, rows, n_rows):
    """Transpose patch-major pairs back to rows; each row's patches come out ascending."""
    indptr = np.zeros(n_rows + 1, np.int32)
    for k in range(len(rows)):
        indptr[rows[k] + 1] += 1
    for i in range(n_rows):
        indptr[i + 1] += indptr[i]
    fill = indptr[:-1].copy()
    indices = np.empty(len(rows), np.int32)
    for c in range(len(ptr) - 1):
        for k in range(ptr[c], ptr[c + 1]):
            i = rows[k]
            indices[fill[i]] = c
            fill[i] += 1
    return indptr, indices


@numba.njit(cache=True)
def clear_csr(offsets, points, hits, owner, n_patch, need):
    """(indptr, indices) int32 of the patches seen from each viewpoint.

    offsets : (v+1,) pair range of each viewpoint   points : (k,) test point of each pair
    hits    : (k,) Embree's answer, -1 = clear      owner  : test point -> patch
    need    : test points per patch that must all be clear (1 or 3)
    """
    ptr, rows = _by_patch(offsets, points, hits, owner, n_patch)
    if need > 1:
        ptr, rows = _whole_patches(ptr, rows, need)
    return _by_viewpoint(ptr, rows, len(offsets) - 1)
