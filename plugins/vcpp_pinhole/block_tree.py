"""The scan's spatial index: test points in blocks along a Morton curve, and a tree of their bounds.

Points are sorted by normal direction, then along a Morton curve on a cubic grid, and cut into
blocks of BLOCK;
level 0 of the tree bounds each block, level L each run of FAN ** L blocks (consecutive, so
spatially close), up to a level of at most FAN nodes. Every node is bounded by a sphere and a
normal cone computed from its own points, so a node that fails a conservative test holds no
passing point and its subtree is skipped. The bounds are plain numpy (``reduceat`` over the
runs): nothing to compile, and ~0.1 ms per level at 2,000 points.
"""

from __future__ import annotations

import math

import numpy as np

BLOCK = 16  # points per culling block (one bit each in a uint16 mask)
FAN = 8  # children per tree node (one bit each in the group test's mask)
ROWS = 9  # bound rows per node, see block_bounds
HALF_ANGLE, LOWEST = 7, 8  # block_bounds' columns: cone half-angle, lowest p . axis
MORTON_BITS = 19  # per axis: 57 bits of curve under the 7 bits of the normal's bin, in a uint64 key


class BlockTree:
    """``order`` (sorted point -> caller's index), the sorted points and normals, and the tree:
    ``levels[L]`` (n_L, ROWS) bounds of the level-L nodes, level 0 the blocks."""

    def __init__(self, points_m: np.ndarray, normals: np.ndarray):
        key = normal_bin(normals) << np.uint64(3 * MORTON_BITS) | morton(points_m)
        self.order = np.argsort(key, kind="stable").astype(np.int32)
        self.points = np.ascontiguousarray(points_m[self.order], float)
        self.normals = np.ascontiguousarray(normals[self.order], float)
        sizes = [BLOCK]
        while -(-len(self.points) // sizes[-1]) > FAN:
            sizes.append(sizes[-1] * FAN)
        self.levels = level_bounds(self.points, self.normals, sizes)


def level_bounds(points: np.ndarray, normals: np.ndarray, sizes: list[int]) -> list[np.ndarray]:
    """``block_bounds`` for each run size at once, over the points repeated once per size (a
    dozen numpy calls in all instead of a dozen per level: their overhead dominates here)."""
    n = len(points)
    starts = np.concatenate([np.arange(0, n, size) + k * n for k, size in enumerate(sizes)])
    rows = block_bounds(np.tile(points, (len(sizes), 1)), np.tile(normals, (len(sizes), 1)), starts)
    return np.split(rows, np.cumsum([-(-n // size) for size in sizes])[:-1])


def block_bounds(points: np.ndarray, normals: np.ndarray, starts: np.ndarray) -> np.ndarray:
    """(b, 9) for each run of points from ``starts[b]`` to the next start: sphere centre (3),
    radius, normal-cone axis (3), cone half-angle (rad), lowest p . axis over its points."""
    run = np.repeat(np.arange(len(starts)), np.diff(np.append(starts, len(points))))
    out = np.empty((len(starts), ROWS))
    out[:, :3] = 0.5 * (np.minimum.reduceat(points, starts) + np.maximum.reduceat(points, starts))
    out[:, 3] = np.sqrt(np.maximum.reduceat(((points - out[run, :3]) ** 2).sum(axis=1), starts)) + 1e-9
    axis = np.add.reduceat(normals, starts)
    norm = np.linalg.norm(axis, axis=1)
    spread = norm < 1e-9  # normals cancel out: any direction
    axis[spread] = (0.0, 0.0, 1.0)
    axis[~spread] /= norm[~spread, None]
    out[:, 4:7] = axis
    cosines = np.minimum.reduceat((normals * axis[run]).sum(axis=1), starts)
    out[:, HALF_ANGLE] = np.where(spread, math.pi, np.arccos(np.clip(cosines, -1.0, 1.0))) + 1e-9
    out[:, LOWEST] = np.minimum.reduceat((points * axis[run]).sum(axis=1), starts)
    return out


def normal_bin(normals: np.ndarray) -> np.ndarray:
    """One of 6 x 16 direction bins: dominant axis and sign, then a 4 x 4 grid on that cube face."""
    major = np.argmax(np.abs(normals), axis=1)
    sign = np.take_along_axis(normals, major[:, None], axis=1)[:, 0] > 0
    face = major * 2 + sign
    rows = np.arange(len(normals))
    others = np.stack([normals[rows, (major + 1) % 3], normals[rows, (major + 2) % 3]], axis=1)
    ratio = others / np.maximum(np.abs(normals[rows, major]), 1e-12)[:, None]
    cell = np.clip(((ratio + 1.0) * 2.0).astype(int), 0, 3)
    return (face * 16 + cell[:, 0] * 4 + cell[:, 1]).astype(np.uint64)


def morton(points: np.ndarray) -> np.ndarray:
    """Interleaved bits of the MORTON_BITS-bit grid coordinates of each point, on one cubic grid
    over the points' bounds: cells of one size on every axis, so runs of the curve stay compact
    however elongated the scene (a grid stretched to each axis's span made 16:1 slivers on a
    row of buildings, and blocks 45 m across)."""
    lo = points.min(axis=0)
    span = max(float((points.max(axis=0) - lo).max()), 1e-12)
    cells = ((points - lo) / span * (2**MORTON_BITS - 1)).astype(np.uint64)
    code = np.zeros(len(points), np.uint64)
    for axis in range(3):
        code |= _spread_bits(cells[:, axis]) << np.uint64(axis)
    return code


def _spread_bits(x: np.ndarray) -> np.ndarray:
    """Bit i of each value (up to 21 bits) moved to bit 3 i (the usual magic-number interleave)."""
    x = x & np.uint64(0x1FFFFF)
    for shift, mask in ((32, 0x1F00000000FFFF), (16, 0x1F0000FF0000FF), (8, 0x100F00F00F00F00F),
                        (4, 0x10C30C30C30C30C3), (2, 0x1249249249249249)):
        x = (x | (x << np.uint64(shift))) & np.uint64(mask)
    return x
