"""Declared option constraints: checked with the key, the value and the allowed range; described
for the listing; what vcpp cannot check is refused by name, never silently ignored."""

from typing import Annotated

import pytest
from annotated_types import Interval, Len, MultipleOf, Unit

from vcpp.constraints import OptionValueError, bounds_text, check_value, constraint_text
from vcpp.options import Ge, Gt, Le, Lt


@pytest.mark.parametrize("bounds, text", [
    ([Gt(0)], "> 0"), ([Ge(1)], ">= 1"), ([Lt(5)], "< 5"), ([Le(2.5)], "<= 2.5"),
    ([Gt(0), Le(1)], "in (0, 1]"), ([Ge(-90), Le(90)], "in [-90, 90]"), ([Ge(1000)], ">= 1000"),
])
def test_bounds_read_as_ranges(bounds, text):
    assert bounds_text(bounds) == text


def test_units_join_the_message_and_tuples_name_the_element():
    speeds = tuple[Annotated[float, Gt(0)], ...]
    with pytest.raises(OptionValueError, match=r"^limits_rad_s\[2\]: must be > 0 rad/s, got -1.0$"):
        check_value(speeds, (1.0, 2.0, -1.0), "limits_rad_s")
    with pytest.raises(OptionValueError, match=r"^rate: must be in \(0, 10\] Hz, got 20$"):
        check_value(Annotated[int, Interval(gt=0, le=10), Unit("Hz")], 20, "rate")
    check_value(Annotated[float, Gt(0)] | None, None, "edge_m")  # none passes


def test_len_and_descriptions():
    with pytest.raises(OptionValueError, match="^covers: needs at least 1 value, got 0$"):
        check_value(Annotated[tuple[str, ...], Len(1, 3)], (), "covers")
    assert constraint_text(Annotated[tuple[str, ...], Len(1, 3)]) == "at least 1 value, at most 3 values"
    assert constraint_text(tuple[Annotated[float, Ge(0)], Annotated[float, Ge(0)]]) == "each >= 0"


def test_a_constraint_vcpp_cannot_check_is_refused_by_name():
    with pytest.raises(TypeError, match=r"MultipleOf\(multiple_of=2\) is not supported"):
        check_value(Annotated[int, MultipleOf(2)], 3, "count")
