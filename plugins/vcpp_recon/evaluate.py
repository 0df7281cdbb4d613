"""Scoring a sparse reconstruction against the plan: cameras, models, surface coverage."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from vcpp.errors import InputFileError
from vcpp_recon.align import Similarity, align_similarity, rotation_errors_deg
from vcpp_recon.colmap_model import SparseModel
from vcpp_recon.names import ViewpointNames
from vcpp_recon.plan_input import PlanInput
from vcpp_recon.sides import side_groups
from vcpp_recon import surface


@dataclass(frozen=True, kw_only=True)
class ScoreSettings:
    position_tolerance_ratio: float = 0.02
    angle_tolerance_deg: float = 3.0
    tau_ratios: tuple[float, ...] = (0.01, 0.02)
    surface_samples: int = 20000
    crop_margin_ratio: float = 0.05
    min_inlier_ratio: float = 0.1
    """The fit's inlier radius never drops below this fraction of the position tolerance (a
    noise-free model would otherwise get a radius of ~0)."""


@dataclass(frozen=True, kw_only=True, eq=False)
class Evaluation:
    """``metrics`` is the JSON report; ``completeness`` (p,) per patch at the largest tau."""

    metrics: dict[str, Any]
    completeness: np.ndarray


def evaluate(plan: PlanInput, models: list[SparseModel], settings: ScoreSettings,
             assignment: dict[str, int] | None = None) -> Evaluation:
    """Score the largest model in ``models`` (largest first) against ``plan``. Images are the
    viewpoints their names say, or those ``assignment`` (image name -> index) gives.

    The model is put in the plan frame by a least-median similarity between matched camera
    centres whose inlier radius the inliers' own scatter sets (align.py).
    Precision: share of the sparse points near the target (its box grown by crop_margin_ratio,
    above the ground) within tau of the targets' or obstacles' surface. Recall: share of
    area-uniform samples on the patches within tau of a sparse point (Tanks and Temples).
    Deterministic (fixed sampling seed): one model gets one score however it reached here."""
    size_m = plan.target_size_m
    tol_m = settings.position_tolerance_ratio * size_m
    main = models[0] if models else None
    names = ViewpointNames(plan.ids) if assignment is None else _Assigned(assignment)
    matched, unmatched = _match(main, names)
    if main is not None and len(main.names) and not matched:
        raise InputFileError(
            f"no image name in the model matches a planned viewpoint id (model has "
            f"'{main.names[0]}', plan ids look like '{plan.ids[0] if plan.ids else '-'}')")
    cams, sim = _camera_scores(plan, main, matched, tol_m, settings)
    points = sim.points(main.points_m) if (sim is not None and main is not None) else np.zeros((0, 3))
    surf, completeness = _surface_scores(plan, points, size_m, settings, np.random.default_rng(0))
    metrics = {
        "planned": len(plan.ids), "target_size_m": size_m,
        "models": _independent_models(models), "model_sizes": [len(m.names) for m in models],
        "points": 0 if main is None else len(main.points_m),
        "mean_reprojection_error_px": None if main is None else _finite(main.mean_reprojection_error_px),
        "mean_track_length": None if main is None or not len(main.track_lengths)
        else float(main.track_lengths.mean()),
        **cams, **surf, "unmatched_images": unmatched,
    }
    return Evaluation(metrics=metrics, completeness=completeness)


class _Assigned:
    def __init__(self, assignment: dict[str, int]):
        self.assignment = assignment

    def match(self, image_name: str) -> int | None:
        return self.assignment.get(image_name)


def _match(main: SparseModel | None, names: "ViewpointNames | _Assigned") -> tuple[dict[int, int], list[str]]:
    """viewpoint index -> model image index, and the model's images that match no viewpoint."""
    matched: dict[int, int] = {}
    unmatched: list[str] = []
    for k, name in enumerate(() if main is None else main.names):
        v = names.match(name)
        if v is None:
            unmatched.append(name)
        else:
            matched[v] = k
    return matched, unmatched


def _camera_scores(plan: PlanInput, main: SparseModel | None, matched: dict[int, int],
                   tol_m: float, settings: ScoreSettings) -> tuple[dict[str, Any], Similarity | None]:
    """Per-viewpoint errors after the fit of the consistent majority; placed = within the
    tolerances on that fit (the fit itself never uses the tolerance as its inlier radius)."""
    n = len(plan.ids)
    vp = np.array(sorted(matched), int)
    mi = np.array([matched[v] for v in vp], int)
    fit = None
    if main is not None and len(vp) >= 3:
        fit = align_similarity(main.centres_m[mi], plan.viewpoints.positions_m[vp], max_inlier_m=tol_m,
                               min_inlier_m=settings.min_inlier_ratio * tol_m)
    sim = None if fit is None else fit.similarity
    pos_err, rot_err, inlier = np.full(n, np.nan), np.full(n, np.nan), np.zeros(n, bool)
    if fit is not None:
        pos_err[vp] = fit.residuals_m
        rot_err[vp] = rotation_errors_deg(sim.rotations(main.rotations[mi]), plan.viewpoints.rotations[vp])
        inlier[vp] = fit.inliers
    registered = np.zeros(n, bool)
    registered[vp] = True
    placed = registered & (pos_err <= tol_m) & (rot_err <= settings.angle_tolerance_deg)
    status = np.where(placed, "placed", np.where(registered, "misplaced", "missing"))
    per_view = [{"id": i, "status": str(s), "position_error_m": _finite(p),
                 "rotation_error_deg": _finite(r), "fit_inlier": bool(f)}
                for i, s, p, r, f in zip(plan.ids, status, pos_err, rot_err, inlier)]
    metrics = {
        "registered": int(registered.sum()), "registered_ratio": float(registered.mean()) if n else 0.0,
        "placed": int(placed.sum()), "placed_ratio": float(placed.mean()) if n else 0.0,
        "tolerances": {"position_m": tol_m, "angle_deg": settings.angle_tolerance_deg},
        "alignment": None if fit is None else {
            "method": "least-median similarity, least squares on its inliers",
            "scale": sim.scale, "rotation": sim.rotation.tolist(),
            "translation_m": sim.translation_m.tolist(), "inlier_threshold_m": fit.threshold_m,
            "inlier_sigma_m": fit.sigma_m, "inliers": int(fit.inliers.sum()),
            "outliers": [plan.ids[v] for v, f in zip(vp, fit.inliers) if not f],
            "inlier_rms_m": float(np.sqrt(np.mean(fit.residuals_m[fit.inliers] ** 2)))},
        "position_error_m": _summary(pos_err[registered]),
        "rotation_error_deg": _summary(rot_err[registered]),
        "missing": [i for i, s in zip(plan.ids, status) if s == "missing"],
        "misplaced": [i for i, s in zip(plan.ids, status) if s == "misplaced"],
        "viewpoints": per_view,
    }
    return metrics, sim


def _surface_scores(plan: PlanInput, points_m: np.ndarray, size_m: float, settings: ScoreSettings,
                    rng: np.random.Generator) -> tuple[dict[str, Any], np.ndarray]:
    samples = surface.sample_patches(plan.patches, rng, settings.surface_samples)
    taus_m = [r * size_m for r in settings.tau_ratios]
    crop = surface.in_crop(points_m, plan.scene.target.bounds, settings.crop_margin_ratio * size_m,
                           plan.scene.ground_z_m, max(taus_m))
    near = surface.distances_to_mesh(points_m[crop], plan.scene.solids)
    sample_d = surface.nearest_point_distances(samples.points_m, points_m)
    groups = side_groups(plan.patches)
    rows = []
    for ratio, tau in zip(settings.tau_ratios, taus_m):
        hit = sample_d <= tau
        precision = float(np.mean(near <= tau)) if len(near) else 0.0
        recall = float(hit.mean()) if len(hit) else 0.0
        by_side = {name: float(hit[mask[samples.patch]].mean()) for name, mask in groups.items()}
        rows.append({"tau_ratio": ratio, "tau_m": tau, "precision": precision, "recall": recall,
                     "f_score": surface.f_score(precision, recall), "recall_by_side": by_side})
    counts = np.bincount(samples.patch, minlength=len(plan.patches))
    hits = np.bincount(samples.patch, weights=sample_d <= max(taus_m), minlength=len(plan.patches))
    completeness = hits / np.maximum(counts, 1)
    return {"points_in_crop": int(crop.sum()), "surface": rows}, completeness


def _independent_models(models: list[SparseModel]) -> int:
    """Models that add at least 3 images no larger model has (COLMAP also keeps overlapping
    partial models; those do not split the reconstruction)."""
    seen: set[str] = set()
    count = 0
    for m in models:
        new = set(m.names) - seen
        if len(new) >= 3:
            count += 1
        seen |= set(m.names)
    return count


def _summary(values: np.ndarray) -> dict[str, float] | None:
    values = values[np.isfinite(values)]
    if not len(values):
        return None
    return {"median": float(np.median(values)), "mean": float(values.mean()),
            "max": float(values.max())}


def _finite(x: float) -> float | None:
    return float(x) if np.isfinite(x) else None
