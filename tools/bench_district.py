"""Benchmark district planning: >= 50 Helsinki buildings end to end on an embedded Dask
LocalCluster (time per stage), why patches stay unseen, the sub-problem phase on 1 and 2 workers
(parallel efficiency), and a projection for 1,000 buildings on 32 workers from the measured
per-building cost. Each run appends one record (with the load average) to the JSON-lines file:

    nice -n 10 python tools/bench_district.py --repeats 2
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import statistics
import subprocess
import time
from pathlib import Path

import numpy as np

from vcpp.model.mission import parse_mission
from vcpp.pipeline import build_scene, build_stages, context
from vcpp.plugins import load_plugins

ROOT = Path(__file__).resolve().parents[1]
HELSINKI = ROOT.parent / "shared" / "data" / "osm" / "helsinki" / "Helsinki.osm.pbf"
BBOX = [60.1650, 24.9420, 60.1690, 24.9500]  # around the Esplanadi: 86 buildings in 22 blocks


SAMPLERS = {  # --sampler: the mission's sampler table, and the [district] fallback_sampler
    "offset": ({"name": "offset", "distance_m": 12.0}, None),
    "dilation": ({"name": "dilation", "count": 400, "depth_min_m": 4.0, "depth_max_m": 20.0}, None),
    "offset+dilation": ({"name": "offset", "distance_m": 12.0},
                        {"name": "dilation", "count": 400, "depth_min_m": 4.0, "depth_max_m": 20.0}),
}


def mission(target_patches: int, sampler: str = "dilation", bbox: list[float] = BBOX):
    table, fallback = SAMPLERS[sampler]
    raw = {
        "seed": 16,
        "target": {"name": "osm", "file": str(HELSINKI), "bbox_latlon_deg": list(bbox)},
        "camera": {"width_px": 3000, "height_px": 2000, "focal_35mm_mm": 20.0, "depth_min_m": 2.0,
                   "depth_max_m": 40.0, "max_incidence_deg": 75.0},
        "requirement": {"multiplicity": 1, "ratio": 0.9},
        "patches": {"name": "uniform", "target_patches": target_patches},
        "sampler": table,
        "solver": {"name": "greedy"},
        "platform": {"name": "multirotor", "clearance_m": 3.0, "min_altitude_m": 3.0, "max_altitude_m": 120.0},
        "district": {"workers": 2, **({"fallback_sampler": fallback} if fallback else {})},
    }
    return parse_mission(raw, ROOT / "tools" / "_work" / "district.toml")


def unseen_reasons(plan, m) -> dict:
    """Why the district's patches no chosen viewpoint sees stay unseen: a wall strip whose centre
    is below the platform's minimum altitude (an offset candidate there is not admissible), a
    patch facing another surface closer than 12 m + the clearance along its normal (a courtyard
    or a narrow gap: the offset candidate falls inside it), else other (occlusion, incidence)."""
    from trimesh.ray.ray_triangle import RayMeshIntersector

    p, counts = plan.patches, plan.coverage.per_patch_count
    unseen = np.flatnonzero(counts < m.requirement.multiplicity)
    normals, centres = p.normals[unseen], p.centers_m[unseen]
    platform = m.stages["platform"].options
    low = (np.abs(normals[:, 2]) < 0.7) & (centres[:, 2] < (plan.scene.ground_z_m or 0.0) + platform["min_altitude_m"])
    free = np.full(len(unseen), np.inf)
    if len(unseen):
        hits, rays, _ = RayMeshIntersector(plan.scene.solids).intersects_location(
            centres + 0.05 * normals, normals, multiple_hits=False)
        np.minimum.at(free, rays, np.linalg.norm(hits - centres[rays], axis=1))
    blocked = ~low & (free < 12.0 + platform["clearance_m"])
    small = [t["name"] for t in plan.info["district"]["targets"] if not t["met"]]
    return {"patches": len(p), "unseen": len(unseen), "wall_below_min_altitude": int(low.sum()),
            "facing_a_surface_within_offset": int(blocked.sum()), "other": int((~low & ~blocked).sum()),
            "subproblems_not_met": small}


def subproblem_phase(m, subs, workers: int) -> dict:
    """The sub-problem phase on a warm LocalCluster of ``workers`` processes: every worker has
    imported vcpp and compiled the visibility kernels (one small sub-problem each) before the
    clock starts, so the figure is the phase itself, not process start-up."""
    from distributed import Client, LocalCluster

    from vcpp_district.engine import run_subproblems
    from vcpp_district.options import DistrictOptions
    from vcpp_district.subproblem import solve_subproblem

    smallest = min(subs, key=lambda s: s.scene.targets[0].area)
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                      host="127.0.0.1") as cluster, Client(cluster) as client:
        for addr in client.scheduler_info()["workers"]:
            client.submit(solve_subproblem, m, smallest, workers=[addr], pure=False).result()
        t0 = time.perf_counter()
        fallback = DistrictOptions(**m.raw["district"]).fallback_spec()
        results, how = run_subproblems(m, subs, cluster.scheduler_address, fallback=fallback)
        wall = time.perf_counter() - t0
    chosen = np.concatenate([r.chosen.positions_m for r in results])
    return {"workers": workers, "wall_s": wall, "engine": how["engine"],
            "cpu_s_per_subproblem": [r.cpu_s for r in results],
            "chosen_hash": hashlib.sha256(np.round(chosen, 9).tobytes()).hexdigest()[:16]}


def balance_bound(cpu_s: list[float], workers: int) -> float:
    """Best parallel efficiency the task sizes allow: total CPU / (workers x the makespan of the
    longest-task-first schedule of the measured per-sub-problem CPU times)."""
    loads = [0.0] * workers
    for c in sorted(cpu_s, reverse=True):
        loads[loads.index(min(loads))] += c
    return sum(cpu_s) / (workers * max(loads))


def main() -> None:
    from vcpp_district.decompose import decompose
    from vcpp_district.options import DistrictOptions
    from vcpp_district.planner import plan_district

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--target-patches", type=int, default=300)
    ap.add_argument("--repeats", type=int, default=1,
                    help="1- and 2-worker runs of the sub-problem phase, interleaved (0: end to end only)")
    ap.add_argument("--bbox", type=float, nargs=4, default=BBOX, metavar=("S", "W", "N", "E"),
                    help="the district's bounding box (lat, lon degrees)")
    ap.add_argument("--sampler", choices=sorted(SAMPLERS), default="dilation",
                    help="the sub-problems' sampler (offset+dilation: offset, dilation where offset misses)")
    ap.add_argument("--json", type=Path, default=ROOT / "tools" / "results" / "district.jsonl",
                    help="JSON-lines records, appended")
    args = ap.parse_args()
    m = mission(args.target_patches, args.sampler, args.bbox)
    load_start = os.getloadavg()

    t0 = time.perf_counter()
    plan = plan_district(m, options=DistrictOptions(**m.raw["district"]))
    end_to_end_s = time.perf_counter() - t0
    d = plan.info["district"]
    n_buildings = plan.scene.summary.figures["targets"]

    stages = build_stages(m, load_plugins())
    scene = build_scene(m, stages, context(m))
    subs = decompose(scene, d["reach_m"])
    phases = {1: [], 2: []}
    for _ in range(args.repeats):
        for w in (1, 2):
            phases[w].append(subproblem_phase(m, subs, w))
    t1 = statistics.median(p["wall_s"] for p in phases[1]) if args.repeats else None
    t2 = statistics.median(p["wall_s"] for p in phases[2]) if args.repeats else None
    same = len({p["chosen_hash"] for p in phases[1] + phases[2]}) == 1 if args.repeats else None

    cpu = [c for p in phases[1] for c in p["cpu_s_per_subproblem"]] or [t["cpu_s"] for t in d["targets"]]
    per_building_cpu_s = sum(cpu) / max(args.repeats, 1) / n_buildings
    serial_s = sum(v for k, v in plan.timings_s.items() if k != "subproblems")
    per_building_serial_s = serial_s / n_buildings
    projection = {
        "buildings": 1000, "workers": 32,
        "subproblems_s": per_building_cpu_s * 1000 / 32,
        "serial_steps_s_linear": per_building_serial_s * 1000,
        "serial_steps_s_per_building": per_building_serial_s,
        "note": "sub-problems: measured CPU per building x 1000 / 32 workers (perfect balance); "
                "serial steps (target, decompose, merge, route): their measured wall time per building x 1000, "
                "linear (the tour's 2-opt is quadratic in the viewpoints but took < 0.1 s here)",
    }
    record = {
        "utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()), "commit": _commit(),
        "load_avg_start": load_start, "load_avg_end": os.getloadavg(), "cpus": os.cpu_count(),
        "sampler": args.sampler, "sampler_table": m.raw["sampler"], "district_table": m.raw["district"],
        "bbox_latlon_deg": list(args.bbox), "buildings": n_buildings, "subproblems": d["subproblems"],
        "target_patches_per_subproblem": args.target_patches, "patches": len(plan.patches),
        "end_to_end_s": end_to_end_s, "timings_s": dict(plan.timings_s),
        "subproblem_stage_s": d["subproblem_stage_s"], "subproblem_cpu_s": d["subproblem_cpu_s"],
        "pooled_viewpoints": d["pooled_viewpoints"], "merged_viewpoints": d["merged_viewpoints"],
        "coverage_met": bool(plan.coverage.met), "covered_ratio": plan.coverage.covered_ratio,
        "pooled_covered_ratio": float((np.asarray(plan.visibility.sum(axis=0)).ravel() >= 1).mean()),
        "subproblems_met": sum(t["met"] for t in d["targets"]), "targets": d["targets"],
        "unseen": unseen_reasons(plan, m),
        "route_total_s": plan.route.total_s,
        "phase_1_worker_s": [p["wall_s"] for p in phases[1]], "phase_2_workers_s": [p["wall_s"] for p in phases[2]],
        "parallel_efficiency": t1 / (2 * t2) if args.repeats else None, "same_results_1_and_2_workers": same,
        "balance_bound_2_workers": balance_bound(cpu[:len(subs)], 2),
        "per_building_cpu_s": per_building_cpu_s, "projection": projection,
    }
    print(json.dumps({k: v for k, v in record.items() if k not in ("phase_1_worker_s", "phase_2_workers_s", "targets")},
                     indent=1, default=float))
    with args.json.open("a") as log:
        log.write(json.dumps(record, default=float) + "\n")
    print(f"appended to {args.json}")


def _commit() -> str:
    run = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True, text=True)
    return run.stdout.strip()


if __name__ == "__main__":
    main()
