"""A district scene -> independent sub-problems: one per target mesh (a building, or a cluster of
touching buildings the target adapter merged), with every surface that can matter as occluder."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from vcpp.model.scene import Scene


@dataclass(frozen=True, kw_only=True, eq=False)
class SubProblem:
    """``index`` is the target's place in the district scene; ``scene`` holds that one target and
    the neighbours (other targets and obstacles) within ``reach_m`` of it as obstacles."""

    index: int
    name: str
    scene: Scene


def decompose(scene: Scene, reach_m: float) -> list[SubProblem]:
    """One sub-problem per target mesh. A camera sees a patch from at most the camera's maximum
    depth, and everything that can occlude it, or that a candidate there could collide with,
    lies within that distance of the patch: with ``reach_m`` >= that depth (+ clearance) each
    sub-problem's visibility rows are the district's."""
    solids = [*scene.targets, *scene.obstacles]
    names = [*_names(scene.target_names, len(scene.targets), "target"),
             *_names(scene.obstacle_names, len(scene.obstacles), "obstacle")]
    boxes = np.array([m.bounds for m in solids])  # (s, 2, 3)
    out = []
    for i, mesh in enumerate(scene.targets):
        near = [j for j in range(len(solids)) if j != i and _box_gap_m(boxes[i], boxes[j]) <= reach_m]
        sub = Scene(targets=(mesh,), obstacles=tuple(solids[j] for j in near), ground_z_m=scene.ground_z_m,
                    origin=scene.origin, target_names=(names[i],), obstacle_names=tuple(names[j] for j in near))
        out.append(SubProblem(index=i, name=names[i], scene=sub))
    return out


def _names(given: tuple[str, ...], n: int, kind: str) -> list[str]:
    return list(given) if len(given) == n else [f"{kind}/{i}" for i in range(n)]


def _box_gap_m(a: np.ndarray, b: np.ndarray) -> float:
    """Distance between two axis-aligned boxes (2, 3), 0 when they overlap."""
    gap = np.maximum(0.0, np.maximum(a[0] - b[1], b[0] - a[1]))
    return float(np.linalg.norm(gap))
