"""Profile the district's serial global step (merge visibility, cover, travel model, route) on the
86-building Esplanadi district with the offset sampler (the most viewpoints; its coverage and
why patches stay unseen are recorded too, the baseline of the dilation sampler), and time the route
with the collider's inside() as a loop over parts (before #16) against the vectorised one, checking
that both give the same legs. Appends one JSON line (with the load average):

    nice -n 10 python tools/profile_district_merge.py
"""

from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))


def loop_inside(self, points):
    """The collider's inside() as it was: a box test per closed part in a Python loop."""
    points = np.asarray(points, float).reshape(-1, 3)
    out = np.zeros(len(points), bool)
    for part, (lo, hi) in zip(self._closed, self._closed_bounds):
        box = np.all((points >= lo) & (points <= hi), axis=1) & ~out
        if box.any():
            out[box] = np.asarray(part.contains(points[box]), bool)
    return out


def main() -> None:
    from bench_district import mission, unseen_reasons
    from vcpp.pipeline import Timer, build_stages, context
    from vcpp.plugins import load_plugins
    from vcpp.stages import CoverProblem, visibility_matrix
    from vcpp_district.options import DistrictOptions
    from vcpp_district.planner import plan_district
    from vcpp_multirotor.collision import SceneCollider

    load_start = os.getloadavg()
    m = mission(600, "offset")
    plan = plan_district(m, options=DistrictOptions(scheduler="serial"))
    pooled = plan.candidates

    def merge() -> tuple[dict, tuple]:
        """Fresh stages each time: the platform keeps its airspace and roadmap (with the point
        tests it made) between routes, which would make a second route cheaper."""
        stages, ctx, timer = build_stages(m, load_plugins()), context(m), Timer()
        with timer("merge_visibility"):
            vis = visibility_matrix(stages["visibility"], plan.scene, plan.patches, m.camera, pooled, ctx)
        with timer("merge_solver"):
            sel = stages["solver"].solve(CoverProblem(visibility=vis, requirement=m.requirement,
                                                      candidates=pooled, travel=None), ctx)
        with timer("travel_model"):
            travel = stages["platform"].travel_model(plan.scene, pooled, ctx)
        with timer("route"):
            route = stages["platform"].route(plan.scene, pooled, sel, travel, ctx)
        return dict(timer.seconds), (route.order.tolist(), [np.round(l.points_m, 9).tolist() for l in route.legs])

    vectorised, legs_new = merge()
    SceneCollider.inside = loop_inside
    looped, legs_old = merge()
    record = {"utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()), "load_avg_start": load_start,
              "load_avg_end": os.getloadavg(), "buildings": plan.scene.summary.figures["targets"],
              "target_meshes": len(plan.scene.targets), "obstacles": len(plan.scene.obstacles),
              "covered_ratio": plan.coverage.covered_ratio, "coverage_met": bool(plan.coverage.met),
              "subproblems_met": sum(t["met"] for t in plan.info["district"]["targets"]),
              "unseen": unseen_reasons(plan, m), "pooled_viewpoints": len(pooled), "routed_viewpoints": len(plan.route.order),
              "vectorised_inside_s": vectorised, "loop_inside_s": looped, "same_legs": legs_new == legs_old}
    print(json.dumps(record, indent=1))
    with (ROOT / "tools" / "results" / "district_merge.jsonl").open("a") as log:
        log.write(json.dumps(record) + "\n")


if __name__ == "__main__":
    main()
