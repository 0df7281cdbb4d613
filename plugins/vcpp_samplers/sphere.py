"""The `sphere` sampler: cameras spread evenly on a sphere around the target, facing its centre."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from vcpp.model.viewpoints import Viewpoints
from vcpp.options import Annotated, Ge, Gt, Options
from vcpp.stages import SamplingProblem, StageBase, StageContext


def fibonacci_sphere(n: int, rotation_rad: float = 0.0) -> np.ndarray:
    """(n, 3) nearly uniform unit vectors (golden-angle spiral)."""
    k = np.arange(n) + 0.5
    z = 1.0 - 2.0 * k / n
    r = np.sqrt(1.0 - z * z)
    phi = math.pi * (3.0 - math.sqrt(5.0)) * k + rotation_rad
    return np.column_stack([r * np.cos(phi), r * np.sin(phi), z])


class SphereSampler(StageBase):
    """The view-sphere baseline: ``count`` points on a sphere centred on the target's bounding box,
    of radius ``radius_m`` (default: bounding radius + half the depth range's middle), all looking
    at the centre. Inadmissible points (below ground, inside solids) are dropped, so fewer than
    ``count`` may come back; the spiral's phase is random per seed."""

    name: ClassVar[str] = "sphere"

    @dataclass(frozen=True, kw_only=True)
    class Options(Options):
        count: Annotated[int, Ge(1)] = 500
        """points on the sphere before the inadmissible ones are dropped"""
        radius_m: Annotated[float, Gt(0)] | None = None
        """sphere radius around the bounding box's centre (none: bounding radius + half the middle of the camera's depth range)"""

    def sample(self, problem: SamplingProblem, ctx: StageContext) -> Viewpoints:
        lo, hi = problem.scene.target.bounds
        centre = (lo + hi) / 2.0
        cam = problem.camera
        radius = self.options.radius_m or (
            float(np.linalg.norm(hi - lo)) / 2.0 + 0.25 * (cam.depth_min_m + cam.depth_max_m))
        dirs = fibonacci_sphere(self.options.count, float(ctx.rng.uniform(0, 2 * math.pi)))
        positions = centre + radius * dirs
        keep = np.asarray(problem.admissible(positions), bool)
        return Viewpoints.looking(positions[keep], -dirs[keep])
