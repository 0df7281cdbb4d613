"""Typed option tables: frozen dataclasses built from TOML tables, rejecting unknown keys.

Document a field with a string literal right after it (an attribute docstring) or with
``field(metadata={"help": "...", "unit": "..."})``; ``option_docs`` reads both for
``vcpp stages KIND NAME``, and the unit defaults to the one the field's name ends with."""

from __future__ import annotations

import ast
import collections.abc
import dataclasses
import inspect
import math
import textwrap
import types
import typing
from typing import Any, Literal, Mapping, TypeVar, get_args, get_origin, get_type_hints

from vcpp.errors import MissionError
from vcpp.registry import did_you_mean

O = TypeVar("O")


@dataclasses.dataclass(frozen=True, kw_only=True)
class Options:
    """Base of every stage's nested ``Options``; subclass it as a frozen, kw_only dataclass.

    Each field's type is checked when a table is parsed; add ``__post_init__`` checks that raise
    ``ValueError`` for impossible values (the message is reported with the field's place).
    """

    def to_dict(self) -> dict[str, Any]:
        return {f.name: _plain(getattr(self, f.name)) for f in dataclasses.fields(self)}


def parse_options(cls: type[O], table: Mapping[str, Any] | None, where: str) -> O:
    """Build ``cls`` from a mission table; unknown keys and wrong types name the key and value."""
    table = dict(table or {})
    fields = {f.name: f for f in dataclasses.fields(cls) if f.init}
    unknown = sorted(set(table) - set(fields))
    if unknown:
        known = ", ".join(sorted(fields)) or "none"
        hint = did_you_mean(unknown[0], fields)
        raise MissionError(where, f"unknown key '{unknown[0]}'{hint} (allowed: {known})")
    hints = get_type_hints(cls)
    values = {k: coerce(hints[k], v, f"{where}.{k}") for k, v in table.items()}
    try:
        return cls(**values)
    except ValueError as exc:
        raise MissionError(where, str(exc)) from None
    except TypeError as exc:  # a required key is missing
        missing = [n for n, f in fields.items() if _required(f) and n not in values]
        if missing:
            raise MissionError(where, f"missing required key '{missing[0]}'") from None
        raise MissionError(where, str(exc)) from None


def coerce(tp: Any, value: Any, where: str) -> Any:
    """Check ``value`` against the annotation ``tp``; ints widen to float, lists become tuples."""
    origin = get_origin(tp)
    if tp is Any:
        return value
    if origin in (typing.Union, types.UnionType):
        args = get_args(tp)
        if value is None and type(None) in args:
            return None
        errors = []
        for arg in (a for a in args if a is not type(None)):
            try:
                return coerce(arg, value, where)
            except MissionError as exc:
                errors.append(exc)
        raise errors[0]
    if origin is Literal:
        if value not in get_args(tp):
            allowed = ", ".join(repr(a) for a in get_args(tp))
            raise MissionError(where, f"{value!r} is not one of {allowed}")
        return value
    if origin in (tuple, list):
        if not isinstance(value, (list, tuple)):
            raise MissionError(where, f"expected a list, got {value!r}")
        args = get_args(tp)
        if origin is tuple and args and args[-1] is not Ellipsis:
            if len(value) != len(args):
                raise MissionError(where, f"expected {len(args)} values, got {len(value)}")
            return tuple(coerce(a, v, f"{where}[{i}]") for i, (a, v) in enumerate(zip(args, value)))
        inner = args[0] if args else Any
        return tuple(coerce(inner, v, f"{where}[{i}]") for i, v in enumerate(value))
    if origin in (dict, collections.abc.Mapping) or tp in (dict,):
        if not isinstance(value, dict):
            raise MissionError(where, f"expected a table, got {value!r}")
        return value
    if tp is bool:
        if not isinstance(value, bool):
            raise MissionError(where, f"expected true or false, got {value!r}")
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise MissionError(where, f"expected an integer, got {value!r}")
        return value
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise MissionError(where, f"expected a number, got {value!r}")
        if not math.isfinite(value):
            raise MissionError(where, f"expected a finite number, got {value!r}")
        return float(value)
    if tp is str:
        if not isinstance(value, str):
            raise MissionError(where, f"expected a string, got {value!r}")
        return value
    return value


UNITS = {"m": "m", "mm": "mm", "um": "um", "s": "s", "ms": "ms", "deg": "deg", "rad": "rad",
         "px": "px", "hz": "Hz", "kg": "kg", "m2": "m^2", "m_s": "m/s", "m_s2": "m/s^2",
         "deg_s": "deg/s", "rad_s": "rad/s", "rad_s2": "rad/s^2", "rad_s3": "rad/s^3",
         "fraction": "0..1", "prob": "0..1"}
"""Unit of a field from how its name ends (``speed_m_s``: m/s), per the codebase's naming rule."""


@dataclasses.dataclass(frozen=True)
class OptionDoc:
    """One option as ``vcpp stages`` prints it."""

    name: str
    type: str
    unit: str
    default: str
    help: str


def option_docs(cls: type) -> list[OptionDoc]:
    """The init fields of an Options dataclass with type, unit, default and one line of meaning."""
    hints = get_type_hints(cls)
    docs = attribute_docstrings(cls)
    out = []
    for f in dataclasses.fields(cls):
        if not f.init:
            continue
        meaning = f.metadata.get("help") or docs.get(f.name, "")
        out.append(OptionDoc(name=f.name, type=type_name(hints.get(f.name, Any)),
                             unit=f.metadata.get("unit") or unit_of(f.name),
                             default=_default_text(f), help=" ".join(meaning.split())))
    return out


def unit_of(name: str) -> str:
    parts = name.split("_")
    for n in (2, 1):
        if len(parts) > n and "_".join(parts[-n:]) in UNITS:
            return UNITS["_".join(parts[-n:])]
    return ""


def attribute_docstrings(cls: type) -> dict[str, str]:
    """``{field: first paragraph of the string literal after it}`` over ``cls`` and its bases."""
    docs: dict[str, str] = {}
    for klass in reversed(cls.__mro__):
        try:
            tree = ast.parse(textwrap.dedent(inspect.getsource(klass)))
        except (OSError, TypeError, SyntaxError):
            continue
        body = tree.body[0].body if tree.body and isinstance(tree.body[0], ast.ClassDef) else []
        for node, after in zip(body, body[1:]):
            if (isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name)
                    and isinstance(after, ast.Expr) and isinstance(after.value, ast.Constant)
                    and isinstance(after.value.value, str)):
                docs[node.target.id] = inspect.cleandoc(after.value.value).split("\n\n")[0]
    return docs


def type_name(tp: Any) -> str:
    """A short readable name for an annotation: 'float | None', 'tuple[float, float, float]'."""
    if isinstance(tp, type) and get_origin(tp) is None:
        return "none" if tp is type(None) else tp.__name__
    origin = get_origin(tp)
    if origin in (typing.Union, types.UnionType):
        return " | ".join(type_name(a) for a in get_args(tp))
    if origin is Literal:
        return " | ".join(repr(a) for a in get_args(tp))
    if origin is not None:
        args = ", ".join("..." if a is Ellipsis else type_name(a) for a in get_args(tp))
        return f"{getattr(origin, '__name__', str(origin))}[{args}]" if args else origin.__name__
    return str(tp).replace("typing.", "")


def _default_text(f: dataclasses.Field) -> str:
    """The default as it would be written in a mission file (TOML-like), 'none' for None."""
    import json

    if f.default is not dataclasses.MISSING:
        value = f.default
    elif f.default_factory is not dataclasses.MISSING:
        value = f.default_factory()
    else:
        return "(required)"
    return "none" if value is None else json.dumps(_plain(value), default=str)


def _required(field: dataclasses.Field) -> bool:
    return field.default is dataclasses.MISSING and field.default_factory is dataclasses.MISSING


def _plain(value: Any) -> Any:
    if isinstance(value, tuple):
        return [_plain(v) for v in value]
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: _plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
    return value
