"""The `spiral` sampler: candidates on a helix around the target, looking at its axis.

It implements the `vcpp.stages.Sampler` Protocol: ``sample(problem, ctx) -> Viewpoints``."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from vcpp.model.viewpoints import Viewpoints
from vcpp.options import Annotated, Ge, Gt, Interval, Options
from vcpp.stages import SamplingProblem, StageBase, StageContext


class SpiralSampler(StageBase):
    """``count`` points on a helix of ``turns`` turns from just above the ground to above the
    top, at ``standoff_m`` outside the target's bounding circle (default: middle of the depth
    range), each looking at the nearest point of the target's vertical axis, tilted down by
    ``tilt_deg``."""

    name: ClassVar[str] = "spiral"

    @dataclass(frozen=True, kw_only=True)
    class Options(Options):
        count: Annotated[int, Ge(1)] = 300
        """points on the helix before the inadmissible ones are dropped"""
        turns: Annotated[float, Gt(0)] = 4.0
        """full turns of the helix from bottom to top"""
        standoff_m: Annotated[float, Gt(0)] | None = None
        """distance outside the target's bounding circle (none: middle of the camera's depth range)"""
        tilt_deg: Annotated[float, Interval(ge=-90, le=90)] = 15.0
        """camera tilt below the horizontal (negative: looking up)"""

    def sample(self, problem: SamplingProblem, ctx: StageContext) -> Viewpoints:
        lo, hi = problem.scene.target.bounds
        centre = (lo + hi) / 2.0
        cam = problem.camera
        standoff = self.options.standoff_m or 0.5 * (cam.depth_min_m + cam.depth_max_m)
        radius = float(np.linalg.norm(hi[:2] - lo[:2])) / 2.0 + standoff
        t = (np.arange(self.options.count) + ctx.rng.uniform()) / self.options.count
        angle = 2.0 * math.pi * self.options.turns * t
        z = lo[2] + t * (hi[2] - lo[2] + standoff * 0.5)
        positions = np.column_stack([centre[0] + radius * np.cos(angle), centre[1] + radius * np.sin(angle), z])
        inward = np.column_stack([-np.cos(angle), -np.sin(angle), np.zeros_like(angle)])
        tilt = math.radians(self.options.tilt_deg)
        directions = math.cos(tilt) * inward + math.sin(tilt) * np.array([0.0, 0.0, -1.0])
        keep = np.asarray(problem.admissible(positions), bool)
        return Viewpoints.looking(positions[keep], directions[keep])
