"""Fingerprint every shipped mission's plan.json (timings and paths removed) to show a refactor changes no plan.

Usage:
    python tools/plan_fingerprint.py run -o before.json [missions/NN_*.toml ...]
    python tools/plan_fingerprint.py diff before.json after.json

`run` plans each mission (all of missions/ by default) into a temporary folder with the
installed `vcpp` and records, per mission, the SHA-256 of its plan.json with the volatile
keys removed (wall-clock timings, the mission file's absolute path, elapsed times) and the
first differing top-level key when two fingerprints are compared. `diff` prints the
missions whose fingerprints differ, and exits 1 if any does. A solver that stops on its
wall-clock limit (status "timeout", e.g. mission 13's 5 s ILP) returns what it had found by
then, so its plan can differ between an idle and a loaded machine: `diff` says so.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
VOLATILE_KEYS = {"timings_s", "mission_file", "elapsed_s", "subproblems_wall_s", "wall_s", "cpu_s"}
VOLATILE_IN_INFO = {"time_s"}  # a solver's own stopwatch, under solver.info


def strip_volatile(node, parent: str = ""):
    """The JSON tree without keys whose values are clocks or absolute paths."""
    if isinstance(node, dict):
        return {k: strip_volatile(v, k) for k, v in node.items()
                if k not in VOLATILE_KEYS and not (parent == "info" and k in VOLATILE_IN_INFO)}
    if isinstance(node, list):
        return [strip_volatile(v, parent) for v in node]
    return node


def fingerprint(plan: dict) -> dict:
    """Whole-plan digest plus one digest per top-level key (to name what changed)."""
    clean = strip_volatile(plan)
    digest = lambda o: hashlib.sha256(json.dumps(o, sort_keys=True).encode()).hexdigest()[:16]
    return {"sha256": digest(clean), "keys": {k: digest(v) for k, v in clean.items()},
            "solver_status": (plan.get("solver") or {}).get("status")}


def plan_mission(mission: Path, out_dir: Path) -> dict:
    """Run `vcpp plan` on one mission; the fingerprint, or the failure and its last line."""
    started = time.perf_counter()
    proc = subprocess.run([str(Path(sys.executable).with_name("vcpp")), "plan", str(mission), "-o", str(out_dir), "--quiet"],
                          capture_output=True, text=True, cwd=ROOT)
    record = {"exit": proc.returncode, "wall_s": round(time.perf_counter() - started, 1)}
    plan_file = out_dir / "plan.json"
    if plan_file.exists():
        record.update(fingerprint(json.loads(plan_file.read_text())))
    else:
        record["error"] = (proc.stderr.strip().splitlines() or ["(no output)"])[-1]
    return record


def run(args) -> int:
    missions = [Path(m) for m in args.missions] or sorted((ROOT / "missions").glob("*.toml"))
    records = {}
    with tempfile.TemporaryDirectory() as tmp:
        for mission in missions:
            records[mission.name] = plan_mission(mission.resolve(), Path(tmp) / mission.stem)
            r = records[mission.name]
            print(f"{mission.name}: exit {r['exit']} {r.get('sha256', r.get('error'))} ({r['wall_s']} s)", flush=True)
    Path(args.output).write_text(json.dumps(records, indent=1, sort_keys=True) + "\n")
    return 0


def diff(args) -> int:
    before, after = (json.loads(Path(p).read_text()) for p in (args.before, args.after))
    changed = 0
    for name in sorted(set(before) | set(after)):
        a, b = before.get(name, {}), after.get(name, {})
        if a.get("sha256") == b.get("sha256") and a.get("exit") == b.get("exit"):
            continue
        changed += 1
        keys = sorted(k for k in set(a.get("keys", {})) | set(b.get("keys", {}))
                      if a.get("keys", {}).get(k) != b.get("keys", {}).get(k))
        timed = "timeout" in (a.get("solver_status"), b.get("solver_status"))
        print(f"{name}: exit {a.get('exit')} -> {b.get('exit')}; differing keys: {', '.join(keys) or '-'}"
              + ("; the solver stopped on its time limit (a plan that depends on machine load)" if timed else ""))
    print(f"{changed} of {len(set(before) | set(after))} missions differ")
    return 1 if changed else 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    p_run = sub.add_parser("run", help="plan missions and write their fingerprints")
    p_run.add_argument("-o", "--output", required=True, help="fingerprint file to write (JSON)")
    p_run.add_argument("missions", nargs="*", help="mission files (default: every missions/*.toml)")
    p_diff = sub.add_parser("diff", help="compare two fingerprint files; exit 1 if any plan differs")
    p_diff.add_argument("before")
    p_diff.add_argument("after")
    args = parser.parse_args()
    return run(args) if args.command == "run" else diff(args)


if __name__ == "__main__":
    raise SystemExit(main())
