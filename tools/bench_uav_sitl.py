"""Fly planned UAV missions in ArduPilot Copter SITL; raw records of planned vs flown time and clearance.

    python tools/bench_uav_sitl.py OUT.json PLAN_DIR [PLAN_DIR ...] [--speedup 10]
    python tools/bench_uav_sitl.py --table OUT.json        # the BENCHMARKS.md table from the records
    python tools/bench_uav_sitl.py --corners OUT.json      # flown deviation at corners flown through

For each plan folder (a `vcpp plan` output with ArduPilot .plan files and a mission summary) and
each of its sorties: start ../shared/sitl/arducopter at the plan's home, `vcpp upload` the sortie,
fly it in AUTO from the ground, and record the armed time, the executed items and the flown
track (GLOBAL_POSITION_INT) with its exact clearance to the scene. One SITL per home."""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from vcpp_mavlink.flown import fly_plan_folder  # noqa: E402
from vcpp_mavlink.sitl import sitl_dir  # noqa: E402


def table(path: Path) -> str:
    """Planned vs flown per sortie; gap = (flown - planned) / planned."""
    doc = json.loads(path.read_text())
    rows = ["| mission | sortie | planned time | flown (armed) time | gap | planned min clearance | "
            "less tracking allowance | flown min clearance | required | nav items executed |",
            "|---|---|---|---|---|---|---|---|---|---|"]
    for r in doc["records"]:
        gap = (r["flown_s"] - r["planned_s"]) / r["planned_s"]
        done = len(set(r["nav_items"]) & set(r["executed"]))
        rows.append(f"| {Path(r['mission']).stem[:2]} | {r['sortie']} | {r['planned_s']:.1f} s | {r['flown_s']:.1f} s | "
                    f"{100 * gap:+.1f} % | {r['planned_min_clearance_m']:.3f} m | "
                    f"{r['planned_allowance_min_clearance_m']:.3f} m | {r['flown_min_clearance_m']:.3f} m | "
                    f"{r['clearance_m']:g} m | {done}/{len(r['nav_items'])} |")
    return "\n".join(rows)


def corners(path: Path, top: int = 3) -> str:
    """Per sortie, the pass-through corners (modelled cut > 0) where the flown track strays farthest
    from the planned path (max distance of the track points within 4 m of the corner), beside the
    modelled cut and the allowance (cut + position error)."""
    import numpy as np

    lines = ["| mission | sortie | corner | turn | measured deviation | modelled cut | allowance |", "|---|---|---|---|---|---|---|"]
    for r in json.loads(path.read_text())["records"]:
        P, T, cut = np.array(r["planned_path_m"]), np.array(r["track"]), np.array(r["planned_corner_cut_m"])
        a, d = P[:-1], np.diff(P, axis=0)
        dist = np.full(len(T), np.inf)
        for ai, di in zip(a, d):
            t = np.clip(((T - ai) @ di) / max(di @ di, 1e-12), 0, 1)
            dist = np.minimum(dist, np.linalg.norm(T - (ai + t[:, None] * di), axis=1))
        rows = []
        for k in np.flatnonzero(cut > 0):
            u, w = P[k] - P[k - 1], P[k + 1] - P[k]
            turn = np.degrees(np.arccos(np.clip(u @ w / (np.linalg.norm(u) * np.linalg.norm(w)), -1, 1)))
            near = np.linalg.norm(T - P[k], axis=1) < 4.0
            if near.any():
                rows.append((float(dist[near].max()), k, turn, cut[k]))
        for dev, k, turn, c in sorted(rows, reverse=True)[:top]:
            lines.append(f"| {Path(r['mission']).stem[:2]} | {r['sortie']} | {k} | {turn:.0f} deg | {dev:.2f} m | "
                         f"{c:.2f} m | {c + r['position_error_m']:.2f} m |")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=Path)
    ap.add_argument("plans", type=Path, nargs="*")
    ap.add_argument("--speedup", type=float, default=10.0)
    ap.add_argument("--table", action="store_true", help="print the table of OUT.json and exit")
    ap.add_argument("--corners", action="store_true", help="print the corner deviations of OUT.json and exit")
    args = ap.parse_args(argv)
    if args.table or args.corners:
        print(table(args.out) if args.table else corners(args.out))
        return 0
    records = []
    for folder in args.plans:
        with tempfile.TemporaryDirectory(prefix="vcpp_sitl_") as run:
            t0 = time.monotonic()
            rows = fly_plan_folder(folder, sitl_dir(Path(__file__).resolve().parents[1]), Path(run), args.speedup)
            for r in rows:
                r["wall_s"] = round(time.monotonic() - t0, 1)
                records.append(r)
                print(json.dumps({k: v for k, v in r.items() if k != "track"}))
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps({"speedup": args.speedup, "records": records}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
