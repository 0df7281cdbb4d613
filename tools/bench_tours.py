"""Tours from home: the multirotor's nearest neighbour + 2-opt against LKH (vcpp_algorithms), side by side.

Usage: nice python tools/bench_tours.py [-o tools/results/tours.json]

Random instances: k viewpoints uniform in a 100 m cube, home at a corner, Euclidean seconds at
1 m/s (the multirotor's lower-bound legs are straight lines). Per k and seed, the closed tour
length of each method, its wall time, and the gap = NN+2-opt length / LKH length - 1.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path

import numpy as np

from vcpp_algorithms.lkh import tsp_order
from vcpp_algorithms.tour import nearest_neighbour_2opt

SIZES = (8, 20, 50, 100, 200)
SEEDS = range(10)


def closed_length(matrix: np.ndarray, order: np.ndarray, home: int) -> float:
    path = np.r_[home, order, home]
    return float(matrix[path[:-1], path[1:]].sum())


def one(k: int, seed: int) -> dict:
    rng = np.random.default_rng(seed)
    points = np.vstack([[0.0, 0.0, 0.0], rng.uniform(0, 100, (k, 3))])  # home first
    home_first = np.linalg.norm(points[:, None] - points[None, :], axis=2)
    started = time.perf_counter()
    nn = nearest_neighbour_2opt(home_first) + 1
    nn_s = time.perf_counter() - started
    home_last = home_first[np.ix_(np.r_[1:k + 1, 0], np.r_[1:k + 1, 0])]
    started = time.perf_counter()
    lkh = tsp_order(home_last, max_trials=100)
    lkh_s = time.perf_counter() - started
    nn_len, lkh_len = closed_length(home_first, nn, 0), closed_length(home_last, lkh, k)
    return {"k": k, "seed": seed, "nn_2opt_s": nn_len, "lkh_s": lkh_len, "nn_2opt_wall_s": nn_s,
            "lkh_wall_s": lkh_s, "gap": nn_len / lkh_len - 1.0}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--output", type=Path, default=Path("tools/results/tours.json"))
    args = parser.parse_args()
    runs = [one(k, s) for k in SIZES for s in SEEDS]
    summary = {}
    for k in SIZES:
        rows = [r for r in runs if r["k"] == k]
        summary[k] = {key: statistics.median(r[key] for r in rows) for key in ("gap", "nn_2opt_wall_s", "lkh_wall_s")}
        summary[k]["max_gap"] = max(r["gap"] for r in rows)
        summary[k]["lkh_longer"] = sum(r["gap"] < -1e-9 for r in rows)
        print(f"k={k}: median gap {summary[k]['gap']:.2%} (max {summary[k]['max_gap']:.2%}, LKH longer in "
              f"{summary[k]['lkh_longer']}/{len(rows)}); median wall NN+2-opt {summary[k]['nn_2opt_wall_s']*1e3:.1f} ms, "
              f"LKH {summary[k]['lkh_wall_s']*1e3:.1f} ms")
    args.output.write_text(json.dumps({"runs": runs, "summary": summary}, indent=1) + "\n")


if __name__ == "__main__":
    main()
