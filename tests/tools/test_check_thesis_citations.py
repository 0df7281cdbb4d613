"""BENCHMARKS.md quotes the thesis exactly: the citation checker and the real file."""

import importlib.util
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SPEC = importlib.util.spec_from_file_location("check_thesis_citations", ROOT / "tools" / "check_thesis_citations.py")
checker = importlib.util.module_from_spec(SPEC)
sys.modules[SPEC.name] = checker  # dataclasses look their module up
SPEC.loader.exec_module(checker)
ENTRIES = checker.load_entries(ROOT / "tools" / "thesis_values.toml")


def problems_of(markdown: str) -> list[str]:
    return checker.check_citations(checker.find_citations(markdown), ENTRIES)


def test_benchmarks_quote_the_thesis_exactly():
    assert checker.main(["--benchmarks", str(ROOT / "BENCHMARKS.md")]) == 0


@pytest.mark.skipif(not checker.DEFAULT_THESIS.is_file(), reason="the thesis text is not beside the checkout")
def test_every_listed_value_stands_in_the_thesis():
    thesis = checker.DEFAULT_THESIS.read_text(encoding="utf-8")
    assert checker.check_entries(ENTRIES, thesis) == []


def test_a_rounded_quote_fails_and_the_exact_one_passes():
    rounded = "- *Table 3.4*: dilation 25 % fewer than offset (thesis 44 %) and the sphere (thesis 9 %)."
    exact = "- *Table 3.4*: dilation 25 % fewer than offset (thesis 44.3 %) and the sphere (thesis 9.4 %)."
    assert len(problems_of(rounded)) == 2
    assert problems_of(exact) == []


def test_a_value_of_another_table_fails_where_the_bullet_names_its_table():
    assert problems_of("- *Table 3.3*: sampling at (50, 90°) needs 31 views (thesis: 37).") == []
    wrong = problems_of("- *Table 3.3*: sampling at (50, 90°) needs 31 views (thesis: 33).")
    assert len(wrong) == 1 and "33 is attributed" in wrong[0] and "table 3.3" in wrong[0]


def test_a_thesis_column_of_a_table_is_checked():
    table = "| case | ours | thesis |\n|---|---|---|\n| fod 50 | 31.0 | 37 |\n| fod 100 | 12.0 | 17.5 |\n"
    problems = problems_of("Table 3.3 rows:\n\n" + table)
    assert len(problems) == 1 and "17.5 is attributed" in problems[0]


def test_references_and_our_own_numbers_are_not_citations():
    text = ("Deviation from the thesis: 500 x 120 generations. As in thesis sec. 3.2.4 and Table 7.2, "
            "the thesis's method beats every baseline in all 60 comparisons.")
    assert problems_of(text) == []


def test_a_setting_the_thesis_does_not_have_fails():
    assert len(problems_of("The thesis's GA settings (population 2,000, 240 generations, stall 40).")) == 1


def test_a_misquoted_values_file_is_caught():
    entry = checker.Entry(ref="Table 3.3", what="x", values=(37.0, 38.0), quote="37 100% 74")
    assert checker.check_entries([entry], "$(50, 90^{\\circ})$ 37 100% 74 99.9%") == [
        "thesis_values.toml: Table 3.3: 38 is not in its quote"]
    missing = checker.Entry(ref="Table 3.3", what="x", values=(37.0,), quote="37 101%")
    assert "quote not found" in checker.check_entries([missing], "37 100%")[0]
