"""BENCHMARKS.md's excess-over-optimum tables are what tools/bench_viewplan.py makes of the raw records."""

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
RECORDS = ROOT / "tools" / "results" / "viewplan" / "tables_surface.jsonl"
sys.path.insert(0, str(ROOT / "tools"))


def block(text: str, name: str) -> str:
    return text.split(f"<!-- {name}:begin", 1)[1].split("\n", 1)[1].split(f"<!-- {name}:end -->", 1)[0]


def test_optimum_tables_match_the_records():
    proc = subprocess.run([sys.executable, str(ROOT / "tools" / "bench_viewplan.py"), "--summarise", str(RECORDS),
                           "--optimum"], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert block((ROOT / "BENCHMARKS.md").read_text(), "optimum-tables").strip() == proc.stdout.strip()


def test_write_block_replaces_only_the_block(tmp_path):
    import bench_viewplan

    doc = tmp_path / "B.md"
    doc.write_text("head\n<!-- t:begin (generated) -->\nold\n<!-- t:end -->\ntail\n")
    bench_viewplan.write_block(doc, "t", "\nnew table\n")
    assert doc.read_text() == "head\n<!-- t:begin (generated) -->\nnew table\n<!-- t:end -->\ntail\n"
    doc.write_text("no markers\n")
    with pytest.raises(SystemExit, match="t:begin"):
        bench_viewplan.write_block(doc, "t", "x")
    assert doc.read_text() == "no markers\n"


def test_merge_unites_the_passes_per_run_and_offline_covers_do_not_count():
    import bench_viewplan

    run = {"table": "3.3", "cell": "(50, 90)", "sampler": "dilation", "seed": 0, "patches": 10, "seeable": 1.0}
    a = [{**run, "solvers": {"greedy": {"n": 12, "met": True, "lb": None, "delta": 1.0}}},
         {**run, "seed": 1, "solvers": {"greedy": {"n": 9, "met": True, "lb": None, "delta": 1.0}}}]
    b = [{**run, "solvers": {"ilp": {"n": 11, "met": True, "lb": 9.0, "delta": 1.0},
                             "ilp-offline": {"n": 10, "met": True, "lb": 10.0, "delta": 1.0}}}]
    merged = bench_viewplan.merge_records([a, b])
    assert [r["seed"] for r in merged] == [0, 1]
    assert set(merged[0]["solvers"]) == {"greedy", "ilp", "ilp-offline"}
    st = bench_viewplan._run_optimum(merged[0], list(merged[0]["solvers"]))
    # the best timed cover is ilp's 11 (the offline 10 is a bound only), the bound the offline 10
    assert st == {"best": 11, "b": 10.0, "proved": False, "offline": True}
    assert bench_viewplan.unproved(merged) == {("3.3", "(50, 90)", "dilation", 0), ("3.3", "(50, 90)", "dilation", 1)}
