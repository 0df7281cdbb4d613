"""Primitive targets for examples and tests: a box, a cylinder, a union of boxes."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar, Mapping

import numpy as np
import trimesh

from vcpp.errors import StageError
from vcpp.model.scene import Scene
from vcpp.options import Annotated, Ge, Gt, MinLen, Options, coerce
from vcpp.stages import StageBase, StageContext


@dataclass(frozen=True, kw_only=True)
class BoxSpec:
    size_m: tuple[float, float, float]
    center_xy_m: tuple[float, float] = (0.0, 0.0)
    base_z_m: float = 0.0
    yaw_deg: float = 0.0

    def mesh(self) -> trimesh.Trimesh:
        if min(self.size_m) <= 0:
            raise ValueError(f"box size_m must be positive, got {list(self.size_m)}")
        box = trimesh.creation.box(extents=self.size_m)
        box.apply_transform(trimesh.transformations.rotation_matrix(np.radians(self.yaw_deg), [0, 0, 1]))
        box.apply_translation([*self.center_xy_m, self.base_z_m + self.size_m[2] / 2.0])
        return box


def parse_boxes(items: tuple, where: str) -> list[BoxSpec]:
    """Boxes from a list of tables {size_m, center_xy_m, base_z_m, yaw_deg}."""
    boxes = []
    for i, item in enumerate(items):
        here = f"{where}[{i}]"
        unknown = set(item) - {"size_m", "center_xy_m", "base_z_m", "yaw_deg"}
        if unknown:
            raise ValueError(f"{here}: unknown key '{sorted(unknown)[0]}'")
        if "size_m" not in item:
            raise ValueError(f"{here}: missing size_m")
        box = BoxSpec(size_m=coerce(tuple[float, float, float], item["size_m"], here + ".size_m"),
                      center_xy_m=coerce(tuple[float, float], item.get("center_xy_m", (0, 0)), here + ".center_xy_m"),
                      base_z_m=coerce(float, item.get("base_z_m", 0.0), here + ".base_z_m"),
                      yaw_deg=coerce(float, item.get("yaw_deg", 0.0), here + ".yaw_deg"))
        box.mesh()
        boxes.append(box)
    return boxes


def union(meshes: list[trimesh.Trimesh]) -> trimesh.Trimesh:
    if len(meshes) == 1:
        return meshes[0]
    merged = trimesh.boolean.union(meshes, engine="manifold")
    if not merged.is_watertight:
        raise StageError("the union of boxes is not a closed solid")
    return merged


class BoxTarget(StageBase):
    """One box building standing on the ground; optional box obstacles around it."""

    name: ClassVar[str] = "box"

    @dataclass(frozen=True, kw_only=True)
    class Options(Options):
        size_m: tuple[Annotated[float, Gt(0)], Annotated[float, Gt(0)], Annotated[float, Gt(0)]] = (20.0, 30.0, 15.0)
        """box length (east), width (north) and height"""
        center_xy_m: tuple[float, float] = (0.0, 0.0)
        """centre of the box's footprint, local (east, north)"""
        yaw_deg: float = 0.0
        """rotation of the box about the vertical axis"""
        obstacles: tuple[Mapping[str, Any], ...] = ()
        """boxes around it that occlude and must be avoided: tables with size_m, center_xy_m, base_z_m, yaw_deg"""
        ground: bool = True
        """a ground plane at z = 0 that occludes and bounds the airspace"""

        def __post_init__(self) -> None:  # the obstacle tables' keys and values
            parse_boxes(self.obstacles, "obstacles")

    def build(self, ctx: StageContext) -> Scene:
        o = self.options
        box = BoxSpec(size_m=o.size_m, center_xy_m=o.center_xy_m, yaw_deg=o.yaw_deg).mesh()
        return _scene((box,), parse_boxes(o.obstacles, "obstacles"), o.ground, "box")


class CylinderTarget(StageBase):
    """A vertical cylinder (tower, tank) standing on the ground."""

    name: ClassVar[str] = "cylinder"

    @dataclass(frozen=True, kw_only=True)
    class Options(Options):
        radius_m: Annotated[float, Gt(0)] = 5.0
        """radius of the cylinder"""
        height_m: Annotated[float, Gt(0)] = 20.0
        """height of the cylinder, standing on z = 0"""
        sections: Annotated[int, Ge(3)] = 48
        """facets around the circumference (the mantle is a prism with this many sides)"""
        center_xy_m: tuple[float, float] = (0.0, 0.0)
        """centre of the footprint, local (east, north)"""
        obstacles: tuple[Mapping[str, Any], ...] = ()
        """boxes around it that occlude and must be avoided: tables with size_m, center_xy_m, base_z_m, yaw_deg"""
        ground: bool = True
        """a ground plane at z = 0 that occludes and bounds the airspace"""

        def __post_init__(self) -> None:  # the obstacle tables' keys and values
            parse_boxes(self.obstacles, "obstacles")

    def build(self, ctx: StageContext) -> Scene:
        o = self.options
        cyl = trimesh.creation.cylinder(radius=o.radius_m, height=o.height_m, sections=o.sections)
        cyl.apply_translation([*o.center_xy_m, o.height_m / 2.0])
        return _scene((cyl,), parse_boxes(o.obstacles, "obstacles"), o.ground, "cylinder")


class BoxesTarget(StageBase):
    """A building made of several boxes, merged into one closed solid (boolean union)."""

    name: ClassVar[str] = "boxes"

    @dataclass(frozen=True, kw_only=True)
    class Options(Options):
        boxes: Annotated[tuple[Mapping[str, Any], ...], MinLen(1)] = (
            {"size_m": [30, 20, 12]}, {"size_m": [12, 12, 30], "center_xy_m": [8, 0]})
        """the boxes merged into one solid: tables with size_m, center_xy_m, base_z_m, yaw_deg"""
        obstacles: tuple[Mapping[str, Any], ...] = ()
        """boxes around it that occlude and must be avoided: tables with size_m, center_xy_m, base_z_m, yaw_deg"""
        ground: bool = True
        """a ground plane at z = 0 that occludes and bounds the airspace"""

        def __post_init__(self) -> None:  # the box tables' keys and values
            parse_boxes(self.boxes, "boxes")
            parse_boxes(self.obstacles, "obstacles")

    def build(self, ctx: StageContext) -> Scene:
        o = self.options
        solid = union([b.mesh() for b in parse_boxes(o.boxes, "boxes")])
        return _scene((solid,), parse_boxes(o.obstacles, "obstacles"), o.ground, "boxes")


def _scene(targets, obstacle_specs: list[BoxSpec], ground: bool, label: str) -> Scene:
    obstacles = tuple(b.mesh() for b in obstacle_specs)
    return Scene(targets=tuple(targets), obstacles=obstacles, ground_z_m=0.0 if ground else None,
                 target_names=(label,), obstacle_names=tuple(f"obstacle{i}" for i in range(len(obstacles))))
