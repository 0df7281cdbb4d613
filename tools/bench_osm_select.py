"""Benchmark the selective OSM import: 3 targets out of a 17k-building PBF, each run in a fresh
process (wall, CPU seconds, peak RSS), against the same stage modelling the whole file first.
Makes the PBF (tools/make_district_pbf.py) when it is missing; each run appends one record,
with the load average, to the JSON-lines file:

    nice -n 10 python tools/bench_osm_select.py --runs 5
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BIG = ROOT / "tools" / "_work" / "helsinki_x28.osm.pbf"
STEP = 10**10  # tools/make_district_pbf.py: the id offset of each copy
TARGETS = ["relation/6066", f"relation/{7 * STEP + 6066}", f"way/{19 * STEP + 123525580}"]

ONE_RUN = r"""
import json, resource, sys, time
from vcpp.options import parse_options
from vcpp.testing import context
from vcpp_osm import target as t
if sys.argv[3] == "whole":
    t.elements_near = lambda data, sel: None
c0, w0 = time.process_time(), time.perf_counter()
stage = t.OsmTarget(parse_options(t.OsmTarget.Options, {"file": sys.argv[1], "targets": json.loads(sys.argv[2])}, "target"))
scene = stage.build(context())
print(json.dumps({"wall_s": time.perf_counter() - w0, "cpu_s": time.process_time() - c0,
                  "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
                  "targets": len(scene.targets), "obstacles": len(scene.obstacles),
                  "buildings_read": scene.summary.figures["buildings_read"],
                  "modelled": scene.summary.figures["buildings_modelled"]}))
"""


def one(path: Path, mode: str) -> dict:
    out = subprocess.run([sys.executable, "-c", ONE_RUN, str(path), json.dumps(TARGETS), mode],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--file", type=Path, default=BIG)
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--whole-runs", type=int, default=1, help="runs of the whole-file baseline")
    ap.add_argument("--json", type=Path, default=ROOT / "tools" / "results" / "osm_select.jsonl",
                    help="JSON-lines records, appended")
    args = ap.parse_args()
    if not args.file.exists() and args.file == BIG:
        subprocess.run([sys.executable, str(ROOT / "tools" / "make_district_pbf.py"), "-o", str(BIG)], check=True)
    load_start = os.getloadavg()
    runs = {"selective": [], "whole": []}
    for i in range(max(args.runs, args.whole_runs)):  # interleaved: both see the same load
        if i < args.runs:
            runs["selective"].append(one(args.file, "selective"))
        if i < args.whole_runs:
            runs["whole"].append(one(args.file, "whole"))
    med = {m: {k: statistics.median(r[k] for r in rs) for k in ("wall_s", "cpu_s", "peak_rss_mb")}
           for m, rs in runs.items() if rs}
    record = {"utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()), "load_avg_start": load_start,
              "load_avg_end": os.getloadavg(), "cpus": os.cpu_count(), "file": args.file.name, "file_mb": round(args.file.stat().st_size / 1e6, 1), "targets": TARGETS,
              "runs": runs, "median": med}
    print(json.dumps(med, indent=1))
    with args.json.open("a") as log:
        log.write(json.dumps(record) + "\n")
    print(f"appended to {args.json}")


if __name__ == "__main__":
    main()
