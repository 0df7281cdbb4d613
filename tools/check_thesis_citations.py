"""Check BENCHMARKS.md's thesis-attributed numbers against tools/thesis_values.toml and the thesis.

Usage: python tools/check_thesis_citations.py [--benchmarks BENCHMARKS.md] [--thesis FILE]

Two checks, each printing one line per problem (exit 1 if any):
1. every entry of thesis_values.toml quotes the thesis exactly (white space folded) and every
   number it lists stands in its quote (skipped, with a note, when the thesis text is absent);
2. every number BENCHMARKS.md attributes to the thesis is one of the listed values, from the
   tables or figures the sentence names when it names any.
A number is attributed to the thesis when it follows the word "thesis" in the same clause
(up to ";", ")", "|", a sentence end or a word that turns to our own results such as "vs",
"our", "method"; "from the thesis" and "unlike the thesis" introduce our own numbers), or
stands in a table column whose header says "thesis". Numbers right after a reference word
("Table", "Fig.", "sec.", "ch.", "Alg.", ...) are references, not values. Where the bullet,
paragraph or heading names tables or figures, the number must be a value of one of them.
"""

from __future__ import annotations

import argparse
import re
import sys
import tomllib
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
# ../shared/seed/ beside the checkout; a worktree one level further down finds the same file
DEFAULT_THESIS = next((d / "shared" / "seed" / "000_6106fae0c33a0352.txt" for d in ROOT.parents
                       if (d / "shared" / "seed" / "000_6106fae0c33a0352.txt").is_file()),
                      ROOT.parent / "shared" / "seed" / "000_6106fae0c33a0352.txt")
NUMBER = re.compile(r"(?<![\w.])(\d{1,3}(?:,\d{3})+|\d+(?:\.\d+)?)(?![\w])")
QUOTE_NUMBER = re.compile(r"(?<![\d.,])(\d{1,3}(?:,\d{3})+|\d+(?:\.\d+)?)(?![\d])")  # the thesis writes units on: 0.41m
REFERENCE_WORD = re.compile(
    r"(?:table|tables|fig\.|figs\.|figure|sec\.|section|ch\.|chapter|chapters|alg\.|algorithm|eq\.|"
    r"§|ref\.|\[)\s*(?:[\d.]+\s*(?:,|/|and|-|–)\s*)*$",
    re.IGNORECASE,
)
THESIS_WORD = re.compile(r"\bthesis(?:'s|’s)?\b", re.IGNORECASE)
CLAUSE_END = re.compile(
    r";|\)|\]|\||\.\s|\.$|\s—\s|\bvs\.?\b|\bours?\b|\bagainst\b|\bwhere\b|\bwe\b|\bvcpp\b|\bhere\b|\bmethod\b|\binstead\b|\bsolver\b|`",
    re.IGNORECASE,
)
NAMED_REF = re.compile(r"\b(Table|Fig\.|Figure)\s*(\d+\.\d+)", re.IGNORECASE)


@dataclass(frozen=True)
class Entry:
    """One passage of the thesis and the numbers it holds."""

    ref: str
    what: str
    values: tuple[float, ...]
    quote: str


@dataclass(frozen=True)
class Citation:
    """A number BENCHMARKS.md attributes to the thesis."""

    line_no: int
    value: float
    text: str
    refs: frozenset[str]


def fold(text: str) -> str:
    """White space folded to single spaces."""
    return " ".join(text.split())


def to_number(token: str) -> float:
    """'2,000' -> 2000.0, '44.8' -> 44.8."""
    return float(token.replace(",", ""))


def load_entries(path: Path) -> list[Entry]:
    """The thesis values file as entries."""
    data = tomllib.loads(path.read_text(encoding="utf-8"))
    return [
        Entry(ref=e["ref"], what=e["what"], values=tuple(float(v) for v in e["values"]),
              quote=e["quote"])
        for e in data["entry"]
    ]


def check_entries(entries: list[Entry], thesis_text: str) -> list[str]:
    """Problems with the values file itself: quotes not in the thesis, values not in quotes."""
    folded = fold(thesis_text)
    problems = []
    for entry in entries:
        if fold(entry.quote) not in folded:
            problems.append(f"thesis_values.toml: {entry.ref} ({entry.what}): quote not found in the thesis")
            continue
        in_quote = {to_number(t) for t in QUOTE_NUMBER.findall(entry.quote)}
        for value in entry.values:
            grouped = f"{value:,.0f}".replace(",", ", ")  # the thesis's "2, 858"
            if value not in in_quote and grouped not in entry.quote:
                problems.append(f"thesis_values.toml: {entry.ref}: {value:g} is not in its quote")
    return problems


def numbers_in(text: str) -> list[float]:
    """The numbers of a span that are values, not references."""
    found = []
    for match in NUMBER.finditer(text):
        if REFERENCE_WORD.search(text[: match.start()]):
            continue
        found.append(to_number(match.group(1)))
    return found


def refs_named(text: str) -> frozenset[str]:
    """Tables and figures a piece of text names, as 'table 3.3' / 'fig 4.9'."""
    return frozenset(f"{'table' if k.lower() == 'table' else 'fig'} {n}" for k, n in NAMED_REF.findall(text))


def inline_citations(line: str) -> list[str]:
    """The clauses of a line that follow the word 'thesis'."""
    spans = []
    for match in THESIS_WORD.finditer(line):
        if re.search(r"\b(?:from|unlike) the\s*$", line[: match.start()], re.IGNORECASE):
            continue  # "deviation from the thesis: ..." goes on with our own numbers
        rest = line[match.end():]
        end = CLAUSE_END.search(rest)
        spans.append(rest[: end.start()] if end else rest)
    return spans


def table_cells(line: str) -> list[str]:
    """Cells of a markdown table row."""
    return [c.strip() for c in line.strip().strip("|").split("|")]


def find_citations(markdown: str) -> list[Citation]:
    """Every number the markdown attributes to the thesis."""
    citations: list[Citation] = []
    heading_refs: frozenset[str] = frozenset()
    block_refs: frozenset[str] = frozenset()
    thesis_columns: list[int] = []
    header_seen = False
    for line_no, line in enumerate(markdown.splitlines(), start=1):
        if line.startswith("#"):
            heading_refs = refs_named(line)
        if not line.strip() or line.startswith(("#", "- ", "* ", "|")):
            block_refs = frozenset()  # a paragraph, bullet or row names its own tables
        block_refs |= refs_named(line)
        is_row = line.lstrip().startswith("|")
        if not is_row:
            thesis_columns, header_seen = [], False
        elif not header_seen:
            cells = table_cells(line)
            thesis_columns = [i for i, c in enumerate(cells) if THESIS_WORD.search(c)]
            header_seen = True
            continue
        elif set(line.replace("|", "").strip()) <= set("-: "):
            continue
        refs = heading_refs | block_refs
        spans = inline_citations(line) if not (is_row and thesis_columns) else []
        if is_row and thesis_columns:
            cells = table_cells(line)
            spans = [cells[i] for i in thesis_columns if i < len(cells)]
        for span in spans:
            for value in numbers_in(span):
                citations.append(Citation(line_no, value, fold(span)[:80], refs))
    return citations


def check_citations(citations: list[Citation], entries: list[Entry]) -> list[str]:
    """Citations whose number is not a listed thesis value (of the named tables, if any)."""
    problems = []
    for cite in citations:
        named = [e for e in entries if refs_named(e.ref) & cite.refs]
        pool = named or entries
        if not any(cite.value in e.values for e in pool):
            where = ", ".join(sorted(cite.refs)) or "any table"
            problems.append(
                f"BENCHMARKS.md:{cite.line_no}: {cite.value:g} is attributed to the thesis but is not "
                f"a listed value of {where}: \"{cite.text}\""
            )
    return problems


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--benchmarks", type=Path, default=ROOT / "BENCHMARKS.md",
                        help="the markdown to check (default: BENCHMARKS.md)")
    parser.add_argument("--thesis", type=Path, default=DEFAULT_THESIS,
                        help="the thesis text (default: ../shared/seed/000_6106fae0c33a0352.txt)")
    parser.add_argument("--values", type=Path, default=ROOT / "tools" / "thesis_values.toml",
                        help="the list of thesis values (default: tools/thesis_values.toml)")
    args = parser.parse_args(argv)
    entries = load_entries(args.values)
    problems = []
    if args.thesis.is_file():
        problems += check_entries(entries, args.thesis.read_text(encoding="utf-8"))
    else:
        print(f"note: {args.thesis} not found; quotes not checked against the thesis")
    problems += check_citations(find_citations(args.benchmarks.read_text(encoding="utf-8")), entries)
    for problem in problems:
        print(problem)
    print(f"{len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
