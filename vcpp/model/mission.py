"""The mission file (TOML): what to plan, with which stages and options."""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

from vcpp.errors import InputFileError, MissionError
from vcpp.model.camera import Camera
from vcpp.model.requirement import Requirement
from vcpp.model.scene import GeoOrigin
from vcpp.options import coerce, parse_options

STAGE_KEYS = ("target", "patches", "sampler", "visibility", "solver", "platform")
DEFAULT_STAGES = {"patches": "uniform", "visibility": "pinhole", "solver": "greedy",
                  "platform": "multirotor"}
DEFAULT_OUTPUTS = ("plan-json", "viewpoints-csv", "coverage-ply")
PLANNER_TABLES = ("district",)
"""Top-level tables that hand the whole mission to the plugin command of that name (its
``plan_mission(MissionProblem, ctx) -> Plan``), e.g. [district] to vcpp_district."""
TOP_KEYS = set(STAGE_KEYS) | set(PLANNER_TABLES) | {"seed", "camera", "requirement", "outputs", "checks",
                                                    "origin", "name", "description"}


@dataclass(frozen=True, kw_only=True)
class StageSpec:
    """A stage chosen by name plus its raw options table (checked by the stage's Options)."""

    kind: str
    name: str
    options: Mapping[str, Any] = field(default_factory=dict)
    where: str = ""


@dataclass(frozen=True, kw_only=True)
class Mission:
    """A parsed mission; ``raw`` is the TOML as read, written back into plan.json."""

    path: Path
    seed: int
    camera: Camera
    requirement: Requirement
    stages: Mapping[str, StageSpec]
    outputs: tuple[StageSpec, ...]
    checks: tuple[StageSpec, ...]
    origin: GeoOrigin | None
    raw: Mapping[str, Any]

    @property
    def directory(self) -> Path:
        """The mission file's folder, where its relative paths start."""
        return self.path.parent


def load_mission(path: str | Path) -> Mission:
    """Read and validate a mission file; errors name the key and the value."""
    path = Path(path)
    if not path.is_file():
        raise InputFileError(f"mission file not found: {path}")
    try:
        raw = tomllib.loads(path.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise InputFileError(f"{path}: not valid TOML ({exc})") from None
    return parse_mission(raw, path)


def parse_mission(raw: Mapping[str, Any], path: Path) -> Mission:
    """The mission of a parsed TOML document; every table's keys and values checked here."""
    unknown = sorted(set(raw) - TOP_KEYS)
    if unknown:
        raise MissionError(unknown[0], f"unknown top-level key (allowed: {', '.join(sorted(TOP_KEYS))})")
    seed = coerce(int, raw.get("seed", 0), "seed")
    if "target" not in raw:
        raise MissionError("target", "missing [target] table (e.g. name = \"mesh\")")
    if "camera" not in raw:
        raise MissionError("camera", "missing [camera] table")
    camera = Camera.from_table(_table(raw, "camera"))
    requirement = parse_options(Requirement, _table(raw, "requirement"), "requirement")
    stages = {k: _stage(raw, k) for k in STAGE_KEYS}
    outputs = _stage_list(raw, "outputs", [{"name": n} for n in DEFAULT_OUTPUTS])
    checks = _stage_list(raw, "checks", [])
    return Mission(path=path.resolve(), seed=seed, camera=camera, requirement=requirement,
                   stages=stages, outputs=outputs, checks=checks, origin=_origin(raw), raw=dict(raw))


def _table(raw: Mapping[str, Any], key: str) -> dict:
    value = raw.get(key, {})
    if not isinstance(value, dict):
        raise MissionError(key, f"expected a table, got {value!r}")
    return value


def _stage(raw: Mapping[str, Any], kind: str) -> StageSpec:
    table = dict(_table(raw, kind))
    name = table.pop("name", DEFAULT_STAGES.get(kind))
    if name is None:
        raise MissionError(f"{kind}.name", "missing (which stage to use)")
    return StageSpec(kind=kind, name=coerce(str, name, f"{kind}.name"), options=table, where=kind)


def _stage_list(raw: Mapping[str, Any], key: str, default: list) -> tuple[StageSpec, ...]:
    items = raw.get(key, default)
    if not isinstance(items, list):
        raise MissionError(key, f"expected a list of tables ([[{key}]]), got {items!r}")
    specs = []
    for i, item in enumerate(items):
        where = f"{key}[{i}]"
        if not isinstance(item, dict) or "name" not in item:
            raise MissionError(where, "each entry needs name = \"...\"")
        table = dict(item)
        name = coerce(str, table.pop("name"), f"{where}.name")
        specs.append(StageSpec(kind=key, name=name, options=table, where=where))
    return tuple(specs)


def _origin(raw: Mapping[str, Any]) -> GeoOrigin | None:
    return parse_options(GeoOrigin, _table(raw, "origin"), "origin") if "origin" in raw else None