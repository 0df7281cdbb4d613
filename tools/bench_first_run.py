"""Benchmark: the first `vcpp plan` after install: numba's compile time per kernel, and the wall
time of a first plan with an empty kernel cache against a second one that loads it.

    python tools/bench_first_run.py --json tools/results/first_run/NAME.json
    python tools/bench_first_run.py --fresh-venv        # also install into a new virtualenv first
    python tools/bench_first_run.py --baseline DIR      # and, side by side, an older vcpp_pinhole in DIR

Each measurement runs in a child process with its own empty NUMBA_CACHE_DIR (so nothing is
loaded from an earlier run's cache); ``--fresh-venv`` installs the worktree (not editable) into a
new virtualenv that sees the running interpreter's packages, and plans with its `vcpp` and no
NUMBA_CACHE_DIR, so the kernels are compiled into the installed package's own cache.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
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
        stack.append((time.perf_counter(), time.process_time()))
    def on_end(self, ev):
        d = ev.data["dispatcher"]
        wall, cpu = stack.pop()
        records.append({"kernel": f"{d.py_func.__module__}.{d.py_func.__qualname__}", "depth": len(stack),
                        "seconds": time.perf_counter() - wall, "cpu_s": time.process_time() - cpu})
event.register("numba:compile", Timer())
from vcpp.cli import main
t0 = time.perf_counter()
code = main(["plan", sys.argv[1], "-o", sys.argv[2]])
print(json.dumps({"exit": code, "plan_s": time.perf_counter() - t0, "compiles": records}))
"""


def code_env(baseline: Path | None, cache: Path) -> dict:
    """The environment of a child: an empty kernel cache, and the baseline's code first if any."""
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache), VCPP_PROGRESS="1")  # notes on a pipe too
    if baseline is not None:
        env["PYTHONPATH"] = f"{baseline}:{env.get('PYTHONPATH', '')}"
    return env


def kernels(mission: Path, baseline: Path | None) -> dict:
    """Compile time per kernel during one in-process plan with an empty cache."""
    with tempfile.TemporaryDirectory() as tmp:
        env = code_env(baseline, Path(tmp) / "numba")
        out = subprocess.run([sys.executable, "-c", _CHILD, str(mission), str(Path(tmp) / "plan")], env=env,
                             capture_output=True, text=True, check=True)
        return json.loads(out.stdout.strip().splitlines()[-1])


def wall(vcpp: str, mission: Path, env: dict) -> dict:
    """Wall and CPU seconds of `vcpp plan` run twice on one cache: first (compiles), then second
    (loads), and the lines of its stderr that speak of compiling."""
    with tempfile.TemporaryDirectory() as tmp:
        out = {}
        for run in ("first", "second"):
            before, t0 = resource.getrusage(resource.RUSAGE_CHILDREN), time.perf_counter()
            done = subprocess.run([vcpp, "plan", str(mission), "-o", str(Path(tmp) / run)], env=env,
                                  capture_output=True, text=True, check=True)
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            out[f"{run}_s"] = time.perf_counter() - t0
            out[f"{run}_cpu_s"] = after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime
            out[f"{run}_notices"] = [line for line in done.stderr.splitlines() if "compil" in line.lower()]
        return out


def fresh_venv(mission: Path) -> dict:
    """Install the worktree into a new virtualenv, then time its first and second plan."""
    with tempfile.TemporaryDirectory() as tmp:
        venv = Path(tmp) / "venv"
        base = getattr(sys, "_base_executable", sys.executable)
        t0 = time.perf_counter()
        subprocess.run([base, "-m", "venv", "--system-site-packages", str(venv)], check=True)
        had_build = (ROOT / "build").exists()
        subprocess.run([str(venv / "bin" / "pip"), "install", "-q", "--no-deps", "--no-build-isolation", str(ROOT)],
                       check=True, cwd=tmp)
        install_s = time.perf_counter() - t0
        if not had_build:  # setuptools builds in the source tree
            shutil.rmtree(ROOT / "build", ignore_errors=True)
        env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CACHE_DIR", "VIRTUAL_ENV", "PYTHONPATH")}
        env["PATH"] = f"{venv / 'bin'}:{env.get('PATH', '')}"
        env["XDG_CACHE_HOME"] = str(Path(tmp) / "cache")  # numba's fallback when the package is read-only
        env["VCPP_PROGRESS"] = "1"
        return {"install_s": install_s, **wall(str(venv / "bin" / "vcpp"), mission, env)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--mission", type=Path, default=MISSION)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--fresh-venv", action="store_true")
    parser.add_argument("--baseline", type=Path, help="a directory holding an older vcpp_pinhole")
    parser.add_argument("--json", type=Path, help="write the raw record here")
    args = parser.parse_args()
    codes = {"current": None, **({"baseline": args.baseline} if args.baseline else {})}
    record = {"mission": str(args.mission.relative_to(ROOT)), "load_1min": os.getloadavg()[0],
              "baseline": str(args.baseline), "fresh_venv": []}
    record |= {f"{key}_{code}": [] for code in codes for key in ("kernels", "wall")}
    for _ in range(args.repeats):  # interleaved, so both codes see the same machine
        for code, path in codes.items():
            record[f"kernels_{code}"].append(kernels(args.mission, path))
            with tempfile.TemporaryDirectory() as tmp:
                env = code_env(path, Path(tmp) / "numba")
                record[f"wall_{code}"].append(wall(str(Path(sys.executable).with_name("vcpp")), args.mission, env))
        if args.fresh_venv:
            record["fresh_venv"].append(fresh_venv(args.mission))
    record["load_1min_end"] = os.getloadavg()[0]
    for code in codes:
        print(f"--- {code}\n{summary(record, code)}")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(record, indent=1))


def summary(record: dict, code: str) -> str:
    """Medians over the repeats: compile CPU seconds per top-level kernel, then the wall times."""
    from statistics import median

    per: dict[str, list[float]] = {}
    runs = record[f"kernels_{code}"]
    for run in runs:
        for c in run["compiles"]:
            if c["depth"] == 0:
                per.setdefault(c["kernel"], []).append(c["cpu_s"])
    lines = [f"{k}: {median(v):.2f} s cpu" for k, v in sorted(per.items(), key=lambda kv: -median(kv[1]))]
    totals = [sum(c["cpu_s"] for c in run["compiles"] if c["depth"] == 0) for run in runs]
    lines.append(f"all kernels: {median(totals):.2f} s cpu (median of {len(totals)})")
    for key in (f"wall_{code}", "fresh_venv" if code == "current" else ""):
        if record.get(key):
            rs = record[key]
            lines.append(f"{key}: first plan {median(r['first_s'] for r in rs):.2f} s wall "
                         f"({median(r['first_cpu_s'] for r in rs):.2f} s cpu), second "
                         f"{median(r['second_s'] for r in rs):.2f} s ({median(r['second_cpu_s'] for r in rs):.2f} s cpu); "
                         f"notice {rs[0]['first_notices']}, then {rs[0]['second_notices']}")
    return "\n".join(lines)


if __name__ == "__main__":
    main()
