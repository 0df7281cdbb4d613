"""viewpoints.csv: one row per chosen viewpoint in visiting order (position, direction, geo)."""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import numpy as np

from vcpp.geo import LocalFrame
from vcpp.model.plan import Plan
from vcpp.options import PLAIN_FILE_NAME, Annotated, Options
from vcpp.stages import ExportProblem, StageBase, StageContext
from vcpp.planfile import viewpoint_id

HEADER = ["id", "candidate", "east_m", "north_m", "up_m", "dir_e", "dir_n", "dir_u",
          "yaw_deg", "pitch_deg", "lat_deg", "lon_deg", "alt_m"]


class ViewpointsCsvExporter(StageBase):
    name: ClassVar[str] = "viewpoints-csv"

    @dataclass(frozen=True, kw_only=True)
    class Options(Options):
        filename: Annotated[str, PLAIN_FILE_NAME] = "viewpoints.csv"
        """name of the CSV file written in the plan folder"""

    def export(self, problem: ExportProblem, ctx: StageContext) -> list[Path]:
        plan, out_dir = problem.plan, problem.out_dir
        vps = plan.viewpoints
        d = vps.directions
        yaw = np.degrees(np.arctan2(d[:, 0], d[:, 1])) % 360.0  # compass heading, 0 = north
        pitch = np.degrees(np.arcsin(np.clip(d[:, 2], -1, 1)))  # negative = looking down
        geo = (LocalFrame(plan.scene.origin).to_geodetic(vps.positions_m) if plan.scene.origin
               else np.full((len(vps), 3), np.nan))
        path = out_dir / self.options.filename
        with path.open("w", newline="") as f:
            w = csv.writer(f)
            w.writerow(HEADER)
            for k, cand in enumerate(plan.route.order):
                p = vps.positions_m[k]
                w.writerow([viewpoint_id(k), int(cand), *_fmt(p, 4), *_fmt(d[k], 6), f"{yaw[k]:.3f}",
                            f"{pitch[k]:.3f}", *(_fmt(geo[k, :2], 9) + _fmt(geo[k, 2:], 3))])
        return [path]


def _fmt(values, digits: int) -> list[str]:
    return ["" if np.isnan(v) else f"{v:.{digits}f}" for v in values]
