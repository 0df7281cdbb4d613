"""The geometric visibility tests compiled with numba, walking the culling-block tree.

For each camera the tree of ``block_tree`` is walked from the top: a node is skipped with its
whole subtree when its bounding sphere lies outside the depth slab or a side plane of the
frustum, or when its normal cone cannot come within the maximum incidence angle of the camera,
so a camera visits the blocks near its frustum, not every block. The points of a remaining block
are tested together, without branches. The kernels are plain loops without ``parallel``: they
compile in about a second and release the GIL, so the caller runs them on its own threads.
"""

from __future__ import annotations

import math
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numba
import numpy as np

from vcpp.model.camera import Camera

from vcpp_pinhole.block_tree import BLOCK, FAN, HALF_ANGLE, LOWEST, BlockTree

# numba's thread count is the callers' (casting.py); reading it loads a threading layer: prefer
# OpenMP, as the TBB found here is too old and warns.
numba.config.THREADING_LAYER_PRIORITY = ["omp", "workqueue", "tbb"]
ALL_PAIRS = 2**62  # a pair budget that never stops a scan
ENTRIES = 4_000_000  # at most this many blocks seen (+ one camera's worth) per scan, 6 B each
CAMERAS_PER_SCAN = 65536
# Positions in the camera vector ``cam`` the kernels read (built by ``_camera_arrays``); numba
# folds these module constants into the compiled code, so naming them costs nothing.
FX, FY, CX, CY, WIDTH, HEIGHT, DEPTH_MIN, DEPTH_MAX, COS_INCIDENCE = range(9)
# Positions in a tree node's row as ``_group_mask`` reads it (built by ``_with_incidence``): the
# bounds of ``block_tree.block_bounds`` with the maximum incidence folded in.
(CENTRE_X, CENTRE_Y, CENTRE_Z, RADIUS, AXIS_X, AXIS_Y, AXIS_Z, COS_PHI, SIN_PHI, PHI, LOWEST_ALONG_AXIS,
 FACING_SLACK) = range(12)
MIN_CAMERAS_PER_THREAD = 64  # fewer are scanned on one thread  # a scan's per-camera arrays stay small however many cameras remain


@numba.njit(cache=True, inline="always")
def _block_mask(cam, c, rows, xyz, nrm, b):
    """Bit t set when point b*BLOCK+t projects into the image, lies within the depth range and
    faces the camera within the maximum incidence. Branch-free over the block's points (NaN
    padding never passes), so the compiler vectorises it. rows: the camera's depth axis and its
    pixel axes scaled by fx, cx and fy, cy (so u z and v z need no division)."""
    cos2 = cam[COS_INCIDENCE] * cam[COS_INCIDENCE]
    mask = 0
    for t in range(BLOCK):
        j = b * BLOCK + t
        dx, dy, dz = xyz[0, j] - c[0], xyz[1, j] - c[1], xyz[2, j] - c[2]
        z = dx * rows[0, 0] + dy * rows[0, 1] + dz * rows[0, 2]
        uz = dx * rows[1, 0] + dy * rows[1, 1] + dz * rows[1, 2]
        vz = dx * rows[2, 0] + dy * rows[2, 1] + dz * rows[2, 2]
        facing = -(dx * nrm[0, j] + dy * nrm[1, j] + dz * nrm[2, j])
        dist2 = dx * dx + dy * dy + dz * dz
        ok = ((z >= cam[DEPTH_MIN]) & (z <= cam[DEPTH_MAX]) & (uz >= 0.0) & (uz <= cam[WIDTH] * z)
              & (vz >= 0.0) & (vz <= cam[HEIGHT] * z) & (facing > 0.0) & (facing * facing >= cos2 * dist2))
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
        dx, dy, dz = bt[CENTRE_X, b] - c[0], bt[CENTRE_Y, b] - c[1], bt[CENTRE_Z, b] - c[2]
        rho = bt[RADIUS, b]
        z = dx * r[0, 2] + dy * r[1, 2] + dz * r[2, 2]
        x = dx * r[0, 0] + dy * r[1, 0] + dz * r[2, 0]
        y = dx * r[0, 1] + dy * r[1, 1] + dz * r[2, 1]
        out = (z + rho < cam[DEPTH_MIN]) | (z - rho > cam[DEPTH_MAX])
        for k in range(4):
            out |= planes[k, 0] * x + planes[k, 1] * y + planes[k, 2] * z < -rho
        dist = math.sqrt(dx * dx + dy * dy + dz * dz)
        lead = (c[0] * bt[AXIS_X, b] + c[1] * bt[AXIS_Y, b] + c[2] * bt[AXIS_Z, b]
                - bt[LOWEST_ALONG_AXIS, b])
        slab_out = lead < bt[FACING_SLACK, b] * dist - abs(bt[FACING_SLACK, b]) * rho - 1e-9
        sin_b = rho / dist
        wide = (bt[PHI, b] >= 0.5 * math.pi) & (sin_b >= bt[SIN_PHI, b])
        cos_b = math.sqrt(max(1.0 - sin_b * sin_b, 0.0))
        cos_axis = -(dx * bt[AXIS_X, b] + dy * bt[AXIS_Y, b] + dz * bt[AXIS_Z, b]) / dist
        cone_out = (cos_axis < bt[COS_PHI, b] * cos_b - bt[SIN_PHI, b] * sin_b) & (wide ^ True)
        out |= (dist > rho) & (slab_out | cone_out)
        mask |= np.uint32(out ^ True) << t
    return mask


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _scan(cam, planes, centres, rotations, xyz, nrm, tree_t, level_first, level_count, max_pairs,
          entry_block, entry_mask, entry_end, pair_end):
    """Pass 1, camera after camera: the blocks holding passing points, each with the 16-bit mask
    of those points (``entry_block``, ``entry_mask``, ending at ``entry_end[i]`` for camera i),
    and the pairs so far (``pair_end``). Stops before a camera that would take the pairs past
    ``max_pairs`` or overflow the entries (the first camera is always taken: the entries hold
    at least one per block). Returns (cameras scanned, tree nodes tested)."""
    top = len(level_first) - 1
    stack_level = np.empty(FAN * (top + 1), np.int64)
    stack_node = np.empty(FAN * (top + 1), np.int64)
    rows = np.empty((3, 3))
    e, pairs, tested = 0, 0, 0
    for i in range(len(centres)):
        c, r = centres[i], rotations[i]
        for a in range(3):
            rows[0, a] = r[a, 2]
            rows[1, a] = cam[FX] * r[a, 0] + cam[CX] * r[a, 2]
            rows[2, a] = cam[FY] * r[a, 1] + cam[CY] * r[a, 2]
        level, node, sp, full = top + 1, 0, 0, False  # from a virtual root over the top level
        while True:
            child, first = level - 1, node * FAN
            count = min(FAN, level_count[child] - first)
            near = _group_mask(cam, planes, c, r, tree_t, level_first[child] + first, count)
            tested += count
            for t in range(count - 1, -1, -1):  # pushed in reverse: visited in ascending order
                if (near >> t) & 1 and child > 0:
                    stack_level[sp], stack_node[sp] = child, first + t
                    sp += 1
            for t in range(count if child == 0 else 0):
                if not (near >> t) & 1:
                    continue
                mask = _block_mask(cam, c, rows, xyz, nrm, first + t)
                if mask:
                    if e == len(entry_block):
                        full = True
                        break
                    entry_block[e], entry_mask[e] = first + t, mask
                    e += 1
                    pairs += _popcount(mask)
            if full or sp == 0:
                break
            sp -= 1
            level, node = stack_level[sp], stack_node[sp]
        if i > 0 and (full or pairs > max_pairs):
            return i, tested
        entry_end[i], pair_end[i] = e, pairs
    return len(centres), tested


@numba.njit(cache=True, nogil=True)
def _emit(centres, lifted, order, entry_block, entry_mask, entry_offsets, offsets, first, last, shift, lift,
          pj, origins, directions, lengths):
    """Pass 2, for cameras first..last-1: the passing points (from ``offsets[first]`` on, so a
    batch writes from 0) and their occlusion rays: from the point lifted off the surface
    (``lifted``, in the occluders' frame shifted by ``shift``) to the camera, as float32 for
    Embree: origin, unit direction, length short of the camera by ``lift``. Point indices are
    the caller's. Serial and without the GIL: batches run on the caller's threads."""
    base = offsets[first]
    for i in range(first, last):
        k = offsets[i] - base
        c0, c1, c2 = centres[i, 0] - shift[0], centres[i, 1] - shift[1], centres[i, 2] - shift[2]
        for e in range(entry_offsets[i], entry_offsets[i + 1]):
            mask, b = entry_mask[e], entry_block[e]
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
    """Pass 1's result for a run of cameras: the blocks seen from each, with their point masks
    (``entry_block``, ``entry_mask``, camera c's in ``entry_offsets[c]:entry_offsets[c+1]``),
    the range of each camera's passing pairs (``offsets``, (c+1,)) and the tree nodes tested."""

    centres: np.ndarray
    entry_block: np.ndarray
    entry_mask: np.ndarray
    entry_offsets: np.ndarray
    offsets: np.ndarray
    tested: int

    @property
    def total(self) -> int:
        return int(self.offsets[-1])

    @staticmethod
    def concat(parts: list["Scan"]) -> "Scan":
        """The scans of consecutive runs of cameras as one."""
        if len(parts) == 1:
            return parts[0]
        ends = [int(p.entry_offsets[-1]) for p in parts]
        entry_shift = np.cumsum([0] + ends[:-1])
        pair_shift = np.cumsum([0] + [p.total for p in parts[:-1]])
        return Scan(centres=np.concatenate([p.centres for p in parts]),
                    entry_block=np.concatenate([p.entry_block[:e] for p, e in zip(parts, ends)]),
                    entry_mask=np.concatenate([p.entry_mask[:e] for p, e in zip(parts, ends)]),
                    entry_offsets=np.concatenate([[0]] + [p.entry_offsets[1:] + k for p, k in zip(parts, entry_shift)]),
                    offsets=np.concatenate([[0]] + [p.offsets[1:] + k for p, k in zip(parts, pair_shift)]),
                    tested=sum(p.tested for p in parts))

    def batches(self, rays: int):
        """Camera ranges (first, last) with about ``rays`` pairs each (a camera is never split)."""
        first, n = 0, len(self.centres)
        while first < n:
            last = int(np.searchsorted(self.offsets, self.offsets[first] + rays, side="right")) - 1
            last = min(max(last, first + 1), n)
            yield first, last
            first = last


class PointBlocks:
    """The test points in their culling-block tree, NaN-padded to whole blocks for the kernels."""

    def __init__(self, points_m: np.ndarray, normals: np.ndarray):
        tree = BlockTree(points_m, normals)
        self.order, self.points, self.normals, self.levels = tree.order, tree.points, tree.normals, tree.levels
        self.blocks = tree.levels[0]
        pad = len(self.blocks) * BLOCK - len(self.points)
        self.xyz = np.ascontiguousarray(np.concatenate([self.points, np.full((pad, 3), np.nan)]).T)
        self.nrm = np.ascontiguousarray(np.concatenate([self.normals, np.zeros((pad, 3))]).T)
        self.level_count = np.array([len(level) for level in self.levels], np.int64)
        self.level_first = np.concatenate([[0], np.cumsum(self.level_count)[:-1]]).astype(np.int64)
        self._tree_key, self._tree_t = None, None
        self._pairs_per_camera = 0.0  # seen by the last scan: sizes the next one's runs
        self._lifted_key, self._lifted = None, self.points

    def scan(self, camera: Camera, centres_m: np.ndarray, rotations: np.ndarray, max_pairs: int = ALL_PAIRS,
             threads: int = 1) -> Scan:
        """Which points pass the image, depth and incidence tests from each of the first cameras,
        as many as keep the pairs within ``max_pairs`` (at least one, at most CAMERAS_PER_SCAN):
        ``len(scan.centres)``. With ``threads`` > 1 the cameras are cut into that many runs
        scanned at once, each within its share of the budget; the runs up to the first one
        that stopped early are kept (so the result is still the first cameras)."""
        n = min(len(centres_m), CAMERAS_PER_SCAN)
        if max_pairs < ALL_PAIRS and self._pairs_per_camera:  # runs sized to fill ~90 % of the budget
            n = min(n, max(threads, int(0.9 * max_pairs / self._pairs_per_camera)))
        runs = max(1, min(threads, n // MIN_CAMERAS_PER_THREAD))
        edges = np.linspace(0, n, runs + 1).astype(int)
        args = [(camera, centres_m[a:b], rotations[a:b], max(1, max_pairs // runs)) for a, b in zip(edges, edges[1:])]
        if runs == 1:
            parts = [self._scan_run(*args[0])]
        else:
            with ThreadPoolExecutor(runs) as pool:
                parts = list(pool.map(lambda a: self._scan_run(*a), args))
        kept = next((k + 1 for k, (part, a) in enumerate(zip(parts, args)) if len(part.centres) < len(a[1])),
                    len(parts))
        scan = Scan.concat(parts[:kept])
        self._pairs_per_camera = max(scan.total / max(1, len(scan.centres)), 1e-6)
        return scan

    def _scan_run(self, camera: Camera, centres_m: np.ndarray, rotations: np.ndarray, max_pairs: int) -> Scan:
        """``scan`` of one run of cameras on the calling thread (the kernel releases the GIL)."""
        cam, planes = _camera_arrays(camera)
        centres = np.ascontiguousarray(centres_m, float)
        rotations = np.ascontiguousarray(rotations, float)
        # blocks seen: at most one per pair; a scan that fills them ends early (the caller goes on).
        # Pages of np.empty that the kernel never writes are never mapped.
        capacity = len(self.blocks) + min(max_pairs, len(centres) * len(self.blocks), ENTRIES)
        entry_block, entry_mask = np.empty(capacity, np.int32), np.empty(capacity, np.uint16)
        entry_end, pair_end = np.zeros(len(centres) + 1, np.int64), np.zeros(len(centres) + 1, np.int64)
        done, tested = _scan(cam, planes, centres, rotations, self.xyz, self.nrm,
                             self._tree(camera.max_incidence_rad), self.level_first, self.level_count,
                             max_pairs, entry_block, entry_mask, entry_end[1:], pair_end[1:])
        return Scan(centres=centres[:done], entry_block=entry_block, entry_mask=entry_mask,
                    entry_offsets=entry_end[:done + 1], offsets=pair_end[:done + 1], tested=int(tested))

    def _tree(self, max_incidence_rad: float) -> np.ndarray:
        """Every level's bounds as ``_group_mask`` reads them, one column per node (cached)."""
        if self._tree_key != max_incidence_rad:
            rows = np.concatenate([_with_incidence(level, max_incidence_rad) for level in self.levels])
            self._tree_t, self._tree_key = np.ascontiguousarray(rows.T), max_incidence_rad
        return self._tree_t

    def emit(self, scan: Scan, first: int, last: int, rays: "RayBuffer", pj: np.ndarray,
             lift_m: float = 0.0, shift_m: np.ndarray | None = None) -> int:
        """Write the pairs of cameras first..last-1 (their points into ``pj``, their occlusion
        rays into ``rays`` from row 0); returns how many. Rays start ``lift_m`` off the surface
        along its normal and end that far short of the camera, in a frame shifted by ``shift_m``."""
        n = int(scan.offsets[last] - scan.offsets[first])
        shift = np.zeros(3) if shift_m is None else np.asarray(shift_m, float)
        _emit(scan.centres, self.lifted(lift_m, shift), self.order, scan.entry_block, scan.entry_mask,
              scan.entry_offsets, scan.offsets, first, last, shift, float(lift_m), pj, rays.origins,
              rays.directions, rays.lengths)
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
        offsets, points, rays, first = [np.zeros(1, np.int64)], [np.zeros(0, np.int32)], [], 0
        while first < len(centres_m):
            scan = self.scan(camera, centres_m[first:], rotations[first:])
            pj, buffer = np.empty(scan.total, np.int32), RayBuffer(scan.total)
            self.emit(scan, 0, len(scan.centres), buffer, pj, lift_m, shift_m)
            offsets.append(scan.offsets[1:] + offsets[-1][-1])
            points.append(pj)
            rays.append(buffer.head(scan.total))
            first += len(scan.centres)
        rays = [np.concatenate([r[k] for r in rays]) if rays else RayBuffer(0).head(0)[k] for k in range(3)]
        return np.concatenate(offsets), np.concatenate(points), tuple(rays)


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
    phi = np.minimum(blocks[:, HALF_ANGLE] + max_incidence_rad, math.pi)
    slack = math.cos(max_incidence_rad) - 2.0 * np.sin(blocks[:, HALF_ANGLE] / 2.0)
    return np.ascontiguousarray(np.column_stack([blocks[:, :HALF_ANGLE], np.cos(phi), np.sin(phi), phi,
                                                 blocks[:, LOWEST], slack]))


def _camera_arrays(camera: Camera) -> tuple[np.ndarray, np.ndarray]:
    cam = np.empty(COS_INCIDENCE + 1)
    cam[[FX, FY, CX, CY]] = camera.fx_px, camera.fy_px, camera.cx_px, camera.cy_px
    cam[[WIDTH, HEIGHT]] = camera.width_px, camera.height_px
    cam[[DEPTH_MIN, DEPTH_MAX]] = camera.depth_min_m, camera.depth_max_m
    cam[COS_INCIDENCE] = math.cos(camera.max_incidence_rad)
    # inward unit normals of the four side planes through the optical centre (camera axes)
    raw = np.array([[1.0, 0.0, camera.cx_px / camera.fx_px],
                    [-1.0, 0.0, (camera.width_px - camera.cx_px) / camera.fx_px],
                    [0.0, 1.0, camera.cy_px / camera.fy_px],
                    [0.0, -1.0, (camera.height_px - camera.cy_px) / camera.fy_px]])
    return cam, raw / np.linalg.norm(raw, axis=1, keepdims=True)
