"""Placing a mesh in the local frame: scale, rotate, translate, stand it on the ground."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh

from vcpp.options import Annotated, Gt, Options


@dataclass(frozen=True, kw_only=True)
class Placement(Options):
    """``scale`` multiplies; ``height_m`` (when set) rescales uniformly to that height instead;
    rotations in degrees about x, y, z (applied in that order); ``on_ground`` puts the lowest
    point at ``ground_z_m`` and ``center_xy`` centres the footprint on ``translate_m``.
    Declared once: the mesh target's options extend it."""

    scale: Annotated[float, Gt(0)] | tuple[Annotated[float, Gt(0)], Annotated[float, Gt(0)], Annotated[float, Gt(0)]] = 1.0
    """factor from file units to metres, one for all axes or one per x, y, z (ignored when height_m is set)"""
    height_m: Annotated[float, Gt(0)] | None = None
    """rescale uniformly so the mesh is this tall after rotation (none: use scale)"""
    rotate_deg: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """rotations about the x, y, z axes, applied in that order before scaling (e.g. [90, 0, 0] for a Y-up file)"""
    translate_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """shift in local (east, north, up) metres, applied after scaling and rotating"""
    on_ground: bool = True
    """move the mesh vertically so its lowest point rests on the ground (ground_z_m, when ground is true)"""
    center_xy: bool = True
    """centre the footprint's bounding box on translate_m's (east, north)"""


def place(mesh: trimesh.Trimesh, p: Placement, ground_z_m: float | None) -> trimesh.Trimesh:
    mesh = mesh.copy()
    for axis, angle in zip(np.eye(3), p.rotate_deg):
        if angle:
            mesh.apply_transform(trimesh.transformations.rotation_matrix(np.radians(angle), axis))
    scale = np.broadcast_to(np.asarray(p.scale, float), (3,))
    if p.height_m is not None:
        scale = np.full(3, p.height_m / max(mesh.extents[2], 1e-12))
    mesh.apply_transform(np.diag([*scale, 1.0]))
    lo, hi = mesh.bounds
    shift = np.asarray(p.translate_m, float).copy()
    if p.center_xy:
        shift[:2] -= (lo[:2] + hi[:2]) / 2.0
    if p.on_ground and ground_z_m is not None:
        shift[2] += ground_z_m - lo[2]
    mesh.apply_translation(shift)
    return mesh
