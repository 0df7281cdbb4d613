"""The scene: the target to be seen, obstacles that occlude and must be avoided, the ground."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Annotated, Any, Literal, Mapping

import numpy as np
import trimesh

from vcpp.options import Interval, check_table


@dataclass(frozen=True, kw_only=True)
class GeoOrigin:
    """Geodetic origin of the local east-north-up frame; alt_ref says what alt_m is measured from.

    Also the mission's [origin] table: its ranges are declared and checked by ``check_table``."""

    lat_deg: Annotated[float, Interval(ge=-90, le=90)]
    """latitude of the local frame's origin"""
    lon_deg: Annotated[float, Interval(ge=-180, le=180)]
    """longitude of the local frame's origin"""
    alt_m: float = 0.0
    """altitude of the origin (local z = 0)"""
    alt_ref: Literal["ellipsoid", "amsl"] = "ellipsoid"
    """what alt_m is measured from: the WGS-84 ellipsoid or mean sea level (EGM96 geoid)"""

    def __post_init__(self) -> None:
        check_table(self, "origin")

    def to_dict(self) -> dict[str, Any]:
        """As plan.json's ``frame`` fields."""
        return {"origin_lat_deg": self.lat_deg, "origin_lon_deg": self.lon_deg,
                "origin_alt_m": self.alt_m, "alt_ref": self.alt_ref}


@dataclass(frozen=True, kw_only=True, eq=False)
class ImportSummary:
    """What a target adapter reports about the input it read.

    lines              : printed by ``vcpp scene`` and ``vcpp plan`` (one fact each)
    figures            : JSON-ready figures about the input read, by name (e.g. an OSM file's
                         buildings_read), for scripts and benchmarks
    warnings           : what the reader warned about in the input, one line each
    diagnosis          : JSON-ready findings about the input (e.g. a mesh's defects and repairs),
                         written into plan.json's ``scene.mesh_diagnosis``
    footprints_geojson : a GeoJSON FeatureCollection of the targets' and obstacles' footprints,
                         written by ``vcpp scene`` as footprints.geojson
    """

    lines: tuple[str, ...] = ()
    figures: Mapping[str, Any] = field(default_factory=dict)
    warnings: tuple[str, ...] = ()
    diagnosis: Mapping[str, Any] | None = None
    footprints_geojson: Mapping[str, Any] | None = None


@dataclass(frozen=True, kw_only=True)
class RoundTable:
    """A round table the target stands on, in the scene frame (its mesh is also an obstacle):
    an arm cell's turntable turns about its centre."""

    center_xy_m: tuple[float, float]
    radius_m: float
    height_m: float


@dataclass(frozen=True, kw_only=True, eq=False)
class Scene:
    """Meshes in the local ENU frame (metres). ``targets`` must be seen; all parts occlude.

    ``ground_z_m`` is the height of a ground plane (None: no ground). ``summary`` is the target
    adapter's import summary; ``table`` the table the target stands on, when the target adapter
    knows it (an arm cell).
    """

    targets: tuple[trimesh.Trimesh, ...]
    obstacles: tuple[trimesh.Trimesh, ...] = ()
    ground_z_m: float | None = 0.0
    origin: GeoOrigin | None = None
    target_names: tuple[str, ...] = ()
    obstacle_names: tuple[str, ...] = ()
    summary: ImportSummary = field(default_factory=ImportSummary)
    table: RoundTable | None = None

    @cached_property
    def target(self) -> trimesh.Trimesh:
        """All target parts as one mesh."""
        return _concat(self.targets)

    @cached_property
    def bounds(self) -> np.ndarray:
        """(2, 3) bounds of targets and obstacles."""
        return _bounds(self.targets + self.obstacles)

    @cached_property
    def solids(self) -> trimesh.Trimesh:
        """Targets and obstacles as one mesh (no ground)."""
        return _concat(self.targets + self.obstacles)

    def ground_mesh(self, margin_m: float | None = None) -> trimesh.Trimesh | None:
        """A square ground plane under everything, with a margin (default: the scene's size)."""
        if self.ground_z_m is None:
            return None
        lo, hi = self.bounds
        size = float(np.max(hi - lo))
        pad = size * 2.0 + 10.0 if margin_m is None else margin_m
        x0, y0, x1, y1 = lo[0] - pad, lo[1] - pad, hi[0] + pad, hi[1] + pad
        z = self.ground_z_m
        vertices = np.array([[x0, y0, z], [x1, y0, z], [x1, y1, z], [x0, y1, z]], float)
        return trimesh.Trimesh(vertices, np.array([[0, 1, 2], [0, 2, 3]]), process=False)

    @cached_property
    def occluders(self) -> trimesh.Trimesh:
        """Everything that blocks a line of sight: targets, obstacles and the ground."""
        ground = self.ground_mesh()
        parts = self.targets + self.obstacles + ((ground,) if ground is not None else ())
        return _concat(parts)


def _concat(meshes: tuple[trimesh.Trimesh, ...]) -> trimesh.Trimesh:
    if not meshes:
        return trimesh.Trimesh()
    if len(meshes) == 1:
        return meshes[0]
    return trimesh.util.concatenate(list(meshes))


def _bounds(meshes: tuple[trimesh.Trimesh, ...]) -> np.ndarray:
    lows = np.array([m.bounds[0] for m in meshes])
    highs = np.array([m.bounds[1] for m in meshes])
    return np.array([lows.min(axis=0), highs.max(axis=0)])
