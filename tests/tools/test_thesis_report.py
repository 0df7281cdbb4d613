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


def test_stated_reductions_are_paired_with_the_baselines_the_tables_give():
    """Issue 20: sec. 8.4.2 gives its two reductions per object without naming the baseline of each;
    against GTSP / TSP in that order they match the means over the table's cells (Table 8.2: 14.4 / 17.2),
    the other way round they do not."""
    stated, against, cells = report.thesis_reductions("Table 8.2")
    assert (float(stated[0]), float(stated[1])) == (14.5, 17.2)
    assert against == (1, 0)  # 14.5 against GTSP (the second baseline column), 17.2 against TSP
    assert abs(report.mean(cells[1]) - 14.5) < 0.2 and abs(report.mean(cells[0]) - 17.2) < 0.1


def test_hand_written_cell_ranges_are_the_thesis_tables():
    """Issue 20: the ranges BENCHMARKS.md gives over the thesis's single cells (chapters 7 and 8) are
    what the tables' values give, and say that they are cells, beside the stated reductions."""
    text = " ".join((ROOT / "BENCHMARKS.md").read_text().split())
    for tables, label in ((("Table 7.2", "Table 7.3"), "7.2/7.3"), (tuple(f"Table 8.{k}" for k in range(2, 6)), "8.2–8.5")):
        cells = [c for t in tables for pair in report.thesis_reductions(t)[2] for c in pair]
        stated = [float(v) for t in tables for v in report.thesis_reductions(t)[0]]
        assert f"cells of Tables {label} span {min(cells):.1f}–{max(cells):.1f} %" in text, label
        assert f"{min(stated):.1f}–{max(stated):.1f} % less" in text, label


def test_a_partial_record_says_so_and_counts_seeds_per_solver():
    """Issue 20 / the 10-seed passes: a solver that ran on fewer seeds is counted, not silently averaged."""
    runs = [{"table": "3.3", "cell": "(50, 90)", "sampler": "dilation", "seed": k,
             "solvers": {"greedy": {"n": 30, "delta": 1.0, "met": True},
                         **({"ilp": {"n": 23, "delta": 1.0, "met": True}} if k < 2 else {})}} for k in range(4)]
    status = report.record_status(runs, ["(50, 90)", "(50, 80)"])
    assert "partial, 4 of 20 runs" in status and "greedy 4, ilp 2" in status
    assert report._seeds_note(runs) == "4 seeds (ilp on 2)"
    assert report._best(runs, 100.0) == (23.0, "dilation + ilp, 2 of 4 seeds")


def test_a_solver_in_both_passes_keeps_the_first_and_is_counted(tmp_path):
    run = {"table": "3.3", "cell": "(50, 90)", "sampler": "dilation", "seed": 0, "patches": 2999}
    _write(tmp_path / "a.jsonl", [{**run, "solvers": {"greedy": {"n": 32, "delta": 1.0, "met": True}}}])
    _write(tmp_path / "b.jsonl", [{**run, "solvers": {"greedy": {"n": 33, "delta": 1.0, "met": True},
                                                      "ilp": {"n": 23, "delta": 1.0, "met": True}}}])
    (united,) = report.unite([tmp_path / "a.jsonl", tmp_path / "b.jsonl"])
    assert united["solvers"]["greedy"]["n"] == 32 and united["repeated"]["greedy"]["n"] == 33
    assert "same cover size in 0 of 1 runs" in report.record_status([united], ["(50, 90)"])
