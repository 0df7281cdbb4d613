"""The `arm-cell` target: a part (mesh file or box) standing centred on a round table or turntable."""
from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import trimesh

from vcpp.errors import InputFileError
from vcpp.model.scene import ImportSummary, RoundTable, Scene
from vcpp.options import Annotated, Gt, Options
from vcpp.stages import StageBase, StageContext

from .cellscene import table_mesh


class ArmCellTarget(StageBase):
    """World frame = robot base frame by default (x forward); the table is an obstacle/occluder."""

    name: ClassVar[str] = "arm-cell"
    conformance_options: ClassVar[dict] = {"size_m": [0.3, 0.4, 0.25]}

    @dataclass(frozen=True, kw_only=True)
    class Options(Options):
        file: str = ""
        """mesh file of the part; a relative path starts at the mission file's folder (empty: a box of size_m)"""
        size_m: tuple[Annotated[float, Gt(0)], Annotated[float, Gt(0)], Annotated[float, Gt(0)]] | None = None
        """stretch the part, after rotating, so its bounding box has these x, y, z sizes (none: use scale)"""
        scale: Annotated[float, Gt(0)] = 1.0
        """uniform factor from file units to metres, used when size_m is none"""
        rotate_deg: tuple[float, float, float] = (0.0, 0.0, 0.0)
        """rotations of the part about the fixed x, y, z axes, in that order"""
        table_xy_m: tuple[float, float] = (0.9, 0.0)
        """centre of the round table in the robot base frame (x forward); the part stands centred on it"""
        table_radius_m: Annotated[float, Gt(0)] = 0.3
        """radius of the table (an obstacle and occluder)"""
        table_height_m: Annotated[float, Gt(0)] = 0.7
        """height of the table top above the floor, where the part's lowest point rests"""
        ground: bool = True
        """a floor plane at z = 0 that occludes and bounds the workspace"""

        def __post_init__(self) -> None:  # across fields
            if not self.file and self.size_m is None:
                raise ValueError("size_m: give the box size (or a mesh file)")

    def build(self, ctx: StageContext) -> Scene:
        o = self.options
        part = self._part(ctx)
        lo, hi = part.bounds
        centre = (lo + hi) / 2.0
        part.apply_translation([o.table_xy_m[0] - centre[0], o.table_xy_m[1] - centre[1], o.table_height_m - lo[2]])
        table = table_mesh(o.table_xy_m, o.table_radius_m, o.table_height_m)
        size = hi - lo
        line = (f"arm cell: part {size[0]:.3f} x {size[1]:.3f} x {size[2]:.3f} m ({len(part.faces)} faces) on a "
                f"round table of radius {o.table_radius_m:g} m, top {o.table_height_m:g} m above the floor")
        return Scene(targets=(part,), obstacles=(table,), ground_z_m=0.0 if o.ground else None,
                     target_names=("part",), obstacle_names=("table",), summary=ImportSummary(lines=(line,)),
                     table=RoundTable(center_xy_m=(float(o.table_xy_m[0]), float(o.table_xy_m[1])),
                                      radius_m=float(o.table_radius_m), height_m=float(o.table_height_m)))

    def _part(self, ctx: StageContext) -> trimesh.Trimesh:
        o = self.options
        if o.file:
            path = ctx.resolve(o.file)
            try:
                mesh = trimesh.load(path, force="mesh", process=True)
            except Exception as exc:  # trimesh raises many types for unreadable files
                raise InputFileError(f"{path}: cannot read the part mesh ({exc})") from None
            if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
                raise InputFileError(f"{path}: no triangles in the part mesh")
        else:
            mesh = trimesh.creation.box(extents=o.size_m)
        if any(o.rotate_deg):
            from scipy.spatial.transform import Rotation

            rot = np.eye(4)
            rot[:3, :3] = Rotation.from_euler("xyz", o.rotate_deg, degrees=True).as_matrix()
            mesh.apply_transform(rot)
        extent = mesh.extents
        factors = np.asarray(o.size_m, float) / extent if o.size_m is not None else np.full(3, o.scale)
        mesh.apply_transform(np.diag([*factors, 1.0]))
        return mesh
