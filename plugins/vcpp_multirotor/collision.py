"""Exact clearance tests against the scene with FCL: spheres at points, capsules along segments.

python-fcl here, coal for the arm (``vcpp_arm.collision``): two collision libraries, kept because
the arm cannot leave coal (pinocchio's collision model is built on it: ``pin`` requires ``coal``)
and the UAV install should not need it: coal with what it requires installs 287.6 MB against
python-fcl's 28.3 MB (``tools/dependency_size.py``, ``tools/results/collision_install_size.txt``),
and the base install is the UAV toolchain, the arm stack an extra.
"""

from __future__ import annotations

import fcl
import numpy as np
import trimesh

Z = np.array([0.0, 0.0, 1.0])


class SceneCollider:
    """Is a point / a straight segment at least ``radius_m`` from every triangle of ``mesh``?

    A sphere (point) or capsule (segment) of that radius is tested against the mesh's BVH; FCL's
    capsule-triangle test is exact, so a segment passes only if its true distance is >= radius.
    Points inside a closed solid are reported by ``inside`` (FCL only sees the surface)."""

    def __init__(self, mesh: trimesh.Trimesh, radius_m: float, parts: tuple[trimesh.Trimesh, ...] | None = None):
        self.mesh = mesh
        self.parts = tuple(parts) if parts is not None else (mesh,)
        self._closed = [p for p in self.parts if len(p.faces) and p.is_watertight]
        self._closed_bounds = np.array([p.bounds for p in self._closed], float).reshape(-1, 2, 3)
        self.radius_m = float(radius_m)
        self._empty = len(mesh.faces) == 0
        if not self._empty:
            bvh = fcl.BVHModel()
            bvh.beginModel(len(mesh.vertices), len(mesh.faces))
            bvh.addSubModel(np.asarray(mesh.vertices, float), np.asarray(mesh.faces, np.int32))
            bvh.endModel()
            self._scene = fcl.CollisionObject(bvh, fcl.Transform())
        self._request = fcl.CollisionRequest()
        self.checks = 0
        self.segment_checks = 0  # capsule tests, the expensive kind

    def point_clear(self, p: np.ndarray, radius_m: float | None = None) -> bool:
        """No surface closer than ``radius_m`` (default: the collider's radius)."""
        radius = self.radius_m if radius_m is None else float(radius_m)
        if self._empty or radius <= 0:
            return True
        self.checks += 1
        obj = fcl.CollisionObject(fcl.Sphere(radius), fcl.Transform(np.asarray(p, float)))
        return fcl.collide(obj, self._scene, self._request, fcl.CollisionResult()) == 0

    def segment_clear(self, a: np.ndarray, b: np.ndarray, radius_m: float | None = None) -> bool:
        radius = self.radius_m if radius_m is None else float(radius_m)
        a, b = np.asarray(a, float), np.asarray(b, float)
        length = float(np.linalg.norm(b - a))
        if length < 1e-9:
            return self.point_clear(a, radius)
        if self._empty or radius <= 0:
            return True
        self.checks += 1
        self.segment_checks += 1
        rot = _rotation_z_to((b - a) / length)
        tf = fcl.Transform(rot, (a + b) / 2.0)
        obj = fcl.CollisionObject(fcl.Capsule(radius, length), tf)
        return fcl.collide(obj, self._scene, self._request, fcl.CollisionResult()) == 0

    def points_clear(self, points: np.ndarray) -> np.ndarray:
        points = np.asarray(points, float).reshape(-1, 3)
        return np.array([self.point_clear(p) for p in points], bool)

    def inside(self, points: np.ndarray) -> np.ndarray:
        """(k,) bool: inside a closed (watertight) part; open parts have no inside. The box test
        runs for all parts at once: a loop over parts cost 1.2 ms a point at 60 parts (a district's
        detours made it 75 % of the route's time) and grows with the number of buildings."""
        points = np.asarray(points, float).reshape(-1, 3)
        if len(points) > 4096:  # bounds the (points x parts) box table
            return np.concatenate([self.inside(points[i:i + 4096]) for i in range(0, len(points), 4096)])
        out = np.zeros(len(points), bool)
        lo, hi = self._closed_bounds[:, 0], self._closed_bounds[:, 1]
        in_box = np.all((points[:, None, :] >= lo[None]) & (points[:, None, :] <= hi[None]), axis=2)  # (k, parts)
        for j in np.flatnonzero(in_box.any(axis=0)):  # only points within a part's box can be inside it
            box = in_box[:, j] & ~out
            if box.any():
                out[box] = np.asarray(self._closed[j].contains(points[box]), bool)
        return out


def _rotation_z_to(d: np.ndarray) -> np.ndarray:
    """Rotation taking +z to the unit vector ``d`` (Rodrigues, written out: called per segment)."""
    x, y, z = float(d[0]), float(d[1]), float(d[2])
    if z < -1.0 + 1e-12:
        return np.diag([1.0, -1.0, -1.0])
    k = 1.0 / (1.0 + z)  # axis v = z_hat x d = (-y, x, 0)
    return np.array([[1.0 - x * x * k, -x * y * k, x],
                     [-x * y * k, 1.0 - y * y * k, y],
                     [-x, -y, z]])
