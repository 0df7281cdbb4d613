"""Benchmark: wall time and peak memory of `vcpp --help`, `vcpp --version` and `vcpp plugins`,
before (eager plugin loading, commit BEFORE) and after (lazy registration, this checkout).

The old code is checked out into a temporary git worktree and put first on PYTHONPATH (its
package and plugin folders), so both run with the same interpreter, site-packages and entry
points. Runs alternate old/new per repetition; peak RSS and CPU time (user + system, which a
loaded machine inflates far less than wall time) are the child's own (os.wait4).
Usage: python tools/bench_cli.py [--before fc01203] [--repeats 9] [--json tools/results/cli_startup.json]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
COMMANDS = (["--help"], ["--version"], ["plugins"])


def run_once(code_dir: Path, argv: list[str]) -> tuple[float, float, float]:
    """(wall s, peak RSS MB, CPU s = user + system) of `python -m vcpp.cli ARGV` with ``code_dir``'s vcpp and plugins."""
    env = {**os.environ, "PYTHONPATH": f"{code_dir}{os.pathsep}{code_dir / 'plugins'}"}
    start = time.perf_counter()
    proc = subprocess.Popen([sys.executable, "-m", "vcpp.cli", *argv], env=env, cwd=tempfile.gettempdir(),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - start
    if os.waitstatus_to_exitcode(status) not in (0, 2):
        raise SystemExit(f"{code_dir}: vcpp {' '.join(argv)} failed")
    return wall, usage.ru_maxrss / 1024.0, usage.ru_utime + usage.ru_stime


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--before", default="fc01203", help="commit with the eager plugin loading")
    ap.add_argument("--repeats", type=int, default=9, help="runs per command and version")
    ap.add_argument("--json", type=Path, default=None, help="write the raw records here")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="vcpp-before-") as tmp:
        old = Path(tmp) / "before"
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(old), args.before],
                       check=True, capture_output=True)
        try:
            records = []
            for rep in range(args.repeats):
                for argv in COMMANDS:
                    for version, code in (("before", old), ("after", ROOT)):
                        wall, rss, cpu = run_once(code, argv)
                        records.append({"command": " ".join(argv), "version": version, "repeat": rep,
                                        "wall_s": wall, "peak_rss_mb": rss, "cpu_s": cpu})
        finally:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(old)], check=False)
    summary = summarise(records)
    for row in summary:
        print(f"vcpp {row['command']:<10} wall median before {row['before_wall_s']:.2f} s, after "
              f"{row['after_wall_s']:.2f} s ({row['speedup']:.1f}x); CPU before {row['before_cpu_s']:.2f} s, "
              f"after {row['after_cpu_s']:.2f} s; peak RSS before "
              f"{row['before_rss_mb']:.0f} MB, after {row['after_rss_mb']:.0f} MB")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps({"before": args.before, "repeats": args.repeats,
                                         "python": platform.python_version(), "records": records,
                                         "summary": summary}, indent=1) + "\n")


def summarise(records: list[dict]) -> list[dict]:
    """Per command: medians of wall time and peak RSS per version, and before/after wall ratio."""
    out = []
    for argv in COMMANDS:
        command = " ".join(argv)
        med = {(v, k): statistics.median(r[k] for r in records if r["command"] == command and r["version"] == v)
               for v in ("before", "after") for k in ("wall_s", "peak_rss_mb", "cpu_s")
               if all(k in r for r in records)}
        out.append({"command": command, "before_wall_s": med["before", "wall_s"], "after_wall_s": med["after", "wall_s"],
                    "speedup": med["before", "wall_s"] / med["after", "wall_s"],
                    "before_rss_mb": med["before", "peak_rss_mb"], "after_rss_mb": med["after", "peak_rss_mb"],
                    "before_cpu_s": med.get(("before", "cpu_s"), float("nan")),
                    "after_cpu_s": med.get(("after", "cpu_s"), float("nan"))})
    return out


if __name__ == "__main__":
    main()
