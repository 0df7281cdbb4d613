"""Benchmark: the first `vcpp plan` after install: numba's compile time per kernel, and the wall
time of a first plan with an empty kernel cache against a second one that loads it.

    python tools/bench_first_run.py --json tools/results/first_run/NAME.json
    python tools/bench_first_run.py --fresh-venv        # also install into a new virtualenv first

Each measurement runs in a child process with its own empty NUMBA_CACHE_DIR (so nothing is
loaded from an earlier run's cache); ``--fresh-venv`` installs the worktree (not editable) into a
new virtualenv that sees the running interpreter's packages, and plans with its `vcpp` and no
NUMBA_CACHE_DIR, so the kernels are compiled into the installed package's own cache.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MISSION = ROOT / "missions" / "01_box_inspection.toml"

# Run in the child: plan the mission in-process, timing every numba compile (nested compiles of
# inlined callees are inside their caller's time; "depth" says how deep each one was).
_CHILD = r"""
import json, sys, time
from numba.core import event

records, stack = [], []
class Timer(event.Listener):
    def on_start(self, ev):
        stack.append(time.perf_counter())
    def on_end(self, ev):
        d = ev.data["dispatcher"]
        records.append({"kernel": f"{d.py_func.__module__}.{d.py_func.__qualname__}",
                        "depth": len(stack) - 1, "seconds": time.perf_counter() - stack.pop()})
event.register("numba:compile", Timer())
from vcpp.cli import main
t0 = time.perf_counter()
code = main(["plan", sys.argv[1], "-o", sys.argv[2]])
print(json.dumps({"exit": code, "plan_s": time.perf_counter() - t0, "compiles": records}))
"""


def kernels(mission: Path) -> dict:
    """Compile time per kernel during one in-process plan with an empty cache."""
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, NUMBA_CACHE_DIR=str(Path(tmp) / "numba"))
        out = subprocess.run([sys.executable, "-c", _CHILD, str(mission), str(Path(tmp) / "plan")], env=env,
                             capture_output=True, text=True, check=True)
        return json.loads(out.stdout.strip().splitlines()[-1])


def wall(vcpp: str, mission: Path, env: dict) -> dict:
    """Wall seconds of `vcpp plan` run twice on one cache: first (compiles), then second (loads)."""
    with tempfile.TemporaryDirectory() as tmp:
        times, notices = [], []
        for run in ("first", "second"):
            t0 = time.perf_counter()
            out = subprocess.run([vcpp, "plan", str(mission), "-o", str(Path(tmp) / run)], env=env,
                                 capture_output=True, text=True, check=True)
            times.append(time.perf_counter() - t0)
            notices.append([line for line in out.stderr.splitlines() if "compil" in line.lower()])
        return {"first_s": times[0], "second_s": times[1], "notices": notices}


def fresh_venv(mission: Path) -> dict:
    """Install the worktree into a new virtualenv, then time its first and second plan."""
    with tempfile.TemporaryDirectory() as tmp:
        venv = Path(tmp) / "venv"
        base = getattr(sys, "_base_executable", sys.executable)
        t0 = time.perf_counter()
        subprocess.run([base, "-m", "venv", "--system-site-packages", str(venv)], check=True)
        subprocess.run([str(venv / "bin" / "pip"), "install", "-q", "--no-deps", "--no-build-isolation", str(ROOT)],
                       check=True, cwd=tmp)
        install_s = time.perf_counter() - t0
        env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CACHE_DIR", "VIRTUAL_ENV", "PYTHONPATH")}
        env["PATH"] = f"{venv / 'bin'}:{env.get('PATH', '')}"
        env["XDG_CACHE_HOME"] = str(Path(tmp) / "cache")  # numba's fallback when the package is read-only
        return {"install_s": install_s, **wall(str(venv / "bin" / "vcpp"), mission, env)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--mission", type=Path, default=MISSION)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--fresh-venv", action="store_true")
    parser.add_argument("--json", type=Path, help="write the raw record here")
    args = parser.parse_args()
    record = {"mission": str(args.mission.relative_to(ROOT)), "load_1min": os.getloadavg()[0],
              "kernels": [], "wall": [], "fresh_venv": []}
    for _ in range(args.repeats):
        record["kernels"].append(kernels(args.mission))
        with tempfile.TemporaryDirectory() as tmp:
            env = dict(os.environ, NUMBA_CACHE_DIR=str(Path(tmp) / "numba"))
            record["wall"].append(wall(str(Path(sys.executable).with_name("vcpp")), args.mission, env))
        if args.fresh_venv:
            record["fresh_venv"].append(fresh_venv(args.mission))
    print(summary(record))
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(record, indent=1))


def summary(record: dict) -> str:
    """Medians over the repeats: compile seconds per top-level kernel, then the wall times."""
    from statistics import median

    per: dict[str, list[float]] = {}
    for run in record["kernels"]:
        for c in run["compiles"]:
            if c["depth"] == 0:
                per.setdefault(c["kernel"], []).append(c["seconds"])
    lines = [f"{k}: {median(v):.2f} s" for k, v in sorted(per.items(), key=lambda kv: -median(kv[1]))]
    totals = [sum(c["seconds"] for c in run["compiles"] if c["depth"] == 0) for run in record["kernels"]]
    lines.append(f"all kernels: {median(totals):.2f} s (median of {len(totals)})")
    for key in ("wall", "fresh_venv"):
        if record[key]:
            lines.append(f"{key}: first plan {median(r['first_s'] for r in record[key]):.2f} s, second "
                         f"{median(r['second_s'] for r in record[key]):.2f} s; notices {record[key][0]['notices']}")
    return "\n".join(lines)


if __name__ == "__main__":
    main()
