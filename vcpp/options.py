"""Typed option tables: frozen dataclasses built from TOML tables, rejecting unknown keys.

Document a field with a string literal right after it (an attribute docstring) or with
``field(metadata={"help": "...", "unit": "..."})``; ``option_docs`` reads both for
``vcpp stages KIND NAME``, and the unit defaults to the one the field's name ends with.

Declare a field's allowed values in its annotation with annotated-types' constraints
(re-exported here from ``vcpp.constraints``), ``count: Annotated[int, Ge(1)] = 8``,
``share: Annotated[float, Interval(gt=0, le=1)]``, ``sizes_m: tuple[Annotated[float, Gt(0)],
...]``, ``MinLen(3)``, or ``Check(test, "a plain file name")`` for what a bound cannot say;
``Options`` checks them all in one place (``check_declared``, before a subclass's own
``__post_init__``) and the listing shows them."""

from __future__ import annotations

import ast
import collections.abc
import dataclasses
import functools
import inspect
import math
import textwrap
import types
import typing
from typing import Annotated, Any, Literal, Mapping, TypeVar, get_args, get_origin, get_type_hints

from vcpp.constraints import (PLAIN_FILE_NAME, Check, Ge, Gt, Interval, LatLonDeg, Le, Len, Lt, MaxLen, MinLen,
                              OptionValueError, Unit, check_value, constraint_text, unit_of)
from vcpp.errors import MissionError
from vcpp.registry import did_you_mean

__all__ = ["Annotated", "Check", "Ge", "Gt", "Interval", "LatLonDeg", "Le", "Len", "Lt", "MaxLen", "MinLen",
           "OptionValueError", "Options", "PLAIN_FILE_NAME", "Unit", "check_declared", "check_table", "option_docs", "option_help",
           "parse_options"]

O = TypeVar("O")


@dataclasses.dataclass(frozen=True, kw_only=True)
class Options:
    """Base of every stage's nested ``Options``; subclass it as a frozen, kw_only dataclass.

    Each field's type is checked when a table is parsed and its declared constraints
    (``Annotated[int, Ge(1)]``) whenever an instance is made; a ``__post_init__`` of a subclass
    is for checks across fields only (raise ``ValueError`` naming the key): it runs after the
    declared checks, so it may rely on them.
    """

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        own = cls.__dict__.get("__post_init__")
        if own is not None and not getattr(own, "_after_declared", False):
            @functools.wraps(own)
            def __post_init__(self) -> None:  # declared checks first, then the subclass's own
                check_declared(self)
                own(self)

            __post_init__._after_declared = True
            cls.__post_init__ = __post_init__

    def __post_init__(self) -> None:
        check_declared(self)

    def to_dict(self) -> dict[str, Any]:
        """Every field's value, JSON-ready (as plan.json's ``stages`` records them)."""
        return {f.name: _plain(getattr(self, f.name)) for f in dataclasses.fields(self)}


def check_declared(options: Options) -> None:
    """Raise ``OptionValueError`` for the first field whose value breaks its declared constraints."""
    for name, tp in _constrained_fields(type(options)):
        check_value(tp, getattr(options, name), name)


def check_table(table: Any, where: str) -> None:
    """``check_declared`` for a dataclass that is a mission table of its own ([camera],
    [requirement], [origin]): a broken constraint is a MissionError naming ``where.key``."""
    try:
        check_declared(table)
    except OptionValueError as exc:
        raise MissionError(f"{where}.{exc.key}", exc.reason) from None


@functools.cache
def _constrained_fields(cls: type) -> tuple[tuple[str, Any], ...]:
    hints = get_type_hints(cls, include_extras=True)
    return tuple((f.name, hints[f.name]) for f in dataclasses.fields(cls)
                 if f.name in hints and _has_constraints(hints[f.name]))


def _has_constraints(tp: Any) -> bool:
    if get_origin(tp) is Annotated:
        return True
    return any(_has_constraints(a) for a in get_args(tp) if a is not Ellipsis)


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
    except OptionValueError as exc:
        raise MissionError(f"{where}.{exc.key}" if where else exc.key, exc.reason) from None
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
    if origin is Annotated:  # constraints are checked when the Options instance is made
        return coerce(get_args(tp)[0], value, where)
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


@dataclasses.dataclass(frozen=True)
class OptionDoc:
    """One option as ``vcpp stages`` prints it."""

    name: str
    type: str
    unit: str
    default: str
    help: str
    allowed: str = ""
    """the declared constraints as a phrase ('> 0', 'in (0, 1]', 'each >= 0'), '' when none"""


def option_docs(cls: type) -> list[OptionDoc]:
    """The init fields of an Options dataclass with type, unit, default and one line of meaning."""
    hints = get_type_hints(cls, include_extras=True)
    docs = attribute_docstrings(cls)
    out = []
    for f in dataclasses.fields(cls):
        if not f.init:
            continue
        meaning = f.metadata.get("help") or docs.get(f.name, "")
        tp = hints.get(f.name, Any)
        out.append(OptionDoc(name=f.name, type=type_name(tp), unit=f.metadata.get("unit") or _unit_of_type(tp, f.name),
                             default=_default_text(f), help=" ".join(meaning.split()),
                             allowed=constraint_text(tp, f.name)))
    return out


def _unit_of_type(tp: Any, name: str) -> str:
    """A ``Unit`` declared anywhere in the annotation, else the unit the name ends with."""
    if get_origin(tp) is Annotated:
        units = [m.unit for m in get_args(tp)[1:] if isinstance(m, Unit)]
        if units:
            return units[0]
    for arg in get_args(tp):
        if get_origin(arg) is Annotated or get_args(arg):
            unit = _unit_of_type(arg, "")
            if unit:
                return unit
    return unit_of(name) if name else ""


def option_help(cls: type, name: str) -> str:
    """One option's meaning with its unit and allowed values, for a command-line argument's help:
    'k of the k-fold cross-validation (>= 2)'."""
    doc = next(d for d in option_docs(cls) if d.name == name)
    extra = ", ".join(x for x in (f"[{doc.unit}]" if doc.unit else "", doc.allowed) if x)
    return f"{doc.help} ({extra})" if extra else doc.help


@functools.cache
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
    if origin is Annotated:
        return type_name(get_args(tp)[0])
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
