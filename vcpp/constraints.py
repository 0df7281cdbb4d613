"""What an option's value may be: its unit (from the field's name) and the constraints declared
in its annotation (annotated-types' ``Gt``/``Ge``/``Lt``/``Le``/``Interval``/``MinLen``/``MaxLen``/
``Len``, ``Unit``, and ``Check``), checked by ``check_value`` and described by ``constraint_text``.

annotated-types only declares (pydantic and msgspec read the same objects); the checking is
written here because importing pydantic.dataclasses took 7x as long as annotated-types (median
517 vs 76 ms under load, tools/results/options/import_cost_ms.txt: the 0.5 s budget of ``vcpp
stages`` alone) and its coercion differs from ``vcpp.options.coerce``'s, and attrs' validators
would mean rewriting every Options dataclass as an attrs class."""

from __future__ import annotations

import dataclasses
import types
import typing
from typing import Annotated, Any, Callable, get_args, get_origin

from annotated_types import BaseMetadata, Ge, Gt, Interval, Le, Len, Lt, MaxLen, MinLen, Unit

SUPPORTED = (Gt, Ge, Lt, Le, MinLen, MaxLen, Unit)
"""annotated-types metadata vcpp checks or shows (with ``Check``); others are refused by name."""


@dataclasses.dataclass(frozen=True)
class Check(BaseMetadata):
    """A constraint no bound can say: ``test(value)`` must hold; ``says`` completes 'must be ...'.
    Give ``test`` as a module-level function (or a builtin): a lambda in an annotation of a
    class sees the class namespace as its globals (``typing.get_type_hints``), not the module's."""

    test: Callable[[Any], bool]
    says: str


def is_plain_file_name(name: str) -> bool:
    return bool(name) and "/" not in name and "\\" not in name and name not in (".", "..")


PLAIN_FILE_NAME = Check(is_plain_file_name, "a plain file name (no folder)")
"""For an exporter's output file name, written inside the plan folder."""

LatLonDeg = tuple[Annotated[float, Interval(ge=-90, le=90)], Annotated[float, Interval(ge=-180, le=180)]]
"""A (latitude, longitude) pair in degrees."""


class OptionValueError(ValueError):
    """An option's value breaks a declared constraint; ``key`` names the option (``scale[1]``)."""

    def __init__(self, key: str, reason: str) -> None:
        self.key, self.reason = key, reason
        super().__init__(f"{key}: {reason}")


UNITS = {"m": "m", "mm": "mm", "um": "um", "s": "s", "ms": "ms", "deg": "deg", "rad": "rad",
         "px": "px", "hz": "Hz", "kg": "kg", "m2": "m^2", "m_s": "m/s", "m_s2": "m/s^2",
         "deg_s": "deg/s", "rad_s": "rad/s", "rad_s2": "rad/s^2", "rad_s3": "rad/s^3",
         "fraction": "0..1", "prob": "0..1", "pp": "percentage points"}
"""Unit of a field from how its name ends (``speed_m_s``: m/s), per the codebase's naming rule."""


def unit_of(name: str) -> str:
    parts = name.split("_")
    for n in (2, 1):
        if len(parts) > n and "_".join(parts[-n:]) in UNITS:
            return UNITS["_".join(parts[-n:])]
    return ""


def check_value(tp: Any, value: Any, key: str) -> None:
    """Check ``value`` against the constraints inside annotation ``tp`` (through unions, tuples)."""
    origin = get_origin(tp)
    if origin is Annotated:
        inner, *meta = get_args(tp)
        check_value(inner, value, key)
        constraints = list(_flat(meta))
        bounds = [m for m in constraints if isinstance(m, (Gt, Ge, Lt, Le))]
        if bounds and not all(_holds(b, value) for b in bounds):
            raise OptionValueError(key, f"must be {bounds_text(bounds, _unit_in(meta, key))}, got {value!r}")
        for m in constraints:
            if isinstance(m, (MinLen, MaxLen)) and not _length_ok(m, value):
                raise OptionValueError(key, f"needs {length_text([m])}, got {len(value)}")
            if isinstance(m, Check) and not m.test(value):
                raise OptionValueError(key, f"must be {m.says}, got {value!r}")
    elif origin in (typing.Union, types.UnionType):
        if value is None:
            return
        arms = [a for a in get_args(tp) if a is not type(None)]
        fitting = [a for a in arms if _fits(a, value)] or arms
        check_value(fitting[0], value, key)
    elif origin in (tuple, list) and isinstance(value, (tuple, list)):
        args = get_args(tp)
        each = args[:1] * len(value) if len(args) == 2 and args[1] is Ellipsis else args
        for i, (arg, item) in enumerate(zip(each, value)):
            check_value(arg, item, f"{key}[{i}]")


def _flat(meta) -> typing.Iterator[Any]:
    for m in meta:
        if isinstance(m, (Interval, Len)):
            yield from _flat(m)
        elif isinstance(m, (*SUPPORTED, Check)):
            yield m
        else:
            raise TypeError(f"option constraint {m!r} is not supported (use Gt, Ge, Lt, Le, Interval, "
                            "MinLen, MaxLen, Len, Unit or vcpp.options.Check)")


def _holds(bound, value) -> bool:
    if isinstance(bound, Gt):
        return value > bound.gt
    if isinstance(bound, Ge):
        return value >= bound.ge
    if isinstance(bound, Lt):
        return value < bound.lt
    return value <= bound.le


def _length_ok(m, value) -> bool:
    return len(value) >= m.min_length if isinstance(m, MinLen) else len(value) <= m.max_length


def _fits(tp: Any, value: Any) -> bool:
    """Whether ``value`` is of the shape of union arm ``tp`` (a tuple for a tuple, else a scalar)."""
    base = get_args(tp)[0] if get_origin(tp) is Annotated else tp
    is_seq = get_origin(base) in (tuple, list)
    return is_seq == isinstance(value, (tuple, list))


def _unit_in(meta, key: str) -> str:
    units = [m.unit for m in _flat(meta) if isinstance(m, Unit)]
    return units[0] if units else unit_of(key.split("[")[0])


def bounds_text(bounds, unit: str = "") -> str:
    """'> 0 m', '>= 1', 'in (0, 1]' for a list of annotated-types bounds."""
    low = next((("(", b.gt) for b in bounds if isinstance(b, Gt)), None) or \
        next((("[", b.ge) for b in bounds if isinstance(b, Ge)), None)
    high = next(((")", b.lt) for b in bounds if isinstance(b, Lt)), None) or \
        next((("]", b.le) for b in bounds if isinstance(b, Le)), None)
    unit = f" {unit}" if unit and unit != "0..1" else ""
    if low and high:
        return f"in {low[0]}{_num(low[1])}, {_num(high[1])}{high[0]}{unit}"
    sign, edge = ({"(": ">", "[": ">="}[low[0]], low[1]) if low else ({")": "<", "]": "<="}[high[0]], high[1])
    return f"{sign} {_num(edge)}{unit}"


def _num(x: float) -> str:
    return str(int(x)) if float(x).is_integer() and abs(x) < 1e15 else f"{x:g}"


def length_text(lengths) -> str:
    """'at least 3 values' / 'at most 6 values' for MinLen/MaxLen."""
    values = lambda n: f"{n} value" if n == 1 else f"{n} values"
    return "; ".join(f"at least {values(m.min_length)}" if isinstance(m, MinLen)
                     else f"at most {values(m.max_length)}" for m in lengths)


def constraint_text(tp: Any, key: str = "") -> str:
    """The declared constraints of annotation ``tp`` as one phrase: '> 0', 'each in [0, 1]'."""
    origin = get_origin(tp)
    if origin is Annotated:
        inner, *meta = get_args(tp)
        flat = list(_flat(meta))
        bounds = [m for m in flat if isinstance(m, (Gt, Ge, Lt, Le))]
        parts = [bounds_text(bounds)] if bounds else []  # the listing shows the unit beside the type
        parts += [length_text([m]) for m in flat if isinstance(m, (MinLen, MaxLen))]
        parts += [m.says for m in flat if isinstance(m, Check)]
        return ", ".join(p for p in [constraint_text(inner, key), *parts] if p)
    if origin in (typing.Union, types.UnionType):
        return ", ".join(t for t in (constraint_text(a, key) for a in get_args(tp)) if t)
    if origin in (tuple, list):
        args = [a for a in get_args(tp) if a is not Ellipsis]
        texts = [constraint_text(a, key) for a in args]
        if texts and all(t == texts[0] for t in texts) and texts[0]:
            return f"each {texts[0]}"
        return ", ".join(f"[{i}] {t}" for i, t in enumerate(texts) if t)
    return ""
