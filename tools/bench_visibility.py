"""Benchmark: the pinhole visibility stage at ~2,500 patches x 3,000 candidates vs bare Embree,
and its growth with the scene on a row of 4 to 128 buildings.

Runs the whole stage (frustum, depth, incidence tests and occlusion rays) several times, as a first
call (a fresh model instance, which builds the occluders' Embree scene) and as a later round (the
sampler's rounds reuse it), interleaved with casting exactly the same occlusion rays straight into
Embree in the same process, and reports medians and their ratios.  Usage: python tools/bench_visibility.py [--repeats 5]

``--row 4,8,16,32,64,128``: a row of 20 x 30 x 15 m boxes 10 m apart, 600 patches and the offset
sampler's candidates (12 m) per building, mission 01's camera; per size, in a child process: the
stage's time per visible pair, the scan alone, tree nodes tested per camera and the peak memory.
``--baseline DIR`` runs each size a second time, side by side, with DIR first on the path (an
older ``vcpp_pinhole`` checked out there) and checks that both give the same matrix.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import math
import os
import resource
import statistics
import subprocess
import sys
import threading
import time
from pathlib import Path

import numba
import numpy as np

from vcpp.model.camera import Camera
from vcpp.model.requirement import Requirement
from vcpp.model.viewpoints import Viewpoints
from vcpp.plugins import load_plugins
from vcpp.stages import PatchProblem, SamplingProblem, visibility_matrix
from vcpp.testing import context, instantiate


def build(plugins):
    """A 40 x 30 x 60 m tower with a 20 m wing, ~2,500 patches, 3,000 candidates."""
    ctx = context(0)
    target = instantiate(plugins.targets.get("boxes"), {"boxes": [
        {"size_m": [40, 30, 60]}, {"size_m": [30, 20, 20], "center_xy_m": [30, 0]}]})
    scene = target.build(ctx)
    patches = instantiate(plugins.patchers.get("uniform"), {"target_patches": 2500}).patch(PatchProblem(scene=scene), ctx)
    camera = Camera.from_35mm(width_px=3000, height_px=2000, focal_35mm_mm=20.0, depth_min_m=1.0,
                              depth_max_m=50.0, max_incidence_rad=math.radians(80.0))
    platform = instantiate(plugins.platforms.get("multirotor"), {"clearance_m": 2.0})
    problem = SamplingProblem(scene=scene, patches=patches, camera=camera, requirement=Requirement(),
                              admissible=lambda p: platform.admissible(scene, p))
    near = instantiate(plugins.samplers.get("offset"), {"distance_m": 15.0}).sample(problem, ctx)
    far = instantiate(plugins.samplers.get("sphere"), {"count": 1400, "radius_m": 80.0}).sample(problem, ctx)
    cands = Viewpoints.concat([near, far])
    cands = cands.subset(np.arange(min(3000, len(cands))))
    return scene, patches, camera, cands


def same_rays(model, scene, patches, camera, cands):
    """The occlusion rays the stage casts, gathered chunk by chunk exactly as it does."""
    from vcpp_pinhole.frustum_jit import PointBlocks
    from vcpp_pinhole.occlusion import Occluders
    from vcpp_pinhole.pinhole import occluder_triangles

    occ = Occluders(occluder_triangles(scene))
    points, owner = model._test_points(patches)
    blocks = PointBlocks(points, patches.normals[owner])
    step = max(1, model.options.chunk_pairs // len(points))
    parts = [blocks.pairs(camera, cands.positions_m[s:s + step], cands.rotations[s:s + step],
                          occ.lift_m, occ.shift)[2] for s in range(0, len(cands), step)]
    return occ, tuple(np.concatenate([part[k] for part in parts]) for k in range(3))


def all_pair_rays(occ, patches, cands):
    """One occlusion ray per candidate-patch pair, as a test-every-pair loop (thesis Alg. 2)
    would cast, for the brute-force reference."""
    points = np.repeat(patches.centers_m[None], len(cands), axis=0).reshape(-1, 3)
    normals = np.repeat(patches.normals[None], len(cands), axis=0).reshape(-1, 3)
    eyes = np.repeat(cands.positions_m, len(patches), axis=0)
    return occ.rays(points, normals, eyes)


def threaded_embree(occ, rays, threads: int) -> None:
    """The rays in ``threads`` equal parts, cast at once (embreex releases the GIL)."""
    edges = np.linspace(0, len(rays[0]), threads + 1).astype(int)
    parts = [tuple(np.ascontiguousarray(r[a:b]) for r in rays) for a, b in zip(edges[:-1], edges[1:])]
    workers = [threading.Thread(target=occ.blocked, args=part) for part in parts[1:]]
    for w in workers:
        w.start()
    occ.blocked(*parts[0])
    for w in workers:
        w.join()


def timed(fn) -> tuple[float, float]:
    """Wall and CPU seconds of one call (CPU time is steadier on a shared machine)."""
    w, c = time.perf_counter(), time.process_time()
    fn()
    return time.perf_counter() - w, time.process_time() - c


def medians(samples: list[tuple[float, float]]) -> tuple[float, float]:
    return statistics.median(s[0] for s in samples), statistics.median(s[1] for s in samples)


def build_row(plugins, buildings: int):
    """A row of ``buildings`` 20 x 30 x 15 m boxes 10 m apart: 600 patches and the offset
    sampler's candidates at 12 m per building, mission 01's camera."""
    import trimesh

    from vcpp.model.scene import Scene

    ctx = context(0)
    boxes = []
    for i in range(buildings):
        box = trimesh.creation.box(extents=[20.0, 30.0, 15.0])
        box.apply_translation([30.0 * i, 0.0, 7.5])
        boxes.append(box)
    scene = Scene(targets=tuple(boxes), obstacles=(), ground_z_m=0.0,
                  target_names=tuple(f"b{i}" for i in range(buildings)))
    patches = instantiate(plugins.patchers.get("uniform"), {"target_patches": 600 * buildings}).patch(PatchProblem(scene=scene), ctx)
    camera = Camera.from_35mm(width_px=3000, height_px=2000, focal_35mm_mm=20.0, depth_min_m=1.0,
                              depth_max_m=30.0, max_incidence_rad=math.radians(80.0))
    platform = instantiate(plugins.platforms.get("multirotor"), {"clearance_m": 3.0})
    problem = SamplingProblem(scene=scene, patches=patches, camera=camera, requirement=Requirement(),
                              admissible=lambda p: platform.admissible(scene, p))
    cands = instantiate(plugins.samplers.get("offset"), {"distance_m": 12.0}).sample(problem, ctx)
    return scene, patches, camera, cands


def row_one(buildings: int, repeats: int) -> dict:
    """One row size, measured in this process: a JSON-able record."""
    plugins = load_plugins()
    scene, patches, camera, cands = build_row(plugins, buildings)
    cls = plugins.visibility_models.get("pinhole")
    ctx = context(0)
    vis = visibility_matrix(instantiate(cls), scene, patches, camera, cands, ctx)  # compile or cache load
    stage = medians([timed(lambda: visibility_matrix(instantiate(cls), scene, patches, camera, cands, ctx))
                     for _ in range(repeats)])
    from vcpp_pinhole.frustum_jit import PointBlocks

    blocks = PointBlocks(patches.centers_m, patches.normals)
    scan = medians([timed(lambda: blocks.scan(camera, cands.positions_m, cands.rotations))
                    for _ in range(repeats)])
    last = blocks.scan(camera, cands.positions_m, cands.rotations)
    tested = getattr(last, "tested", None)  # the tree walk's count (the dense scan has none)
    digest = hashlib.sha256(vis.indptr.tobytes() + vis.indices.tobytes()).hexdigest()[:16]
    return {"buildings": buildings, "patches": len(patches), "candidates": len(cands), "nnz": int(vis.nnz),
            "stage_wall_s": stage[0], "stage_cpu_s": stage[1], "scan_wall_s": scan[0], "scan_cpu_s": scan[1],
            "ns_per_visible_pair": stage[0] / max(1, vis.nnz) * 1e9, "blocks": len(blocks.blocks),
            "nodes_tested_per_camera": None if tested is None else tested / len(cands),
            "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, "matrix_sha": digest}


def row(sizes: list[int], repeats: int, baseline: Path | None, out: Path | None) -> None:
    """Each size in a child process (and again with the baseline's code), side by side."""
    records = []
    for n in sizes:
        for label, path in (("current", None), ("baseline", baseline)):
            if label == "baseline" and path is None:
                continue
            env = dict(os.environ)
            if path is not None:
                env["PYTHONPATH"] = f"{path}:{env.get('PYTHONPATH', '')}"
            done = subprocess.run([sys.executable, __file__, "--row-one", str(n), "--repeats", str(repeats)],
                                  env=env, capture_output=True, text=True, check=True)
            rec = dict(json.loads(done.stdout.strip().splitlines()[-1]), code=label)
            records.append(rec)
            print(f"{label:8} {n:4} buildings: {rec['patches']:6} patches, {rec['candidates']:6} candidates, "
                  f"{rec['nnz']:9,} visible pairs; stage {rec['stage_wall_s']:.3f} s "
                  f"({rec['ns_per_visible_pair']:.0f} ns/pair), scan {rec['scan_wall_s']:.3f} s, "
                  f"nodes/camera {rec['nodes_tested_per_camera']}, peak {rec['peak_rss_mb']:.0f} MB, "
                  f"matrix {rec['matrix_sha']}", flush=True)
        if out is not None:
            out.parent.mkdir(parents=True, exist_ok=True)
            out.write_text(json.dumps({"load_1min": os.getloadavg()[0], "repeats": repeats,
                                       "records": records}, indent=1))


def row_table(path: Path) -> str:
    """The markdown table of BENCHMARKS.md from a ``--row ... --json`` record."""
    records = json.loads(path.read_text())["records"]
    now = {r["buildings"]: r for r in records if r["code"] == "current"}
    before = {r["buildings"]: r for r in records if r["code"] == "baseline"}
    lines = ["| buildings | patches | candidates | visible pairs | stage wall per visible pair, ns: now / before "
             "| stage CPU per pair, ns: now / before | scan alone, s: now (1 thread) / before (2) "
             "| tree nodes tested per camera | peak RSS, MB: now / before | same matrix |", "|---" * 10 + "|"]
    for n, c in sorted(now.items()):
        o = before.get(n, c)
        lines.append(f"| {n} | {c['patches']:,} | {c['candidates']:,} | {c['nnz']:,} | "
                     f"{c['stage_wall_s'] / c['nnz'] * 1e9:.0f} / {o['stage_wall_s'] / o['nnz'] * 1e9:.0f} | "
                     f"{c['stage_cpu_s'] / c['nnz'] * 1e9:.0f} / {o['stage_cpu_s'] / o['nnz'] * 1e9:.0f} | "
                     f"{c['scan_wall_s']:.3f} / {o['scan_wall_s']:.3f} | {c['nodes_tested_per_camera']:.0f} | "
                     f"{c['peak_rss_mb']:.0f} / {o['peak_rss_mb']:.0f} | "
                     f"{'yes' if c['matrix_sha'] == o['matrix_sha'] else 'NO'} |")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--row", help="comma-separated building counts for the row benchmark")
    parser.add_argument("--row-one", type=int, help=argparse.SUPPRESS)
    parser.add_argument("--baseline", type=Path, help="a directory holding an older vcpp_pinhole")
    parser.add_argument("--json", type=Path, help="write the row benchmark's records here")
    parser.add_argument("--summarise", type=Path, help="print the table of a row benchmark's record")
    args = parser.parse_args()
    if args.summarise:
        print(row_table(args.summarise))
        return
    if args.row_one:
        print(json.dumps(row_one(args.row_one, args.repeats)))
        return
    if args.row:
        row([int(n) for n in args.row.split(",")], args.repeats, args.baseline, args.json)
        return
    plugins = load_plugins()
    scene, patches, camera, cands = build(plugins)
    model = instantiate(plugins.visibility_models.get("pinhole"))
    ctx = context(0)
    first = time.perf_counter()
    vis = visibility_matrix(model, scene, patches, camera, cands, ctx)  # includes numba's compile or cache load
    first = time.perf_counter() - first
    occ, rays = same_rays(model, scene, patches, camera, cands)
    n_rays = len(rays[0])
    print(f"patches {len(patches)}, candidates {len(cands)}, pairs {len(patches) * len(cands):,}, "
          f"rays {n_rays:,}, visible pairs {vis.nnz:,}; first call {first:.2f} s; matrix sha256 "
          f"{hashlib.sha256(vis.indptr.tobytes() + vis.indices.tobytes()).hexdigest()[:16]}")
    cls = plugins.visibility_models.get("pinhole")
    for threads in sorted({1, numba.config.NUMBA_NUM_THREADS}):
        numba.set_num_threads(threads)
        # side by side, interleaved: a later round (the instance keeps the occluders' Embree scene
        # and the culling blocks), a first call (a fresh instance builds them), bare Embree
        warm, cold, embree = [], [], []
        for _ in range(args.repeats):
            warm.append(timed(lambda: visibility_matrix(model, scene, patches, camera, cands, ctx)))
            cold.append(timed(lambda: visibility_matrix(instantiate(cls), scene, patches, camera, cands, ctx)))
            embree.append(timed(lambda: occ.blocked(*rays)))
        warm, cold, embree = (medians(x) for x in (warm, cold, embree))
        if threads == 1:
            brute = all_pair_rays(occ, patches, cands)
            brute_s = medians([timed(lambda: occ.blocked(*brute)) for _ in range(max(1, args.repeats // 2))])
            print(f"brute force, bare Embree on one ray per pair ({len(brute[0]):,} rays): wall "
                  f"{brute_s[0]:.3f} s, cpu {brute_s[1]:.3f} s; the stage's first call is "
                  f"{brute_s[0] / cold[0]:.1f}x faster")
        print(f"[{threads} thread(s)] bare Embree, same {n_rays:,} rays: wall {embree[0] * 1e3:.1f} ms, "
              f"cpu {embree[1] * 1e3:.1f} ms ({n_rays / embree[0] / 1e6:.1f} M rays/s)")
        for label, t in (("first call (builds occluders)", cold), ("later round (reuses them)", warm)):
            print(f"    stage, {label}: wall {t[0] * 1e3:.1f} ms, cpu {t[1] * 1e3:.1f} ms "
                  f"({n_rays / t[0] / 1e6:.2f} M rays/s incl. frustum tests) | ratio to bare Embree: "
                  f"wall {t[0] / embree[0]:.2f}, cpu {t[1] / embree[1]:.2f}")
        if threads > 1:  # the stage casts on its threads too: the same rays split over them
            split = medians([timed(lambda: threaded_embree(occ, rays, threads)) for _ in range(args.repeats)])
            print(f"[{threads} thread(s)] bare Embree, same rays split over {threads} threads: wall "
                  f"{split[0] * 1e3:.1f} ms; stage ratio to it: first call {cold[0] / split[0]:.2f}, "
                  f"later round {warm[0] / split[0]:.2f}")


if __name__ == "__main__":
    main()
