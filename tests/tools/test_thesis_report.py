"""BENCHMARKS.md's thesis comparisons section is what tools/thesis_report.py makes of the raw records."""

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_thesis_section_matches_the_records():
    proc = subprocess.run([sys.executable, str(ROOT / "tools" / "thesis_report.py"), "--check"],
                          capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_thesis_section_names_every_experiment():
    text = (ROOT / "BENCHMARKS.md").read_text()
    section = text.split("<!-- thesis-report:begin", 1)[1].split("<!-- thesis-report:end -->", 1)[0]
    for title in ("Table 3.3", "Table 3.4", "Fig. 4.9", "Fig. 4.10", "Chapter 4 runtime", "Table 5.2",
                  "Table 6.1", "Table 7.2", "Table 7.3", "Table 8.2", "Table 8.3", "Table 8.4", "Table 8.5"):
        assert title in section, title
    assert section.count("What differs") >= 7
