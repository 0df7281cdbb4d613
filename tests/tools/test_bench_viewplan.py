"""BENCHMARKS.md's excess-over-optimum tables are what tools/bench_viewplan.py makes of the raw records."""

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
RECORDS = ROOT / "tools" / "results" / "viewplan" / "optimum_surface.jsonl"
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
