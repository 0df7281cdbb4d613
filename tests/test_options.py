"""Typed option tables: unknown keys, wrong types and impossible values name key and value;
declared constraints are checked in one place and shown by the listing."""

from dataclasses import dataclass
from typing import Annotated, Literal

import pytest

from vcpp.errors import MissionError
from vcpp.options import PLAIN_FILE_NAME, Ge, Gt, Interval, MinLen, Options, option_docs, option_help, parse_options


@dataclass(frozen=True, kw_only=True)
class Example(Options):
    count: int = 3
    speed_m_s: float = 1.0
    mode: Literal["a", "b"] = "a"
    home_m: tuple[float, float, float] | None = None
    required: str = "x"

    def __post_init__(self):
        if self.count < 1:
            raise ValueError(f"count must be >= 1, got {self.count}")


def test_defaults_and_widening():
    o = parse_options(Example, {"speed_m_s": 2, "home_m": [1, 2, 3]}, "sampler")
    assert o.speed_m_s == 2.0 and isinstance(o.speed_m_s, float)
    assert o.home_m == (1.0, 2.0, 3.0)
    assert o.to_dict()["home_m"] == [1.0, 2.0, 3.0]


@pytest.mark.parametrize("table, fragment", [
    ({"cuont": 2}, "sampler: unknown key 'cuont'"),
    ({"count": "2"}, "sampler.count: expected an integer, got '2'"),
    ({"count": True}, "sampler.count: expected an integer, got True"),
    ({"mode": "c"}, "sampler.mode: 'c' is not one of 'a', 'b'"),
    ({"home_m": [1, 2]}, "sampler.home_m: expected 3 values, got 2"),
    ({"speed_m_s": float("nan")}, "sampler.speed_m_s: expected a finite number"),
    ({"count": 0}, "sampler: count must be >= 1, got 0"),
])
def test_bad_values_name_the_key(table, fragment):
    with pytest.raises(MissionError) as err:
        parse_options(Example, table, "sampler")
    assert fragment in str(err.value)


@dataclass(frozen=True, kw_only=True)
class Declared(Options):
    count: Annotated[int, Ge(1)] = 3
    """how many"""
    share: Annotated[float, Interval(gt=0, le=1)] = 0.5
    edge_m: Annotated[float, Gt(0)] | None = None
    sizes_m: tuple[Annotated[float, Gt(0)], ...] = (1.0,)
    ring: Annotated[tuple[tuple[float, float], ...], MinLen(3)] | None = None
    name: Annotated[str, PLAIN_FILE_NAME] = "out.csv"
    low_m: float = 0.0
    high_m: float = 1.0

    def __post_init__(self):  # no super() call: the declared checks still run first
        if self.low_m >= self.high_m:
            raise ValueError(f"low_m: must be below high_m ({self.low_m} >= {self.high_m})")


@pytest.mark.parametrize("table, message", [
    ({"count": 0}, "stage.count: must be >= 1, got 0"),
    ({"share": 0}, "stage.share: must be in (0, 1], got 0.0"),
    ({"share": 1.5}, "stage.share: must be in (0, 1], got 1.5"),
    ({"edge_m": -2}, "stage.edge_m: must be > 0 m, got -2.0"),
    ({"sizes_m": [1, 0]}, "stage.sizes_m[1]: must be > 0 m, got 0.0"),
    ({"ring": [[0, 0], [1, 1]]}, "stage.ring: needs at least 3 values, got 2"),
    ({"name": "../x.csv"}, "stage.name: must be a plain file name (no folder), got '../x.csv'"),
    ({"low_m": 2.0}, "stage: low_m: must be below high_m (2.0 >= 1.0)"),
])
def test_declared_constraints_name_key_value_and_range(table, message):
    with pytest.raises(MissionError) as err:
        parse_options(Declared, table, "stage")
    assert str(err.value) == message


def test_declared_constraints_hold_for_direct_construction_and_none():
    with pytest.raises(ValueError, match=r"^count: must be >= 1, got 0$"):
        Declared(count=0)
    assert Declared(edge_m=None, ring=None).edge_m is None
    assert Declared(count=0 + 1, ring=((0, 0), (1, 0), (0, 1))).count == 1


def test_listing_shows_the_declared_range():
    docs = {d.name: d for d in option_docs(Declared)}
    assert docs["count"].allowed == ">= 1" and docs["share"].allowed == "in (0, 1]"
    assert docs["edge_m"].allowed == "> 0" and docs["edge_m"].unit == "m" and docs["edge_m"].type == "float | none"
    assert docs["sizes_m"].allowed == "each > 0" and docs["ring"].allowed == "at least 3 values"
    assert docs["low_m"].allowed == "" and docs["name"].allowed == "a plain file name (no folder)"
    assert option_help(Declared, "count") == "how many (>= 1)"
