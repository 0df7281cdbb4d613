"""Benchmark: thesis Table 5.2 like for like — candidates in the whole 50 m range and the thesis's Alg. 4 as written.

bench_viewplan's Table 5.2 draws candidates within 20 m of the building and runs our connected
greedy, which bridges where the thesis's Alg. 4 stops. Here, on the same two stand-in blocks
(missions/14_footprints.geojson), the dilation sampler draws candidates in the camera's whole
depth range (1-50 m, thesis Table 5.1: "FOD (1, 50)") and every instance is solved by
- `alg4`: the thesis's method, connected-greedy with a random start, one start, no pruning and
  `when_stuck = "stop"` (sec. 5.3, Alg. 4 as written),
- `connected-greedy` (vcpp's default: best starts, bridging, pruning) and `connected-ilp`,
- `greedy` and `ilp` for the plain (unconnected) cover,
recording n, coverage, components and status per solver. D_th 10 m, lambda_min 5, delta 99.5 %,
gamma 2/3/4, 4000 x 3000 px at 75 deg (Table 5.1).

    python tools/bench_table52.py --seeds 5 --json tools/results/viewplan/table_5_2_like.jsonl --resume
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bench_viewplan as bv  # noqa: E402  (scenes, cameras and the per-run driver)
from vcpp.model.requirement import Requirement  # noqa: E402

BLOCKS = ("u-block", "l-block")
GAMMAS = (2, 3, 4)
CONNECTIVITY = {"distance_m": 10.0, "min_shared": 5}


def solvers(ilp_s: float) -> dict:
    return {"alg4": ("connected-greedy", {**CONNECTIVITY, "start": "random", "starts": 1, "prune": False,
                                          "when_stuck": "stop"}),
            "connected-greedy": ("connected-greedy", CONNECTIVITY),
            "connected-ilp": ("connected-ilp", {**CONNECTIVITY, "time_limit_s": ilp_s}),
            "greedy": ("greedy", {}), "ilp": ("ilp", {"time_limit_s": ilp_s})}


def run(seeds: int, depth_max_m: float, count: int, ilp_s: float, log, done: frozenset) -> None:
    plat = {"clearance_m": 1.0, "min_altitude_m": 10.0, "max_altitude_m": 120.0}
    scenes = {b: bv.build("osm", {"file": str(bv.FOOTPRINTS), "targets": [b], "obstacle_margin_m": 0.0}, 1200)
              for b in BLOCKS}
    camera = bv.camera_k(75, (1.0, 50.0))
    for seed in range(seeds):
        for block, (scene, pts) in scenes.items():
            for gamma in GAMMAS:
                cell = f"{block} gamma {gamma}"
                if (cell, seed) in done:
                    continue
                sampler = ("dilation", {"count": count, "depth_max_m": depth_max_m})
                req = Requirement(multiplicity=gamma, ratio=0.995)
                r = bv.run_cell(scene, pts, camera, req, sampler, solvers(ilp_s), plat, seed)
                r.update(table="5.2", cell=cell, sampler="dilation", seed=seed, patches=len(pts),
                         depth_max_m=depth_max_m, ilp_limit_s=ilp_s)
                log.write(json.dumps(r) + "\n")
                log.flush()
                print(f"{cell} seed {seed}: " + " ".join(f"{k}={v['n']}" for k, v in r["solvers"].items()),
                      file=sys.stderr, flush=True)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", type=int, default=5, help="seeds per cell (default 5)")
    ap.add_argument("--depth-max-m", type=float, default=50.0, help="candidates up to this far from the target (default 50: the camera's range)")
    ap.add_argument("--count", type=int, default=2900, help="candidates per instance (default 2900, thesis sec. 5.3.1: 2,858 / 2,949)")
    ap.add_argument("--ilp-time", type=float, default=30.0, help="time limit of ilp and connected-ilp per solve, s")
    ap.add_argument("--json", type=Path, default=Path("/tmp/bench_table52.jsonl"), help="raw records (JSON lines)")
    ap.add_argument("--resume", action="store_true", help="keep the runs already in --json, do the rest")
    args = ap.parse_args(argv)
    old = [json.loads(x) for x in args.json.read_text().splitlines() if x.strip()] \
        if args.resume and args.json.exists() else []
    with args.json.open("a" if args.resume else "w") as log:
        run(args.seeds, args.depth_max_m, args.count, args.ilp_time, log,
            frozenset((r["cell"], r["seed"]) for r in old))
    return 0


if __name__ == "__main__":
    sys.exit(main())
