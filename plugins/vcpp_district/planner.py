"""A district mission end to end: scene, decomposition, sub-problems (on Dask), merge, route."""

from __future__ import annotations

import time

from vcpp import __version__
from vcpp.errors import MissionError
from vcpp.model.mission import Mission
from vcpp.model.plan import Plan
from vcpp.pipeline import Timer, build_scene, context, make_stage, mission_stages
from vcpp.plugins import Plugins
from vcpp.progress import Progress

from vcpp_district.decompose import decompose
from vcpp_district.engine import Report, run_subproblems
from vcpp_district.merge import merge_and_route
from vcpp_district.options import DistrictOptions


def plan_district(mission: Mission, plugins: Plugins | None = None, options: DistrictOptions | None = None,
                  progress: Progress | None = None, report: Report | None = None) -> Plan:
    """The district plan; the same for any ``options.scheduler`` / ``workers`` given the mission's seed."""
    options = options or DistrictOptions()
    built = mission_stages(mission, plugins)
    plugins, stages = built.plugins, built.stages
    ctx = context(mission, progress, built.uses)
    timer = Timer()
    with timer("target"):
        scene = build_scene(mission, stages, ctx)
    least_m = mission.camera.depth_max_m + float(getattr(stages["platform"].options, "clearance_m", 0.0))
    if options.reach_m is not None and options.reach_m < least_m:
        raise MissionError("district.reach_m", f"{options.reach_m:g} m is less than the camera's depth_max_m + the "
                           f"platform's clearance_m ({least_m:g} m): sub-problems would miss occluders")
    reach_m = options.reach_m or least_m
    if options.fallback_spec() is not None:  # a bad table fails here, not in every worker
        make_stage(plugins.samplers, options.fallback_spec())
    with timer("decompose"):
        subs = decompose(scene, reach_m)
    t0 = time.perf_counter()
    with timer("subproblems"):
        results, how = run_subproblems(mission, subs, options.scheduler, options.workers, progress, report,
                                     options.fallback_spec())
    sub_wall_s = time.perf_counter() - t0
    patches, pooled, visibility, selection, route, coverage = merge_and_route(
        mission, stages, scene, results, ctx, timer)
    per_stage: dict[str, float] = {}
    for r in results:
        for k, v in r.timings_s.items():
            per_stage[k] = per_stage.get(k, 0.0) + v
    district = {
        **how, "subproblems": len(subs), "reach_m": reach_m, "subproblems_wall_s": sub_wall_s,
        "subproblem_stage_s": per_stage, "subproblem_cpu_s": sum(r.cpu_s for r in results),
        "pooled_viewpoints": len(pooled), "merged_viewpoints": int(len(selection.chosen)),
        "all_subproblems_met": all(r.met for r in results),
        "targets": [{"name": r.name, "patches": len(r.patches), "candidates": r.candidates,
                     "chosen": len(r.chosen), "met": r.met, "sampler": r.sampler, "cpu_s": round(r.cpu_s, 3)} for r in results],
    }
    return Plan(mission=mission, scene=scene, patches=patches, camera=mission.camera,
                requirement=mission.requirement, candidates=pooled, visibility=visibility,
                selection=selection, route=route, coverage=coverage,
                stages={k: s.describe() for k, s in stages.items()}, timings_s=dict(timer.seconds),
                info={"vcpp_version": __version__, "n_candidates": len(pooled), "district": district})
