"""Benchmark of the `recon` check: a box building, ~40 planned views at 800 x 600, end to end,
or the checks of missions (planned, then checked as `vcpp plan` does).

Usage: python tools/bench_recon.py [--views 40] [--width 800] [--height 600] [--repeat 1]
           [--seeds 5] [--json tools/results/recon/box.json]
       python tools/bench_recon.py --missions missions/50_*.toml ... [--json FILE]
       python tools/bench_recon.py --refit MODEL_DIR --plan PLAN_DIR
Prints per-stage wall times (median over repeats), the process CPU time, and the scores; with
--seeds N every check runs N SfM seeds (repeats = N, rematch) and each seed's scores are kept."""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np
import trimesh

from vcpp.model.patches import Patches
from vcpp.model.scene import Scene
from vcpp.model.viewpoints import rotations_looking
from vcpp.stages import run_check
from vcpp.planfile import SCENE_FILES, write_scene_files
from vcpp.plugins import load_plugins
from vcpp.stages import StageContext

BOX_M = (20.0, 12.0, 10.0)


def box_plan(folder: Path, views: int, width_px: int, height_px: int) -> Path:
    """Two rings of views (radius 30 m, 4 m and 16 m up) around a 20 x 12 x 10 m box."""
    box = trimesh.creation.box(extents=BOX_M)
    box.apply_translation([0.0, 0.0, BOX_M[2] / 2])
    v, f = trimesh.remesh.subdivide_to_size(box.vertices, box.faces, max_edge=1.0)
    tri = v[f]
    normals = trimesh.triangles.normals(tri)[0]
    keep = normals[:, 2] > -0.5
    write_scene_files(Scene(targets=(box,), ground_z_m=0.0),
                      Patches(triangles_m=tri[keep], normals=normals[keep], part=np.zeros(keep.sum(), int)),
                      folder)
    per_ring = views // 2
    rows = []
    for ring, h in enumerate((4.0, 16.0)):
        for k in range(per_ring if ring == 0 else views - per_ring):
            a = 2 * math.pi * (k + 0.5 * ring) / per_ring
            p = np.array([30 * math.cos(a), 30 * math.sin(a), h])
            r = rotations_looking(np.array([0.0, 0.0, 4.5]) - p)[0]
            rows.append({"id": f"vp{len(rows):04d}", "position_m": p.tolist(), "rotation": r.tolist()})
    fx = width_px / (2 * math.tan(math.radians(35.0)))
    plan = {"camera": {"width_px": width_px, "height_px": height_px, "fx_px": fx, "fy_px": fx,
                       "cx_px": width_px / 2, "cy_px": height_px / 2, "depth_min_m": 1.0,
                       "depth_max_m": 80.0, "max_incidence_deg": 75.0},
            "requirement": {"multiplicity": 2, "ratio": 1.0}, "viewpoints": rows,
            "scene": {**SCENE_FILES, "has_obstacles": False, "ground_z_m": 0.0}}
    (folder / "plan.json").write_text(json.dumps(plan))
    return folder


def run_once(args) -> dict:
    checker_cls = load_plugins().checkers.get("recon")
    options = checker_cls.Options(max_image_side_px=max(args.width, args.height),
                                  max_features=args.features,
                                  sift_upsample_below_px=10**6 if args.upsample else 1,
                                  repeats=args.seeds, rematch=args.seeds > 1, threads=args.threads,
                                  init_min_inliers=args.init_min_inliers,
                                  register_min_inliers=args.register_min_inliers, keep_images=False)
    with tempfile.TemporaryDirectory() as tmp:
        plan = box_plan(Path(tmp) / "plan", args.views, args.width, args.height)
        cpu0, wall0 = os.times(), time.perf_counter()
        report = run_check(checker_cls(options), plan, None, Path(tmp) / "out",
                                            StageContext(mission_dir=Path(tmp), rng=np.random.default_rng(1)))
        wall, cpu1 = time.perf_counter() - wall0, os.times()
    return record(report, wall, (cpu1.user - cpu0.user) + (cpu1.system - cpu0.system))


def run_mission(path: Path, overrides: dict | None = None) -> dict:
    """Plan the mission and run its recon check as `vcpp plan` does (its options changed by
    ``overrides``); the check's record."""
    import dataclasses

    from vcpp.model.mission import load_mission
    from vcpp.outputs import run_checks, write_outputs
    from vcpp.pipeline import context, run

    plugins = load_plugins()
    mission = load_mission(path)
    checks = tuple(dataclasses.replace(c, options={**c.options, **(overrides or {})})
                   for c in mission.checks if c.name == "recon")  # the other checks are not timed
    mission = dataclasses.replace(mission, checks=checks)
    with tempfile.TemporaryDirectory() as tmp:
        plan = run(mission, plugins)
        write_outputs(plan, Path(tmp), plugins)
        cpu0, wall0 = os.times(), time.perf_counter()
        (report,) = run_checks(plan, Path(tmp), plugins, context(mission))
        wall, cpu1 = time.perf_counter() - wall0, os.times()
    return {"mission": path.name, "overrides": overrides or {}, **record(report, wall, (cpu1.user - cpu0.user) + (cpu1.system - cpu0.system))}


def refit(model_dir: Path, plan_dir: Path) -> dict:
    """One model scored by the check's fit, and by the fit it replaced (pycolmap's LO-RANSAC
    with the placement tolerance as its inlier radius, seeds 0-4): placed cameras, errors."""
    import pycolmap

    from vcpp_recon.colmap_model import read_models
    from vcpp_recon.evaluate import ScoreSettings, evaluate
    from vcpp_recon.names import ViewpointNames
    from vcpp_recon.plan_input import load_plan

    plan, (model, *_) = load_plan(plan_dir), read_models(model_dir)
    m = evaluate(plan, [model], ScoreSettings()).metrics
    tol = m["tolerances"]["position_m"]
    names = ViewpointNames(plan.ids)
    pairs = [(k, names.match(n)) for k, n in enumerate(model.names) if names.match(n) is not None]
    src = model.centres_m[[k for k, _ in pairs]]
    dst = plan.viewpoints.positions_m[[v for _, v in pairs]]
    old = []
    for seed in range(5):
        options = pycolmap.RANSACOptions()
        options.max_error, options.random_seed = tol, seed
        sim = pycolmap.estimate_sim3d_robust(src, dst, options)["tgt_from_src"]
        errors = np.linalg.norm(np.array([sim * c for c in src]) - dst, axis=1)
        old.append({"seed": seed, "placed_by_position": int(np.sum(errors <= tol)),
                    "median_error_m": float(np.median(errors)), "max_error_m": float(errors.max())})
    errors = [v["position_error_m"] for v in m["viewpoints"] if v["position_error_m"] is not None]
    return {"model": str(model_dir), "tolerance_m": tol, "registered": m["registered"],
            "check_fit": {"placed": m["placed"], "median_error_m": float(np.median(errors)),
                          "max_error_m": float(max(errors)), "misplaced": m["misplaced"],
                          "inlier_threshold_m": m["alignment"]["inlier_threshold_m"],
                          "inliers": m["alignment"]["inliers"]},
            "tolerance_radius_fit": old}


def record(report, wall: float, cpu: float) -> dict:
    m = report.metrics
    score_s = wall - sum(m["timings_s"].values())
    return {"wall_s": wall, "cpu_s": cpu, "passed": report.passed, "verdict": report.lines[-2],
            "runs": m.get("runs", []), "load_average": os.getloadavg()[0],
            **{f"{k}_s": v for k, v in m["timings_s"].items()}, "score_s": score_s,
            "registered": m["registered"], "placed": m["placed"], "models": m["models"],
            "points": m["points"], "recall_2pct": m["surface"][-1]["recall"],
            "precision_2pct": m["surface"][-1]["precision"],
            "median_position_error_m": (m["position_error_m"] or {}).get("median")}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--views", type=int, default=40)
    parser.add_argument("--width", type=int, default=800)
    parser.add_argument("--height", type=int, default=600)
    parser.add_argument("--features", type=int, default=2000)
    parser.add_argument("--upsample", action="store_true", help="SIFT on 2x upsampled images")
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--seeds", type=int, default=1, help="SfM seeds per check (repeats, rematch)")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--init-min-inliers", type=int, default=100)
    parser.add_argument("--register-min-inliers", type=int, default=30)
    parser.add_argument("--missions", type=Path, nargs="*", default=None)
    parser.add_argument("--json", type=Path, default=None, help="write the raw records here")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="with --missions: change a recon check option (TOML value)")
    parser.add_argument("--format", type=Path, nargs="*", default=None,
                        help="print the seed table of --missions record files")
    parser.add_argument("--refit", type=Path, default=None, help="a COLMAP model to score both ways")
    parser.add_argument("--plan", type=Path, default=None, help="the plan folder --refit scores against")
    args = parser.parse_args()
    if args.format:
        print(seed_table([r for f in args.format for r in json.loads(f.read_text())]))
        return
    if args.refit:
        result = refit(args.refit, args.plan)
        print(json.dumps(result, indent=1))
        write_records(args.json, [result])
        return
    if args.missions:
        import tomllib

        overrides = {k: tomllib.loads(f"v = {v}")["v"] for k, _, v in (o.partition("=") for o in args.set)}
        records = [run_mission(m, overrides) for m in args.missions]
        for r in records:
            print(f"{r['mission']}: {r['verdict']}  (wall {r['wall_s']:.0f} s, CPU {r['cpu_s']:.0f} s, load {r['load_average']:.1f})")
            for run in r["runs"]:
                print(f"  seed {run['seed']}: registered {run['registered']}, placed {run['placed']}, "
                      f"models {run['models']}, recall {run['recall']:.3f}, median error {run['median_position_error_m']}")
        write_records(args.json, records)
        return
    runs = [run_once(args) for _ in range(args.repeat)]
    write_records(args.json, runs)
    print(f"recon benchmark: {args.views} views at {args.width}x{args.height}, "
          f"{args.features} SIFT features max{', 2x upsampled' if args.upsample else ''}, {args.repeat} run(s); load average {os.getloadavg()[0]:.1f}")
    for key in runs[0]:
        values = [r[key] for r in runs if isinstance(r[key], (int, float)) and r[key] is not None]
        if values:
            print(f"  {key:26s} median {statistics.median(values):10.3f}   runs {[round(v, 3) for v in values]}")


def seed_table(records: list[dict]) -> str:
    """The five-seed table of BENCHMARKS.md from --missions records (min-max over the seeds)."""
    def span(runs, key, fmt):
        values = [r[key] for r in runs if r[key] is not None]
        if not values:
            return "-"
        lo, hi = format(min(values), fmt), format(max(values), fmt)
        return lo if lo == hi else f"{lo}-{hi}"

    rows = ["| mission | settings changed | verdict | registered | placed | models | recall at 2 % "
            "| median camera error | check CPU |", "|---|---|---|---|---|---|---|---|---|"]
    for r in records:
        runs = r["runs"]
        changed = ", ".join(f"{k} = {v}" for k, v in r.get("overrides", {}).items()) or "-"
        verdict = r["verdict"].removeprefix("recon: ").split(":")[0]
        rows.append(f"| {r['mission'][:2]} | {changed} | {verdict} | {span(runs, 'registered', 'd')} "
                    f"| {span(runs, 'placed', 'd')} | {span(runs, 'models', 'd')} "
                    f"| {span(runs, 'recall', '.3f')} | {span(runs, 'median_position_error_m', '.3f')} m "
                    f"| {r['cpu_s']:.0f} s |")
    return "\n".join(rows)


def write_records(path: Path | None, records: list[dict]) -> None:
    if path is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(records, indent=1, default=float))


if __name__ == "__main__":
    main()
