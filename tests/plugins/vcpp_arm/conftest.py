"""A small fixed cell shared by the arm tests: a 0.24 x 0.47 x 0.30 m box on a 0.7 m table."""
import numpy as np
import pytest
import trimesh

from vcpp_arm.collision import Cell, CollisionChecker
from vcpp_arm.robot import homogeneous, load_arm, rpy_matrix
from vcpp_arm.timing import Limits


def make_cell() -> Cell:
    part = trimesh.creation.box(extents=(0.24, 0.47, 0.30))
    part.apply_translation([0.9, 0.0, 0.7 + 0.15])
    return Cell(part=part, table_center_xy_m=(0.9, 0.0), table_radius_m=0.3, table_height_m=0.7)


@pytest.fixture(scope="session")
def cell_arm():
    return load_arm(tool=homogeneous(rpy_matrix(np.deg2rad([0.0, -30.0, 0.0])), [0.0, 0.0, 0.26]))


@pytest.fixture(scope="session")
def checker(cell_arm):
    return CollisionChecker(cell_arm, make_cell(), margin_m=0.02)


@pytest.fixture(scope="session")
def limits(cell_arm):
    return Limits(velocity=cell_arm.velocity_rad_s, acceleration=cell_arm.acceleration_rad_s2,
                  jerk=cell_arm.jerk_rad_s3)


@pytest.fixture(scope="session")
def blocked_pair(checker):
    """Two free configurations whose straight joint-space segment collides (seeded search
    among configurations that hold the sensor within 0.8 m of the part)."""
    arm = checker.arm
    rng = np.random.default_rng(11)
    centre = np.array([0.9, 0.0, 0.85])
    free = []
    while len(free) < 40:
        q = rng.uniform(arm.lower_rad, arm.upper_rad)
        q[3:] = rng.uniform(-np.pi, np.pi, 3)
        if np.linalg.norm(arm.sensor_pose(q)[:3, 3] - centre) < 0.8 and checker.free(q):
            free.append(q)
    for qa, qb in zip(free[:-1], free[1:]):
        if not checker.segment_free(qa, qb, 0.01):
            return qa, qb
    raise AssertionError("no blocked pair among the sampled configurations")


def _hermite(t, p, v, a, ticks):
    """Independent re-implementation of joint_trajectory_controller's segment splines: cubic from
    (p, v) at both ends, quintic from (p, v, a); returns p, v, a at ``ticks`` (k, n)."""
    i = np.clip(np.searchsorted(t, ticks, side="right") - 1, 0, len(t) - 2)
    h = (t[i + 1] - t[i])[:, None]
    s = (ticks - t[i])[:, None]
    p0, p1, v0, v1 = p[i], p[i + 1], v[i], v[i + 1]
    if a is None:   # p(s) = c0 + c1 s + c2 s^2 + c3 s^3
        c0, c1 = p0, v0
        c2 = (3 * (p1 - p0) - (2 * v0 + v1) * h) / h**2
        c3 = (-2 * (p1 - p0) + (v0 + v1) * h) / h**3
        cs = [c0, c1, c2, c3]
    else:
        a0, a1 = a[i], a[i + 1]
        c0, c1, c2 = p0, v0, a0 / 2
        d = p1 - p0 - v0 * h - a0 * h**2 / 2
        e = v1 - v0 - a0 * h
        f = a1 - a0
        c3 = (10 * d - 4 * e * h + f * h**2 / 2) / h**3
        c4 = (-15 * d + 7 * e * h - f * h**2) / h**4
        c5 = (6 * d - 3 * e * h + f * h**2 / 2) / h**5
        cs = [c0, c1, c2, c3, c4, c5]
    pos = sum(c * s**k for k, c in enumerate(cs))
    vel = sum(k * c * s**(k - 1) for k, c in enumerate(cs) if k >= 1)
    acc = sum(k * (k - 1) * c * s**(k - 2) for k, c in enumerate(cs) if k >= 2)
    return pos, vel, acc


def read_exports(folder):
    """{"json"|"csv"|"yaml": (t, q, v, a)} of a plan folder's exported trajectories."""
    import json

    import yaml

    doc = json.loads((folder / "joint_trajectory.json").read_text())
    out = {"json": tuple(np.array(doc[k], float) for k in ("time_s", "positions", "velocities", "accelerations"))}
    rows = np.loadtxt(folder / "joint_trajectory.csv", delimiter=",", skiprows=1)
    n = (rows.shape[1] - 1) // 3
    out["csv"] = (rows[:, 0], rows[:, 1:1 + n], rows[:, 1 + n:1 + 2 * n], rows[:, 1 + 2 * n:])
    ros = yaml.safe_load((folder / "joint_trajectory.yaml").read_text())
    t = np.array([p["time_from_start"]["sec"] + 1e-9 * p["time_from_start"]["nanosec"] for p in ros["points"]])
    out["yaml"] = (t, *(np.array([p[k] for p in ros["points"]], float)
                        for k in ("positions", "velocities", "accelerations")))
    return out


def assert_interpolation_holds(folder, rate_hz: float = 1000.0, rel_tol: float = 1e-6) -> dict:
    """Every exported file, interpolated at ``rate_hz`` by cubic and by quintic splines, stays
    within the position, velocity and acceleration limits of its arm_cell.json."""
    import json

    cell = json.loads((folder / "arm_cell.json").read_text())
    lo, hi = np.array(cell["lower_rad"]), np.array(cell["upper_rad"])
    vmax, amax = np.array(cell["velocity_rad_s"]), np.array(cell["acceleration_rad_s2"])
    worst = {}
    for name, (t, q, v, a) in read_exports(folder).items():
        ticks = np.arange(0.0, t[-1], 1.0 / rate_hz)
        for method, acc in (("cubic", None), ("quintic", a)):
            p, vel, ac = _hermite(t, q, v, acc, ticks)
            assert np.all(p >= lo - 1e-9) and np.all(p <= hi + 1e-9), (name, method, "position")
            rv, ra = (np.abs(vel) / vmax).max(), (np.abs(ac) / amax).max()
            assert rv <= 1 + rel_tol, (name, method, "velocity", rv)
            assert ra <= 1 + rel_tol, (name, method, "acceleration", ra)
            worst[(name, method)] = (float(rv), float(ra))
    return worst
