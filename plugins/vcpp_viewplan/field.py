"""The probabilistic potential field (thesis Eq. 3.2-3.3): viewing directions attracted by patches."""

from __future__ import annotations

import numpy as np
from threadpoolctl import ThreadpoolController

CHUNK_PAIRS = 500_000
"""Point-patch pairs handled per numpy pass (bounds memory to about 40 MB)."""

_THREADPOOLS: ThreadpoolController | None = None
"""Built once: constructing a controller scans the loaded libraries (about 6 ms each time)."""


def _single_threaded():
    """A context in which BLAS uses one thread (its products here are tiny: threads only contend)."""
    global _THREADPOOLS
    if _THREADPOOLS is None:
        _THREADPOOLS = ThreadpoolController()
    return _THREADPOOLS.limit(limits=1)


def attraction(
    points_m: np.ndarray, centers_m: np.ndarray, normals: np.ndarray, weights: np.ndarray,
    inclusion_m: float, facing_only: bool = True,
) -> tuple[np.ndarray, np.ndarray]:
    """Unit viewing directions (k, 3) and (k,) bool "some patch attracts this point".

    Each patch i within ``inclusion_m`` of a point pulls it with ``w_i d_i / |d_i|^3`` where
    d_i points from the point to the patch (Eq. 3.2 writes d_i the other way round; the camera
    looks *at* the attracting patches). ``weights`` (p,) >= 0 are the focus weights of a
    refinement round (1 everywhere in round 0). With ``facing_only`` a patch whose outward
    normal faces away from the point (a camera there could never see it) does not pull.
    """
    pts = np.asarray(points_m, float).reshape(-1, 3)
    dirs = np.zeros_like(pts)
    live = np.flatnonzero(weights > 0)
    c, nrm, w = centers_m[live], normals[live], weights[live]
    c2 = np.einsum("pk,pk->p", c, c)
    nc = np.einsum("pk,pk->p", nrm, c)
    step = max(1, CHUNK_PAIRS // max(len(live), 1))
    with _single_threaded():
        for s in range(0, len(pts), step):
            p = pts[s:s + step]
            # pairwise |c - p|^2 and n.(c - p) from 3-term sums (BLAS is slow for inner size 3)
            r2 = np.maximum(c2[None, :] + np.einsum("bk,bk->b", p, p)[:, None] - 2.0 * _dot3(p, c), 0.0)
            pull = (r2 < inclusion_m ** 2) & (r2 > 1e-18)
            if facing_only:
                pull &= (nc[None, :] - _dot3(p, nrm)) < 0
            coef = np.where(pull, w[None, :] / (r2 * np.sqrt(r2) + 1e-300), 0.0)
            dirs[s:s + step] = coef @ c - coef.sum(axis=1)[:, None] * p  # sum coef_i (c_i - p)
    norm = np.linalg.norm(dirs, axis=1)
    ok = norm > 0
    dirs[ok] /= norm[ok, None]
    return dirs, ok


def perturb(directions: np.ndarray, sigma: float, rng: np.random.Generator) -> np.ndarray:
    """Eq. 3.3: v' = (v + x) / |v + x| with x ~ N(0, sigma^2 I)."""
    if sigma <= 0:
        return directions
    v = directions + rng.normal(0.0, sigma, size=directions.shape)
    n = np.linalg.norm(v, axis=1, keepdims=True)
    bad = n[:, 0] < 1e-9
    v[bad] = directions[bad]
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def _dot3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(m, n) a_i . b_j for 3-vectors."""
    return a[:, 0:1] * b[None, :, 0] + a[:, 1:2] * b[None, :, 1] + a[:, 2:3] * b[None, :, 2]
