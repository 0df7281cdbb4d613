"""Collision model of the cell with coal through pinocchio: robot vs part, table, ground and itself.

coal, not the multirotor's python-fcl: pinocchio's geometry model and collision pairs are coal's
(why the two are kept: ``vcpp_multirotor.collision``)."""
from __future__ import annotations

from dataclasses import dataclass, field

import coal
import numpy as np
import pinocchio as pin
import trimesh

from .robot import TURNTABLE, Arm, homogeneous, se3

SCANNER = "sensor_body"


@dataclass(frozen=True, kw_only=True, eq=False)
class Cell:
    """The fixed world around the robot, all in the robot base frame.
    part          : mesh of the inspected part at turntable angle 0 (its convex hull collides)
    table_*       : the table (or turntable) cylinder under the part; radius 0 = no table
    obstacles     : more meshes (convex hulls) that do not move
    ground_z_m    : floor height (None: no floor)
    sensor_box_m  : the scanner's collision box, mounted as the sensor frame is (the tool's tilt
                    and offset on the flange); ``sensor_box_center_m`` is its centre in the sensor
                    frame (None: the box lies behind the optical origin, its front face there)
    """
    part: trimesh.Trimesh | None
    table_center_xy_m: tuple[float, float] = (0.0, 0.0)
    table_radius_m: float = 0.0
    table_height_m: float = 0.0
    obstacles: tuple[trimesh.Trimesh, ...] = ()
    ground_z_m: float | None = 0.0
    sensor_box_m: tuple[float, float, float] = (0.16, 0.10, 0.26)
    sensor_box_center_m: tuple[float, float, float] | None = None
    extra: dict = field(default_factory=dict)


class CollisionChecker:
    """``free(q)`` for full configurations (arm joints, then turntable); margins in metres."""

    def __init__(self, arm: Arm, cell: Cell, *, margin_m: float = 0.02, self_margin_m: float = 0.005):
        self.arm = arm
        self.cell = cell
        self.margin_m = margin_m
        self.geom = arm.collision_model.copy()
        self._add_sensor()
        robot = list(range(self.geom.ngeoms))
        env = self._add_environment()
        self._add_pairs(robot, env, self_margin_m)
        self.data = arm.model.createData()
        self.gdata = pin.GeometryData(self.geom)
        for k, margin in enumerate(self._margins):
            self.gdata.collisionRequests[k].security_margin = margin
        self.queries = 0

    # -- queries ----------------------------------------------------------------------------
    def free(self, q: np.ndarray) -> bool:
        self.queries += 1
        q = self.arm.full(q)
        return not pin.computeCollisions(self.arm.model, self.data, self.geom, self.gdata, q, True)

    def colliding_pairs(self, q: np.ndarray) -> list[tuple[str, str]]:
        """Names of every pair in collision at ``q`` (for messages)."""
        pin.computeCollisions(self.arm.model, self.data, self.geom, self.gdata, self.arm.full(q), False)
        names = [o.name for o in self.geom.geometryObjects]
        out = []
        for k, pair in enumerate(self.geom.collisionPairs):
            if self.gdata.collisionResults[k].isCollision():
                out.append((names[pair.first], names[pair.second]))
        return out

    def segment_free(self, qa: np.ndarray, qb: np.ndarray, step_rad: float = 0.02) -> bool:
        """Straight joint-space segment checked at joint steps of at most ``step_rad``,
        coarse-to-fine (midpoints first) so collisions are found early."""
        qa, qb = np.asarray(qa, float), np.asarray(qb, float)
        n = max(1, int(np.ceil(np.max(np.abs(qb - qa)) / step_rad)))
        for i in _van_der_corput_order(n):
            if not self.free(qa + (qb - qa) * (i / n)):
                return False
        return True

    # -- construction -----------------------------------------------------------------------
    def _add_sensor(self) -> None:
        arm = self.arm
        frame = arm.model.frames[arm.flange_id]
        sx, sy, sz = self.cell.sensor_box_m
        local = frame.placement.homogeneous @ self.sensor_box_in_flange()
        obj = pin.GeometryObject(SCANNER, frame.parentJoint, se3(local), coal.Box(sx, sy, sz))
        self.geom.addGeometryObject(obj)

    def sensor_box_in_flange(self) -> np.ndarray:
        """(4, 4) pose of the scanner box centre in the flange frame (tilted with the tool)."""
        centre = self.cell.sensor_box_center_m
        if centre is None:
            centre = (0.0, 0.0, -self.cell.sensor_box_m[2] / 2)
        return self.arm.tool @ homogeneous(np.eye(3), np.asarray(centre, float))

    def clearance(self, q: np.ndarray) -> tuple[float, tuple[str, str]]:
        """Smallest distance (m) over the checked pairs at ``q`` (margins not subtracted; <= 0
        in contact) and the pair's names."""
        pin.computeDistances(self.arm.model, self.data, self.geom, self.gdata, self.arm.full(q))
        dist = [r.min_distance for r in self.gdata.distanceResults]
        k = int(np.argmin(dist))
        pair = self.geom.collisionPairs[k]
        names = self.geom.geometryObjects
        return float(dist[k]), (names[pair.first].name, names[pair.second].name)

    def _add_environment(self) -> list[int]:
        cell, ids = self.cell, []
        table_top = cell.table_height_m
        if cell.table_radius_m > 0 and cell.table_height_m > 0:
            centre = [*cell.table_center_xy_m, table_top / 2]
            ids.append(self._add("table", 0, homogeneous(np.eye(3), centre),
                                 coal.Cylinder(cell.table_radius_m, cell.table_height_m)))
        if cell.part is not None:
            joint, placement = 0, np.eye(4)
            if self.arm.turntable is not None:
                joint = self.arm.model.getJointId(TURNTABLE)
                placement = np.linalg.inv(self.arm.model.jointPlacements[joint].homogeneous)
            ids.append(self._add("part", joint, placement, _convex(cell.part)))
        for k, mesh in enumerate(cell.obstacles):
            ids.append(self._add(f"obstacle_{k}", 0, np.eye(4), _convex(mesh)))
        if cell.ground_z_m is not None:
            ids.append(self._add("ground", 0, homogeneous(np.eye(3), [0, 0, cell.ground_z_m - 0.5]),
                                 coal.Box(20.0, 20.0, 1.0)))
        return ids

    def _add(self, name: str, joint: int, placement: np.ndarray, shape) -> int:
        return self.geom.addGeometryObject(pin.GeometryObject(name, joint, se3(placement), shape))

    def _add_pairs(self, robot: list[int], env: list[int], self_margin_m: float) -> None:
        objs = self.geom.geometryObjects
        depth = {i: objs[i].parentJoint for i in robot}
        pairs, margins = [], []
        zero = self.arm.full(np.zeros(self.arm.n_arm))
        for a in robot:
            for b in robot:
                if a < b and abs(depth[a] - depth[b]) >= 2:
                    pairs.append((a, b, self_margin_m))
            for e in env:
                # the base never moves; link 1 turns in place above the floor
                if depth[a] >= 2 or (depth[a] == 1 and objs[e].name != "ground"):
                    pairs.append((a, e, self.margin_m))
        pairs = [p for p in pairs if not (p[0] in robot and p[1] in robot and
                                           self._touching(p[0], p[1], zero, p[2]))]
        for a, b, m in pairs:
            self.geom.addCollisionPair(pin.CollisionPair(a, b))
            margins.append(m)
        self._margins = margins

    def _touching(self, a: int, b: int, q: np.ndarray, margin: float) -> bool:
        """Self pairs already in contact at the zero pose are structural (like an SRDF's 'Adjacent')."""
        data = self.arm.model.createData()
        pin.forwardKinematics(self.arm.model, data, q)
        gd = pin.GeometryData(self.geom)
        pin.updateGeometryPlacements(self.arm.model, data, self.geom, gd)
        objs = self.geom.geometryObjects
        req = coal.CollisionRequest()
        req.security_margin = margin
        res = coal.CollisionResult()
        return coal.collide(objs[a].geometry, coal.Transform3s(gd.oMg[a].homogeneous[:3, :3], gd.oMg[a].translation),
                            objs[b].geometry, coal.Transform3s(gd.oMg[b].homogeneous[:3, :3], gd.oMg[b].translation),
                            req, res) > 0


def _convex(mesh: trimesh.Trimesh):
    hull = mesh.convex_hull
    verts = np.asarray(hull.vertices, float)
    faces = np.asarray(hull.faces, int)
    tris = coal.StdVec_Triangle()
    for f in faces:
        tris.append(coal.Triangle(int(f[0]), int(f[1]), int(f[2])))
    points = coal.StdVec_Vec3s()
    for v in verts:
        points.append(v)
    return coal.Convex(points, tris)


def _van_der_corput_order(n: int) -> list[int]:
    """Indices 0..n: endpoints first, then midpoints of ever finer halvings (breadth first)."""
    order, queue = [0, n], [(0, n)]
    while queue:
        nxt = []
        for lo, hi in queue:
            if hi - lo > 1:
                mid = (lo + hi) // 2
                order.append(mid)
                nxt += [(lo, mid), (mid, hi)]
        queue = nxt
    return order
