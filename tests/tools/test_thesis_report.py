"""BENCHMARKS.md's thesis comparisons section is what tools/thesis_report.py makes of the raw records."""

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SPEC = importlib.util.spec_from_file_location("thesis_report", ROOT / "tools" / "thesis_report.py")
report = importlib.util.module_from_spec(SPEC)
SPEC.loader.exec_module(report)


def test_thesis_section_matches_the_records():
    proc = subprocess.run([sys.executable, str(ROOT / "tools" / "thesis_report.py"), "--check"],
                          capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_thesis_section_names_every_experiment():
    text = (ROOT / "BENCHMARKS.md").read_text()
    section = text.split("<!-- thesis-report:begin", 1)[1].split("<!-- thesis-report:end -->", 1)[0]
    for title in ("Table 3.3", "Table 3.4", "Fig. 4.9", "Fig. 4.10", "Chapter 4 runtime", "Table 5.2",
                  "Table 6.1", "Table 7.2", "Table 7.3", "Table 8.2", "Table 8.3", "Table 8.4", "Table 8.5",
                  "What moved with the real-surface patches", "Field tests and real-hardware experiments"):
        assert title in section, title
    assert section.count("What differs") >= 7


def _write(path, runs):
    path.write_text("".join(json.dumps(r) + "\n" for r in runs))


def test_two_passes_of_one_run_are_one_run_with_both_solvers(tmp_path):
    run = {"table": "3.3", "cell": "(50, 90)", "sampler": "dilation", "seed": 0, "patches": 2999}
    _write(tmp_path / "a.jsonl", [{**run, "solvers": {"greedy": {"n": 32}}},
                                  {**run, "seed": 1, "solvers": {"greedy": {"n": 31}}}])
    _write(tmp_path / "b.jsonl", [{**run, "solvers": {"ilp": {"n": 23}}}])
    runs = report.unite([tmp_path / "a.jsonl", tmp_path / "b.jsonl"])
    assert [(r["seed"], sorted(r["solvers"])) for r in runs] == [(0, ["greedy", "ilp"]), (1, ["greedy"])]


def test_the_order_of_samplers_names_ties():
    assert report.order({"sampling": 19.0, "offset": 32.0, "SPH": 19.0}) == "sampling = SPH < offset"
    assert report.order({"sampling": 13.0, "offset": 25.0, "SPH": 16.0}) == "sampling < SPH < offset"


def test_stand_in_table_3_4_compares_no_counts():
    """Issue 20: on the bunny (a stand-in for the statue) only orders and ratios are compared."""
    lines = report.table_3_4()
    if len(lines) == 1:  # no Table 3.4 runs in the records yet
        return
    for row in lines[2:4]:
        ours = row.split("|")[3]
        assert "<" in ours or "=" in ours
        assert ";" in ours and ours.split(";")[0].replace("sampling", "").replace("SPH", "").replace(
            "offset", "").strip(" <=") == ""
