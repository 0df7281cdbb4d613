"""Benchmark: the pinhole visibility stage at ~2,500 patches x 3,000 candidates vs bare Embree.

Runs the whole stage (frustum, depth, incidence tests and occlusion rays) several times, as a first
call (a fresh model instance, which builds the occluders' Embree scene) and as a later round (the
sampler's rounds reuse it), interleaved with casting exactly the same occlusion rays straight into
Embree in the same process, and reports medians and their ratios.  Usage: python tools/bench_visibility.py [--repeats 5]
"""

from __future__ import annotations

import argparse
import math
import statistics
import threading
import time

import numba
import numpy as np

from vcpp.model.camera import Camera
from vcpp.model.requirement import Requirement
from vcpp.model.viewpoints import Viewpoints
from vcpp.plugins import load_plugins
from vcpp.stages import SamplingProblem
from vcpp.testing import context, instantiate


def build(plugins):
    """A 40 x 30 x 60 m tower with a 20 m wing, ~2,500 patches, 3,000 candidates."""
    ctx = context(0)
    target = instantiate(plugins.targets.get("boxes"), {"boxes": [
        {"size_m": [40, 30, 60]}, {"size_m": [30, 20, 20], "center_xy_m": [30, 0]}]})
    scene = target.build(ctx)
    patches = instantiate(plugins.patchers.get("uniform"), {"target_patches": 2500}).patch(scene, ctx)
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

    occ = Occluders(occluder_triangles(scene, patches))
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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    plugins = load_plugins()
    scene, patches, camera, cands = build(plugins)
    model = instantiate(plugins.visibility_models.get("pinhole"))
    ctx = context(0)
    first = time.perf_counter()
    vis = model.compute(scene, patches, camera, cands, ctx)  # includes numba's compile or cache load
    first = time.perf_counter() - first
    occ, rays = same_rays(model, scene, patches, camera, cands)
    n_rays = len(rays[0])
    print(f"patches {len(patches)}, candidates {len(cands)}, pairs {len(patches) * len(cands):,}, "
          f"rays {n_rays:,}, visible pairs {vis.nnz:,}; first call {first:.2f} s")
    cls = plugins.visibility_models.get("pinhole")
    for threads in sorted({1, numba.config.NUMBA_NUM_THREADS}):
        numba.set_num_threads(threads)
        # side by side, interleaved: a later round (the instance keeps the occluders' Embree scene
        # and the culling blocks), a first call (a fresh instance builds them), bare Embree
        warm, cold, embree = [], [], []
        for _ in range(args.repeats):
            warm.append(timed(lambda: model.compute(scene, patches, camera, cands, ctx)))
            cold.append(timed(lambda: instantiate(cls).compute(scene, patches, camera, cands, ctx)))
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
