"""The `colmap` exporter: the planned cameras as a COLMAP text model, for known-pose triangulation."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

from vcpp.model.plan import Plan
from vcpp.options import Annotated, Check, Options
from vcpp.stages import ExportProblem, StageBase, StageContext
from vcpp.planfile import viewpoint_id
from vcpp_recon.colmap_text import write_model_text
from vcpp_recon.names import image_name


def is_inside_plan(folder: str) -> bool:
    return bool(folder) and not Path(folder).is_absolute() and ".." not in Path(folder).parts


class ColmapExporter(StageBase):
    """Writes ``<folder>/cameras.txt, images.txt, points3D.txt``; image names are
    ``<viewpoint id>.<image_ext>`` in visiting order (COLMAP image ids 1..n)."""

    name: ClassVar[str] = "colmap"

    @dataclass(frozen=True, kw_only=True)
    class Options(Options):
        folder: Annotated[str, Check(is_inside_plan, "a relative folder inside the plan")] = "colmap"
        """folder, inside the plan folder, that the COLMAP text model is written to"""
        image_ext: Annotated[str, Check(str.isalnum, "letters and digits only")] = "jpg"
        """file extension of the image names the model refers to (<viewpoint id>.<image_ext>)"""

    def export(self, problem: ExportProblem, ctx: StageContext) -> list[Path]:
        plan, out_dir = problem.plan, problem.out_dir
        ids = viewpoint_ids(plan)
        names = [image_name(i, self.options.image_ext) for i in ids]
        return write_model_text(plan.camera, plan.viewpoints, names, out_dir / self.options.folder)


def viewpoint_ids(plan: Plan) -> list[str]:
    """The ids plan.json gives the chosen viewpoints: vp0000, vp0001, ... in visiting order
    (the plan-json exporter's convention)."""
    return [viewpoint_id(k) for k in range(len(plan.route.order))]
