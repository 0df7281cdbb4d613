"""The airspace of one scene: where the multirotor may be, and its leg planner."""

from __future__ import annotations

import numpy as np
import shapely

from vcpp.errors import MissionError, StageError
from vcpp.geo import LocalFrame
from vcpp.model.scene import Scene

from vcpp_multirotor.collision import SceneCollider
from vcpp_multirotor.options import MultirotorOptions
from vcpp_multirotor.planner import MARGIN, LegPlanner, default_step_m
from vcpp_multirotor.timing import Kinematics, Speeds


class Airspace:
    """Altitude band over the ground, geofence and clearance to every target and obstacle."""

    def __init__(self, scene: Scene, o: MultirotorOptions):
        self.scene = scene
        self.options = o
        self.ground_z_m = scene.ground_z_m if scene.ground_z_m is not None else float(scene.bounds[0][2])
        self.fence_m = fence_polygon_m(scene, o)
        self.fence = shapely.Polygon(self.fence_m) if self.fence_m is not None else None
        if self.fence is not None and not self.fence.is_valid:
            raise MissionError("platform.geofence_m", "the geofence polygon intersects itself")
        self.collider = SceneCollider(scene.solids, (o.clearance_m + o.position_error_m) * MARGIN + 0.005,
                                      parts=scene.targets + scene.obstacles)
        self.speeds = Speeds(cruise_m_s=o.cruise_speed_m_s, climb_m_s=o.climb_speed_m_s,
                             descent_m_s=o.descent_speed_m_s, yaw_rate_deg_s=o.yaw_rate_deg_s)
        self.kinematics = kinematics(o, self.speeds)
        self.home_m = home_position_m(scene, o, self.ground_z_m)
        self._planner: LegPlanner | None = None

    @property
    def takeoff_m(self) -> np.ndarray:
        o = self.options
        up = o.takeoff_altitude_m if o.takeoff_altitude_m is not None else max(o.min_altitude_m, 2 * o.clearance_m, 5.0)
        return np.array([self.home_m[0], self.home_m[1], self.ground_z_m + min(up, o.max_altitude_m)])

    def check_home(self) -> None:
        """Home and the vertical climb to the take-off point must keep the clearance too."""
        home, up = self.home_m, self.takeoff_m
        where = f"home (e={home[0]:.1f}, n={home[1]:.1f} m)"
        if self.fence is not None and not shapely.contains_xy(self.fence, home[0], home[1]):
            raise StageError(f"{where} is outside the geofence; set home_m or home_latlon_deg")
        if bool(self.collider.inside(up[None])[0]) or not self.collider.segment_clear(home, up):
            raise StageError(f"{where}: the climb to {up[2] - self.ground_z_m:.1f} m comes closer than "
                             f"clearance_m = {self.options.clearance_m:g} m to a surface; set home_m or home_latlon_deg")

    def admissible(self, positions_m: np.ndarray) -> np.ndarray:
        p = np.asarray(positions_m, float).reshape(-1, 3)
        o = self.options
        height = p[:, 2] - (self.scene.ground_z_m if self.scene.ground_z_m is not None else -np.inf)
        ok = (height >= o.min_altitude_m) & (height <= o.max_altitude_m)
        if self.fence is not None and ok.any():
            ok &= shapely.contains_xy(self.fence, p[:, 0], p[:, 1])
        if ok.any():
            idx = np.flatnonzero(ok)
            ok[idx] = self.collider.points_clear(p[idx])
        if ok.any():
            idx = np.flatnonzero(ok)
            ok[idx] = ~self.collider.inside(p[idx])
        return ok

    def planner(self, extra_points_m: np.ndarray) -> LegPlanner:
        """The leg planner, its lattice spanning the scene and ``extra_points_m`` (home, candidates)."""
        if self._planner is None:
            pts = np.vstack([self.scene.bounds, np.asarray(extra_points_m, float).reshape(-1, 3), self.takeoff_m[None]])
            bounds = np.array([pts.min(axis=0), pts.max(axis=0)])
            o = self.options
            step = o.roadmap_step_m or default_step_m(o.clearance_m, bounds)
            self._planner = LegPlanner(self.collider, self.speeds, ground_z_m=self.ground_z_m,
                                       min_altitude_m=o.min_altitude_m, max_altitude_m=o.max_altitude_m,
                                       bounds_m=bounds, step_m=step, fence=self.fence, kinematics=self.kinematics)
        return self._planner


def kinematics(o: MultirotorOptions, speeds: Speeds) -> Kinematics:
    return Kinematics(speeds=speeds, accel_m_s2=o.accel_m_s2, accel_z_m_s2=o.accel_z_m_s2, jerk_m_s3=o.jerk_m_s3,
                      yaw_accel_deg_s2=o.yaw_accel_deg_s2, land_speed_m_s=o.land_speed_m_s,
                      land_alt_low_m=o.land_alt_low_m, rtl_loiter_s=o.rtl_loiter_s, wind_m_s=o.wind_m_s)


def fence_polygon_m(scene: Scene, o: MultirotorOptions) -> np.ndarray | None:
    if o.geofence_m is not None:
        return np.asarray(o.geofence_m, float)
    if o.geofence_latlon_deg is not None:
        frame = _frame(scene, "geofence_latlon_deg")
        lat, lon = np.asarray(o.geofence_latlon_deg, float).T
        return frame.to_local(lat, lon)[:, :2]
    return None


def home_position_m(scene: Scene, o: MultirotorOptions, ground_z_m: float) -> np.ndarray:
    if o.home_m is not None:
        return np.asarray(o.home_m, float)
    if o.home_latlon_deg is not None:
        e, n, _ = _frame(scene, "home_latlon_deg").to_local(*o.home_latlon_deg)[0]
        return np.array([e, n, ground_z_m])
    lo, _ = scene.bounds
    return np.array([lo[0] - 10.0 - o.clearance_m, lo[1] - 10.0 - o.clearance_m, ground_z_m])


def _frame(scene: Scene, key: str) -> LocalFrame:
    if scene.origin is None:
        raise MissionError(f"platform.{key}", "needs a geodetic origin: add an [origin] table or use a geo-referenced target")
    return LocalFrame(scene.origin)
