"""Robust similarity alignment of a reconstruction's camera centres to the planned ones."""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations

import numpy as np
import pycolmap

MAX_SUBSETS = 3000
"""Minimal 3-camera subsets tried by the least-median search (all of them when fewer exist)."""
CHI3_975 = 3.0575
"""sqrt of the 97.5 % quantile of chi-square with 3 degrees of freedom: inlier radius in sigmas."""
CHI3_MEDIAN = 1.5382
"""sqrt of the median of chi-square with 3 degrees of freedom: median 3-D error in sigmas."""
TRUNCATED_VARIANCE = 0.92723
"""E[r^2 | r <= CHI3_975 sigma] / (3 sigma^2) for 3-D Gaussian errors (scipy.stats.chi2)."""


@dataclass(frozen=True, kw_only=True, eq=False)
class Similarity:
    """x_plan = scale * rotation @ x_model + translation_m."""

    scale: float
    rotation: np.ndarray
    translation_m: np.ndarray

    def points(self, x: np.ndarray) -> np.ndarray:
        """(k, 3) -> (k, 3)."""
        return self.scale * np.asarray(x, float) @ self.rotation.T + self.translation_m

    def rotations(self, r: np.ndarray) -> np.ndarray:
        """(n, 3, 3) camera-to-world rotations -> the same cameras in the plan frame."""
        return np.einsum("ij,njk->nik", self.rotation, r)

    @staticmethod
    def of(sim: pycolmap.Sim3d) -> "Similarity":
        return Similarity(scale=float(sim.scale), rotation=np.asarray(sim.rotation.matrix()),
                          translation_m=np.asarray(sim.translation, float))


@dataclass(frozen=True, kw_only=True, eq=False)
class Alignment:
    """The fit of the consistent majority: ``inliers`` (n,) bool, ``residuals_m`` (n,) distances
    after the fit, ``threshold_m`` the inlier radius the data's own scatter gave, ``sigma_m``
    the per-axis scatter of the inliers."""

    similarity: Similarity
    inliers: np.ndarray
    residuals_m: np.ndarray
    threshold_m: float
    sigma_m: float


def align_similarity(model_m: np.ndarray, plan_m: np.ndarray, max_inlier_m: float,
                     min_inlier_m: float = 0.0) -> Alignment | None:
    """Least-median-of-squares similarity (Rousseeuw) between corresponding centres, refined by
    least squares on its inliers; None below 3 pairs or when no three pairs span a triangle.

    The inlier radius comes from the inliers' own scatter (97.5 % of a 3-D Gaussian), clipped to
    [min_inlier_m, max_inlier_m]: a threshold as wide as the placement tolerance would let the
    fit spread a few bad cameras' error over all of them (issue 18). pycolmap's LO-RANSAC needs
    that threshold before it starts, so the search is written here; each candidate and the
    refinement are pycolmap's closed-form fit. Deterministic: no seed changes the answer
    for up to ~27 cameras (every subset is tried), a fixed one above."""
    model_m = np.asarray(model_m, float).reshape(-1, 3)
    plan_m = np.asarray(plan_m, float).reshape(-1, 3)
    n = len(model_m)
    if n < 3:
        return None
    best = _least_median(model_m, plan_m)
    if best is None:
        return None
    sim, residuals = best
    scatter = np.median(residuals) / CHI3_MEDIAN * (1.0 + 5.0 / max(n - 3, 1))
    inliers = residuals <= np.inf
    for _ in range(10):
        threshold = float(np.clip(CHI3_975 * scatter, min_inlier_m, max_inlier_m))
        new = residuals <= threshold
        refit = pycolmap.estimate_sim3d(model_m[new], plan_m[new]) if new.sum() >= 3 else None
        if refit is None or not refit.scale > 0:
            break
        sim = Similarity.of(refit)
        residuals = np.linalg.norm(sim.points(model_m) - plan_m, axis=1)
        scatter = _sigma(residuals[new])
        if np.array_equal(new, inliers):
            break
        inliers = new
    threshold = float(np.clip(CHI3_975 * scatter, min_inlier_m, max_inlier_m))
    inliers = residuals <= threshold
    return Alignment(similarity=sim, inliers=inliers, residuals_m=residuals,
                     threshold_m=threshold, sigma_m=_sigma(residuals[inliers]))


def _sigma(inlier_residuals_m: np.ndarray) -> float:
    """Per-axis scatter from 3-D residuals cut at CHI3_975 sigmas (7 fitted parameters; the
    cut's lost tail put back by TRUNCATED_VARIANCE)."""
    k = len(inlier_residuals_m)
    return float(np.sqrt(np.sum(inlier_residuals_m ** 2) / max(3 * k - 7, 1) / TRUNCATED_VARIANCE))


def _least_median(model_m: np.ndarray, plan_m: np.ndarray) -> tuple[Similarity, np.ndarray] | None:
    """The 3-pair fit with the smallest median residual over all pairs, and its residuals."""
    n = len(model_m)
    if n <= 27:  # C(27, 3) = 2925 <= MAX_SUBSETS
        subsets = np.array(list(combinations(range(n), 3)))
    else:
        rng = np.random.default_rng(0)
        subsets = np.array([rng.choice(n, 3, replace=False) for _ in range(MAX_SUBSETS)])
    best, best_median = None, np.inf
    for idx in subsets:
        found = pycolmap.estimate_sim3d(model_m[idx], plan_m[idx])
        if found is None or not found.scale > 0:
            continue
        sim = Similarity.of(found)
        residuals = np.linalg.norm(sim.points(model_m) - plan_m, axis=1)
        median = float(np.median(residuals))
        if median < best_median:
            best, best_median = (sim, residuals), median
    return best


def rotation_errors_deg(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(n,) angles of a[i]^T b[i] for two (n, 3, 3) stacks of rotations."""
    relative = np.einsum("nji,njk->nik", a, b)
    cos = (np.trace(relative, axis1=1, axis2=2) - 1.0) / 2.0
    return np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))
