"""plan.json (schema in docs/plan-json.md), plus the scene files beside it."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from vcpp import __version__
from vcpp.geo import LocalFrame
from vcpp.model.plan import Plan
from vcpp.options import Options
from vcpp.outputs import write_json_atomic
from vcpp.planfile import PLAN_FILE, SCENE_FILES, viewpoint_id, write_scene_files
from vcpp.stages import ExportProblem, StageBase, StageContext


class PlanJsonExporter(StageBase):
    """Writes plan.json and scene/{targets,obstacles,ground}.ply + scene/patches.npz."""

    name: ClassVar[str] = "plan-json"

    @dataclass(frozen=True, kw_only=True)
    class Options(Options):
        include_legs: bool = True
        """write every flight/tool-path leg's points and duration into plan.json's route"""

    def export(self, problem: ExportProblem, ctx: StageContext) -> list[Path]:
        plan, out_dir = problem.plan, problem.out_dir
        files = write_scene_files(plan.scene, plan.patches, out_dir)
        path = out_dir / PLAN_FILE
        write_json_atomic(path, plan_document(plan, self.options.include_legs))
        return [path, *files]


def plan_document(plan: Plan, include_legs: bool = True) -> dict[str, Any]:
    route, sel = plan.route, plan.selection
    doc = {
        "vcpp_version": __version__,
        "mission": dict(plan.mission.raw),
        "mission_file": str(plan.mission.path),
        "frame": plan.scene.origin.to_dict() if plan.scene.origin else None,
        "camera": plan.camera.to_dict(),
        "requirement": plan.requirement.to_dict(),
        "viewpoints": viewpoint_rows(plan),
        "coverage": coverage_section(plan),
        "cost": {"n_viewpoints": int(len(route.order)), "travel_s": route.travel_s,
                 "inspection_s": route.inspection_s, "total_s": route.total_s,
                 "path_length_m": route.path_length_m},
        "solver": {"status": sel.status, "ordered": sel.ordered, "objective": sel.objective,
                   "lower_bound": sel.lower_bound, "gap": sel.gap, "info": dict(sel.info)},
        "route": {"home_m": np.asarray(route.home_m).tolist()},
        "candidates": {"count": len(plan.candidates)},
        "scene": scene_section(plan),
        "patches": dict(plan.patches.info),  # numpy values are made plain by write_json_atomic
        "stages": dict(plan.stages),
        "timings_s": dict(plan.timings_s),
    }
    if route.platform_json is not None:
        doc["platform"] = dict(route.platform_json)
    if include_legs:
        doc["route"]["legs"] = [{"points_m": leg.points_m.tolist(), "duration_s": leg.duration_s}
                                for leg in route.legs]
    return doc


def scene_section(plan: Plan) -> dict[str, Any]:
    scene = plan.scene
    files = dict(SCENE_FILES)
    if not scene.obstacles:
        files.pop("obstacles_file")
    if scene.ground_z_m is None:
        files.pop("ground_file")
    section = {**files, "has_obstacles": bool(scene.obstacles), "ground_z_m": scene.ground_z_m,
               "target_names": list(scene.target_names), "obstacle_names": list(scene.obstacle_names),
               "target_faces": int(sum(len(m.faces) for m in scene.targets))}
    if scene.summary.diagnosis is not None:
        section["mesh_diagnosis"] = dict(scene.summary.diagnosis)
    return section


def viewpoint_rows(plan: Plan) -> list[dict[str, Any]]:
    vps = plan.viewpoints
    geo = LocalFrame(plan.scene.origin).to_geodetic(vps.positions_m) if plan.scene.origin else None
    rows = []
    for k, cand in enumerate(plan.route.order):
        row = {"id": viewpoint_id(k), "candidate": int(cand),
               "position_m": vps.positions_m[k].tolist(), "rotation": vps.rotations[k].tolist()}
        if geo is not None:
            row.update(lat_deg=float(geo[k, 0]), lon_deg=float(geo[k, 1]), alt_m=float(geo[k, 2]))
        rows.append(row)
    return rows


def coverage_section(plan: Plan) -> dict[str, Any]:
    cov = plan.coverage
    return {"patches": cov.n_patches, "covered_ratio": cov.covered_ratio, "met": cov.met,
            "multiplicity": plan.requirement.multiplicity,
            "unseeable_patches": int((~cov.seeable).sum()),
            "per_patch_count": cov.per_patch_count.tolist()}
