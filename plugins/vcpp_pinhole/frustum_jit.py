"""The geometric visibility tests compiled with numba.

Test points are grouped into small blocks of similar position and normal; a block is skipped for a
camera when its bounding sphere lies outside the depth slab or a side plane of the frustum, or
when its normal cone cannot come within the maximum incidence angle of the camera. Groups of
blocks are culled the same way first. The points of a remaining block are tested together,
without branches; cameras are spread over the cores.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

# Kernels here last milliseconds. With OpenMP's default (active) waiting, a thread that finishes
# early spins while its partner shares a core with another process, and two threads took 4x as
# long as one on a half-busy machine; passive waiting costs nothing measurable when idle. Read
# by the OpenMP runtime numba loads at its first parallel launch (unless the user set it).
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

import numba  # noqa: E402
import numpy as np  # noqa: E402

from vcpp.model.camera import Camera  # noqa: E402

numba.config.THREADING_LAYER_PRIORITY = ["omp", "workqueue", "tbb"]
BLOCK = 16  # points per culling block (one bit each in a uint16 mask)
SUPER = 8  # blocks per culling group, tested before its blocks


@numba.njit(cache=True, inline="always")
def _block_mask(cam, c, rows, xyz, nrm, b):
    """Bit t set when point b*BLOCK+t projects into the image, lies within the depth range and
    faces the camera within the maximum incidence. Branch-free over the block's points (NaN
    padding never passes), so the compiler vectorises it. rows: the camera's depth axis and its
    pixel axes scaled by fx, cx and fy, cy (so u z and v z need no division)."""
    cos2 = cam[8] * cam[8]
    mask = 0
    for t in range(BLOCK):
        j = b * BLOCK + t
        dx, dy, dz = xyz[0, j] - c[0], xyz[1, j] - c[1], xyz[2, j] - c[2]
        z = dx * rows[0, 0] + dy * rows[0, 1] + dz * rows[0, 2]
        uz = dx * rows[1, 0] + dy * rows[1, 1] + dz * rows[1, 2]
        vz = dx * rows[2, 0] + dy * rows[2, 1] + dz * rows[2, 2]
        facing = -(dx * nrm[0, j] + dy * nrm[1, j] + dz * nrm[2, j])
        dist2 = dx * dx + dy * dy + dz * dz
        ok = ((z >= cam[6]) & (z <= cam[7]) & (uz >= 0.0) & (uz <= cam[4] * z) & (vz >= 0.0)
              & (vz <= cam[5] * z) & (facing > 0.0) & (facing * facing >= cos2 * dist2))
        mask |= np.uint32(ok) << t
    return mask


@numba.njit(cache=True, inline="always")
def _popcount(mask):
    n = 0
    while mask:
        mask &= mask - 1
        n += 1
    return n


@numba.njit(cache=True, inline="always", error_model="numpy")
def _group_mask(cam, planes, c, r, bt, first, count):
    """Bit t set when block first+t may hold a passing point, tested without branches (so the
    compiler vectorises it over a group). bt: the block rows transposed, one row per quantity:
    sphere centre (3), radius, normal-cone axis (3), cos and sin of phi = cone half-angle +
    maximum incidence, phi, the lowest p . axis of its points, cos(maximum incidence) -
    2 sin(half-angle / 2).

    A block is out when its sphere lies outside the depth slab or a side plane; or, seen from
    outside the sphere, when no point can face the camera within the incidence limit: each
    needs (c - p).n >= cos(beta)|c - p|, and (c - p).n is at most c.a - min(p.a) +
    2 sin(half / 2)|c - p| with |c - p| within dist -+ rho (the facing slab); or the angle
    between the cone axis and the direction to the camera exceeds phi + asin(rho / dist)."""
    mask = 0
    for t in range(count):
        b = first + t
        dx, dy, dz = bt[0, b] - c[0], bt[1, b] - c[1], bt[2, b] - c[2]
        rho = bt[3, b]
        z = dx * r[0, 2] + dy * r[1, 2] + dz * r[2, 2]
        x = dx * r[0, 0] + dy * r[1, 0] + dz * r[2, 0]
        y = dx * r[0, 1] + dy * r[1, 1] + dz * r[2, 1]
        out = (z + rho < cam[6]) | (z - rho > cam[7])
        for k in range(4):
            out |= planes[k, 0] * x + planes[k, 1] * y + planes[k, 2] * z < -rho
        dist = math.sqrt(dx * dx + dy * dy + dz * dz)
        lead = c[0] * bt[4, b] + c[1] * bt[5, b] + c[2] * bt[6, b] - bt[10, b]
        slab_out = lead < bt[11, b] * dist - abs(bt[11, b]) * rho - 1e-9
        sin_b = rho / dist
        wide = (bt[9, b] >= 0.5 * math.pi) & (sin_b >= bt[8, b])
        cos_b = math.sqrt(max(1.0 - sin_b * sin_b, 0.0))
        cos_axis = -(dx * bt[4, b] + dy * bt[5, b] + dz * bt[6, b]) / dist
        cone_out = (cos_axis < bt[7, b] * cos_b - bt[8, b] * sin_b) & (wide ^ True)
        out |= (dist > rho) & (slab_out | cone_out)
        mask |= np.uint32(out ^ True) << t
    return mask


@numba.njit(cache=True, parallel=True, error_model="numpy")
def _scan(cam, planes, centres, rotations, xyz, nrm, supers_t, blocks_t, bits):
    """Pass 1: for each camera and block, a 16-bit mask of the points that pass; counts. Blocks
    are culled SUPER at a time first, by the bounds of their group, then together."""
    counts = np.zeros(len(centres), np.int64)
    n_blocks = blocks_t.shape[1]
    for i in numba.prange(len(centres)):
        k = 0
        c, r = centres[i], rotations[i]
        rows = np.empty((3, 3))
        for a in range(3):
            rows[0, a] = r[a, 2]
            rows[1, a] = cam[0] * r[a, 0] + cam[2] * r[a, 2]
            rows[2, a] = cam[1] * r[a, 1] + cam[3] * r[a, 2]
        for s in range(supers_t.shape[1]):
            if not _group_mask(cam, planes, c, r, supers_t, s, 1):
                continue
            first = s * SUPER
            count = min(SUPER, n_blocks - first)
            near = _group_mask(cam, planes, c, r, blocks_t, first, count)
            for t in range(count):
                if not (near >> t) & 1:
                    continue
                mask = _block_mask(cam, c, rows, xyz, nrm, first + t)
                if mask:
                    bits[i, first + t] = mask
                    k += _popcount(mask)
        counts[i] = k
    return counts


@numba.njit(cache=True, nogil=True)
def _emit(centres, lifted, order, bits, offsets, first, last, shift, lift, pj, origins, directions, lengths):
    """Pass 2, for cameras first..last-1: the passing points (from ``offsets[first]`` on, so a
    batch writes from 0) and their occlusion rays: from the point lifted off the surface
    (``lifted``, in the occluders' frame shifted by ``shift``) to the camera, as float32 for
    Embree: origin, unit direction, length short of the camera by ``lift``. Point indices are
    the caller's. Serial and without the GIL: batches run on the caller's threads."""
    base = offsets[first]
    for i in range(first, last):
        k = offsets[i] - base
        c0, c1, c2 = centres[i, 0] - shift[0], centres[i, 1] - shift[1], centres[i, 2] - shift[2]
        for b in range(bits.shape[1]):
            mask = bits[i, b]
            if mask == 0:
                continue
            for t in range(BLOCK):
                if not (mask >> t) & 1:
                    continue
                j = b * BLOCK + t
                pj[k] = order[j]
                o0, o1, o2 = lifted[j, 0], lifted[j, 1], lifted[j, 2]
                d0, d1, d2 = c0 - o0, c1 - o1, c2 - o2
                length = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
                inv = 1.0 / length
                origins[k, 0], origins[k, 1], origins[k, 2] = o0, o1, o2
                directions[k, 0], directions[k, 1], directions[k, 2] = d0 * inv, d1 * inv, d2 * inv
                lengths[k] = max(length - lift, 0.0)
                k += 1


@dataclass(frozen=True, eq=False)
class Scan:
    """Pass 1's result for a set of cameras: per (camera, block) point masks and, per camera,
    the range of its passing pairs (``offsets``, (c+1,))."""

    centres: np.ndarray
    bits: np.ndarray
    offsets: np.ndarray

    @property
    def total(self) -> int:
        return int(self.offsets[-1])

    def batches(self, rays: int):
        """Camera ranges (first, last) with about ``rays`` pairs each (a camera is never split)."""
        first, n = 0, len(self.centres)
        while first < n:
            last = int(np.searchsorted(self.offsets, self.offsets[first] + rays, side="right")) - 1
            last = min(max(last, first + 1), n)
            yield first, last
            first = last


class PointBlocks:
    """Test points ordered by normal direction, then along a Morton curve, in blocks of BLOCK."""

    def __init__(self, points_m: np.ndarray, normals: np.ndarray):
        key = _normal_bin(normals) << np.uint64(30) | _morton(points_m)
        self.order = np.argsort(key, kind="stable").astype(np.int32)
        self.points = np.ascontiguousarray(points_m[self.order], float)
        self.normals = np.ascontiguousarray(normals[self.order], float)
        self.blocks = _block_bounds(self.points, self.normals, BLOCK)
        self.supers = _block_bounds(self.points, self.normals, BLOCK * SUPER)
        pad = len(self.blocks) * BLOCK - len(self.points)  # coordinate rows, NaN-padded to whole blocks
        self.xyz = np.ascontiguousarray(np.concatenate([self.points, np.full((pad, 3), np.nan)]).T)
        self.nrm = np.ascontiguousarray(np.concatenate([self.normals, np.zeros((pad, 3))]).T)
        self._lifted_key, self._lifted = None, self.points

    def scan(self, camera: Camera, centres_m: np.ndarray, rotations: np.ndarray) -> Scan:
        """Which points pass the image, depth and incidence tests from each camera."""
        cam, planes = _camera_arrays(camera)
        centres = np.ascontiguousarray(centres_m, float)
        bits = np.zeros((len(centres), len(self.blocks)), np.uint16)
        supers = _with_incidence(self.supers, camera.max_incidence_rad)
        blocks = _with_incidence(self.blocks, camera.max_incidence_rad)
        counts = _scan(cam, planes, centres, np.ascontiguousarray(rotations, float), self.xyz, self.nrm,
                       np.ascontiguousarray(supers.T), np.ascontiguousarray(blocks.T), bits)
        offsets = np.zeros(len(centres) + 1, np.int64)
        np.cumsum(counts, out=offsets[1:])
        return Scan(centres=centres, bits=bits, offsets=offsets)

    def emit(self, scan: Scan, first: int, last: int, rays: "RayBuffer", pj: np.ndarray,
             lift_m: float = 0.0, shift_m: np.ndarray | None = None) -> int:
        """Write the pairs of cameras first..last-1 (their points into ``pj``, their occlusion
        rays into ``rays`` from row 0); returns how many. Rays start ``lift_m`` off the surface
        along its normal and end that far short of the camera, in a frame shifted by ``shift_m``."""
        n = int(scan.offsets[last] - scan.offsets[first])
        shift = np.zeros(3) if shift_m is None else np.asarray(shift_m, float)
        _emit(scan.centres, self.lifted(lift_m, shift), self.order, scan.bits, scan.offsets, first, last,
              shift, float(lift_m), pj, rays.origins, rays.directions, rays.lengths)
        return n

    def lifted(self, lift_m: float, shift: np.ndarray) -> np.ndarray:
        """The points lifted ``lift_m`` along their normals, in the shifted frame (cached)."""
        key = (float(lift_m), tuple(shift))
        if self._lifted_key != key:
            self._lifted = np.ascontiguousarray(self.points + lift_m * self.normals - shift)
            self._lifted_key = key
        return self._lifted

    def pairs(self, camera: Camera, centres_m: np.ndarray, rotations: np.ndarray, lift_m: float = 0.0,
              shift_m: np.ndarray | None = None):
        """All at once: ``offsets`` (v+1,) the range of each viewpoint's pairs, ``points``
        (int32, the caller's indices), and their occlusion rays as float32 (origins shifted by
        ``shift_m``, unit directions, lengths)."""
        scan = self.scan(camera, centres_m, rotations)
        points, rays = np.empty(scan.total, np.int32), RayBuffer(scan.total)
        self.emit(scan, 0, len(scan.centres), rays, points, lift_m, shift_m)
        return scan.offsets, points, (rays.origins, rays.directions, rays.lengths)


class RayBuffer:
    """Room for ``size`` float32 rays (origins, unit directions, lengths), reusable."""

    def __init__(self, size: int):
        self.origins = np.empty((size, 3), np.float32)
        self.directions = np.empty((size, 3), np.float32)
        self.lengths = np.empty(size, np.float32)

    def __len__(self) -> int:
        return len(self.lengths)

    def head(self, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return self.origins[:n], self.directions[:n], self.lengths[:n]


def _with_incidence(blocks: np.ndarray, max_incidence_rad: float) -> np.ndarray:
    """Block rows as ``_group_mask`` reads them: phi = cone half-angle + max incidence."""
    phi = np.minimum(blocks[:, 7] + max_incidence_rad, math.pi)
    slack = math.cos(max_incidence_rad) - 2.0 * np.sin(blocks[:, 7] / 2.0)
    return np.ascontiguousarray(np.column_stack([blocks[:, :7], np.cos(phi), np.sin(phi), phi,
                                                 blocks[:, 8], slack]))


@numba.njit(cache=True)
def _block_bounds(points: np.ndarray, normals: np.ndarray, size: int) -> np.ndarray:
    """(b, 9) for each run of ``size`` points: sphere centre (3), radius, normal-cone axis (3),
    cone half-angle (rad), lowest p . axis over its points."""
    n_blocks = -(-len(points) // size)
    out = np.empty((n_blocks, 9))
    for b in range(n_blocks):
        p, n = points[b * size:(b + 1) * size], normals[b * size:(b + 1) * size]
        for a in range(3):
            out[b, a] = 0.5 * (p[:, a].min() + p[:, a].max())
            out[b, 4 + a] = n[:, a].sum()
        out[b, 3] = math.sqrt(((p - out[b, :3]) ** 2).sum(axis=1).max()) + 1e-9
        norm = math.sqrt((out[b, 4:7] ** 2).sum())
        if norm < 1e-9:  # normals cancel out: any direction
            out[b, 4:7] = (0.0, 0.0, 1.0)
            out[b, 7] = math.pi
        else:
            out[b, 4:7] /= norm
            cosines = n @ out[b, 4:7]
            out[b, 7] = math.acos(min(1.0, max(-1.0, cosines.min())))
        out[b, 7] += 1e-9
        out[b, 8] = (p @ out[b, 4:7]).min()
    return out


def _camera_arrays(camera: Camera) -> tuple[np.ndarray, np.ndarray]:
    cam = np.array([camera.fx_px, camera.fy_px, camera.cx_px, camera.cy_px, camera.width_px,
                    camera.height_px, camera.depth_min_m, camera.depth_max_m,
                    math.cos(camera.max_incidence_rad), camera.max_incidence_rad])
    # inward unit normals of the four side planes through the optical centre (camera axes)
    raw = np.array([[1.0, 0.0, camera.cx_px / camera.fx_px],
                    [-1.0, 0.0, (camera.width_px - camera.cx_px) / camera.fx_px],
                    [0.0, 1.0, camera.cy_px / camera.fy_px],
                    [0.0, -1.0, (camera.height_px - camera.cy_px) / camera.fy_px]])
    return cam, raw / np.linalg.norm(raw, axis=1, keepdims=True)


def _normal_bin(normals: np.ndarray) -> np.ndarray:
    """One of 6 x 16 direction bins: dominant axis and sign, then a 4 x 4 grid on that cube face."""
    major = np.argmax(np.abs(normals), axis=1)
    sign = np.take_along_axis(normals, major[:, None], axis=1)[:, 0] > 0
    face = major * 2 + sign
    rows = np.arange(len(normals))
    others = np.stack([normals[rows, (major + 1) % 3], normals[rows, (major + 2) % 3]], axis=1)
    ratio = others / np.maximum(np.abs(normals[rows, major]), 1e-12)[:, None]
    cell = np.clip(((ratio + 1.0) * 2.0).astype(int), 0, 3)
    return (face * 16 + cell[:, 0] * 4 + cell[:, 1]).astype(np.uint64)


@numba.njit(cache=True)
def _morton(points: np.ndarray) -> np.ndarray:
    """Interleaved bits of the 10-bit grid coordinates of each point in the points' bounds."""
    lo = np.array([points[:, a].min() for a in range(3)])
    span = np.array([max(points[:, a].max() - lo[a], 1e-12) for a in range(3)])
    code = np.zeros(len(points), np.uint64)
    for i in range(len(points)):
        for axis in range(3):
            cell = np.uint64((points[i, axis] - lo[axis]) / span[axis] * 1023)
            for bit in range(10):
                code[i] |= ((cell >> np.uint64(bit)) & np.uint64(1)) << np.uint64(3 * bit + axis)
    return code

