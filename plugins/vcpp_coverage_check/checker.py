"""The `coverage` checker: claimed coverage against an independent re-count from the plan's files."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import numpy as np

from vcpp.errors import InputFileError
from vcpp.options import Annotated, Ge, Gt, Options
from vcpp.stages import CheckProblem, CheckReport, StageBase, StageContext

from vcpp_coverage_check.folder import read_plan_files
from vcpp_coverage_check.recount import recount, sample_distances

SHOWN = 10  # disagreeing patches listed by name


class CoverageChecker(StageBase):
    """``vcpp check coverage PLAN_DIR`` re-counts, from scene/*.ply and scene/patches.npz alone,
    how many chosen viewpoints see every patch (one ray per sample point and viewpoint against
    the target, obstacles and ground), and compares it with plan.json: fails when the covered
    ratio differs by more than ``tolerance_pp`` percentage points, or a sample point lies farther
    than ``surface_tolerance_m`` (default: 1 mm or 0.1 % of the target's size, the larger) from
    the written target surface."""

    name: ClassVar[str] = "coverage"

    @dataclass(frozen=True, kw_only=True)
    class Options(Options):
        tolerance_pp: Annotated[float, Ge(0)] = 0.5
        """largest accepted gap between the claimed and the re-counted covered ratio"""
        surface_tolerance_m: Annotated[float, Gt(0)] | None = None
        """farthest a patch sample point may lie from the written target surface (none: 1 mm or 0.1 % of the target's size, the larger)"""

    def check(self, problem: CheckProblem, ctx: StageContext) -> CheckReport:
        subject, plan_dir, out_dir = problem.subject, problem.plan_dir, problem.out_dir
        folder = Path(plan_dir) if plan_dir is not None else Path(subject)
        files = read_plan_files(folder)
        doc = files.doc
        try:
            camera, requirement, claimed = doc["camera"], doc["requirement"], doc["coverage"]
            rows = doc["viewpoints"]
            positions = np.array([r["position_m"] for r in rows], float).reshape(-1, 3)
            rotations = np.array([r["rotation"] for r in rows], float).reshape(-1, 3, 3)
            visibility = (doc.get("stages") or {}).get("visibility") or {}
            claimed_counts = np.asarray(claimed["per_patch_count"], int)
        except (KeyError, TypeError, ValueError) as exc:
            raise InputFileError(f"{folder / 'plan.json'}: malformed plan ({type(exc).__name__}: {exc})") from None
        if len(claimed_counts) != len(files.centres_m):
            raise InputFileError(f"{folder}: plan.json counts {len(claimed_counts)} patches, "
                                 f"scene/patches.npz holds {len(files.centres_m)}")
        test = visibility.get("test", "centre")
        counts = recount(files, camera, positions, rotations, test, bool(visibility.get("occlusion", True)))
        gamma = int(requirement["multiplicity"])
        ratio, claimed_ratio = float(np.mean(counts >= gamma)), float(claimed["covered_ratio"])
        distance = sample_distances(files)
        size = float(np.linalg.norm(files.target.extents))
        surface_tol = self.options.surface_tolerance_m or max(1e-3, 1e-3 * size)
        differ = np.flatnonzero(counts != claimed_counts)
        flipped = np.flatnonzero((counts >= gamma) != (claimed_counts >= gamma))
        gap_pp = 100.0 * abs(ratio - claimed_ratio)
        passed = gap_pp <= self.options.tolerance_pp and float(distance.max()) <= surface_tol
        lines = [f"covered ratio at gamma={gamma}: claimed {claimed_ratio:.2%}, recomputed {ratio:.2%} "
                 f"({gap_pp:.2f} pp apart, tolerance {self.options.tolerance_pp:g} pp); "
                 f"{len(rows)} viewpoints, {len(counts)} patches, test {test}",
                 f"{len(differ)} patches with a different count, {len(flipped)} of them on the other side of gamma",
                 f"sample points off the target surface: max {distance.max():.2e} m "
                 f"(tolerance {surface_tol:.2e} m)"]
        lines += [f"patch {i}: claimed {claimed_counts[i]}, recomputed {counts[i]}" for i in flipped[:SHOWN]]
        if ratio < float(requirement["ratio"]) <= claimed_ratio:
            lines.append(f"the plan claims its requirement ({float(requirement['ratio']):.2%}) is met; recomputed it is not")
        metrics = {"claimed_ratio": claimed_ratio, "recomputed_ratio": ratio, "gap_pp": gap_pp,
                   "tolerance_pp": self.options.tolerance_pp, "patches": int(len(counts)),
                   "viewpoints": int(len(rows)), "test": test, "patches_differing": int(len(differ)),
                   "patches_across_gamma": int(len(flipped)),
                   "disagreements": [{"patch": int(i), "claimed": int(claimed_counts[i]), "recomputed": int(counts[i])}
                                     for i in differ[:200]],
                   "sample_distance_max_m": float(distance.max()),
                   "sample_distance_p95_m": float(np.percentile(distance, 95)),
                   "surface_tolerance_m": surface_tol,
                   "recomputed_per_patch_count": counts.tolist()}
        return CheckReport(checker=self.name, passed=passed, metrics=metrics, lines=tuple(lines))
