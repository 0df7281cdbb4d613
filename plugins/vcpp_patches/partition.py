"""Regions cut into a given number of near-equal-area patches by recursive area bisection."""

from __future__ import annotations

import numpy as np


NORMAL_WEIGHT = 2.0
"""A unit of normal difference counts as much as one patch edge of distance, so the two sides of
a thin smooth part (an ear, a fin) that lie close together still go to different patches."""


def bisect_by_area(centres_m: np.ndarray, normals: np.ndarray, areas_m2: np.ndarray, edge_m: float,
                   count: int) -> np.ndarray:
    """(n,) patch label in 0..count-1 for pieces of one region: the pieces are split along
    their principal direction (position in patch edges and normal, ``NORMAL_WEIGHT``) at the
    area share of each half (count // 2 : count - count // 2), recursively, so every patch gets
    close to area / count."""
    centres_m = np.hstack([centres_m / edge_m, NORMAL_WEIGHT * normals])
    labels = np.zeros(len(centres_m), int)
    stack = [(np.arange(len(centres_m)), count, 0)]
    while stack:
        index, k, first = stack.pop()
        if k <= 1 or len(index) <= 1:
            labels[index] = first
            continue
        k_low = k // 2
        pts, w = centres_m[index], areas_m2[index]
        mean = np.average(pts, axis=0, weights=w)
        cov = np.cov((pts - mean).T, aweights=w) if len(index) > 2 else np.outer(pts[1] - pts[0], pts[1] - pts[0])
        axis = np.linalg.eigh(np.atleast_2d(cov))[1][:, -1]
        order = np.argsort((pts - mean) @ axis, kind="stable")
        cumulative = np.cumsum(w[order])
        cut = int(np.searchsorted(cumulative, cumulative[-1] * k_low / k))
        cut = min(max(cut, 1), len(index) - 1)
        stack.append((index[order[:cut]], k_low, first))
        stack.append((index[order[cut:]], k - k_low, first + k_low))
    return labels


def counts_for(region_area_m2: np.ndarray, target: int) -> np.ndarray:
    """Patches per region, at least one each, adding up to close to ``target``: the patch area is
    adjusted a few times for the regions whose count is held at one."""
    total = float(region_area_m2.sum())
    patch_m2 = total / target
    counts = np.ones(len(region_area_m2), int)
    for _ in range(12):
        counts = np.maximum(1, np.round(region_area_m2 / patch_m2)).astype(int)
        if abs(counts.sum() - target) <= 0.02 * target or counts.sum() == len(counts):
            break
        patch_m2 *= counts.sum() / target
    return counts


WIDEST_DEG = 80.0
"""No piece of a patch may face more than this away from the patch's (area-weighted) normal."""


def split_wide(patch: np.ndarray, centres_m: np.ndarray, normals: np.ndarray, areas_m2: np.ndarray,
               rounds: int = 6) -> np.ndarray:
    """Patches holding pieces that face more than ``WIDEST_DEG`` away from the patch normal (the
    two sides of a thin smooth part, a small region merged round a corner) halved by normal
    alone, until none is left; labels renumbered."""
    patch = patch.copy()
    for _ in range(rounds):
        n = int(patch.max()) + 1
        mean = np.stack([np.bincount(patch, weights=normals[:, k] * areas_m2, minlength=n) for k in range(3)], axis=1)
        mean /= np.maximum(np.linalg.norm(mean, axis=1, keepdims=True), 1e-300)
        cos = np.einsum("ij,ij->i", normals, mean[patch])
        worst = np.full(n, 1.0)
        np.minimum.at(worst, patch, cos)
        wide = np.flatnonzero(worst < np.cos(np.radians(WIDEST_DEG)))
        if not len(wide):
            break
        order = np.argsort(patch, kind="stable")
        bounds = np.searchsorted(patch[order], np.arange(n + 1))
        for k, p in enumerate(wide):
            idx = order[bounds[p]:bounds[p + 1]]
            half = bisect_by_area(centres_m[idx], normals[idx], areas_m2[idx], 1e12, 2)  # by normal alone
            patch[idx[half == 1]] = n + k
    return np.unique(patch, return_inverse=True)[1]
