"""coverage.ply: the patches coloured by how many chosen viewpoints see them."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import numpy as np
import trimesh

from vcpp.model.plan import Plan
from vcpp.options import PLAIN_FILE_NAME, Annotated, Options
from vcpp.stages import ExportProblem, StageBase, StageContext

UNSEEN_RGB = (200, 30, 30)
SHORT_RGB = (240, 170, 40)


class CoveragePlyExporter(StageBase):
    """Red: seen by none; orange: seen, but fewer times than required; then light to dark green
    as the count rises past the multiplicity. The faces are the pieces of the target surface
    each patch stands for (or the patch triangles, for patches that are bare triangles)."""

    name: ClassVar[str] = "coverage-ply"

    @dataclass(frozen=True, kw_only=True)
    class Options(Options):
        filename: Annotated[str, PLAIN_FILE_NAME] = "coverage.ply"
        """name of the PLY file written in the plan folder"""

    def export(self, problem: ExportProblem, ctx: StageContext) -> list[Path]:
        plan, out_dir = problem.plan, problem.out_dir
        surface, counts = plan.patches.surface, plan.coverage.per_patch_count
        tri = plan.patches.triangles_m if surface is None else surface.triangles_m
        counts = counts if surface is None else counts[surface.patch]
        mesh = trimesh.Trimesh(tri.reshape(-1, 3), np.arange(len(tri) * 3).reshape(-1, 3), process=False)
        mesh.visual.face_colors = coverage_colors(counts, plan.requirement.multiplicity)
        path = out_dir / self.options.filename
        path.write_bytes(mesh.export(file_type="ply"))
        return [path]


def coverage_colors(counts: np.ndarray, multiplicity: int) -> np.ndarray:
    """(p, 4) uint8 RGBA per patch."""
    colors = np.zeros((len(counts), 4), np.uint8)
    colors[:, 3] = 255
    colors[counts == 0, :3] = UNSEEN_RGB
    short = (counts > 0) & (counts < multiplicity)
    colors[short, :3] = SHORT_RGB
    ok = counts >= multiplicity
    if ok.any():
        extra = np.clip((counts[ok] - multiplicity) / 4.0, 0.0, 1.0)[:, None]
        light, dark = np.array([150, 230, 150]), np.array([20, 110, 40])
        colors[ok, :3] = (light * (1 - extra) + dark * extra).astype(np.uint8)
    return colors
