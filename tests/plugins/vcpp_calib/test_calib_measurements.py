"""Measurement CSV: round trip, units, 4x4 form, and one clear line for each kind of bad input."""
import numpy as np
import pytest

from vcpp.errors import InputFileError
from vcpp_calib.calibrate import check_enough
from vcpp_calib.measurements import read_csv, write_csv

HEADER = "q1_rad,q2_rad,q3_rad,q4_rad,q5_rad,q6_rad,payload_kg,x_m,y_m,z_m,qw,qx,qy,qz"


@pytest.fixture(scope="module")
def meas(payload_sim):
    return payload_sim.dataset(12, np.random.default_rng(0))


def test_round_trip_is_exact_to_the_printed_digits(tmp_path, meas):
    back = read_csv(write_csv(tmp_path / "m.csv", meas))
    assert np.array_equal(back.q_rad, meas.q_rad) and np.array_equal(back.payload_kg, meas.payload_kg)
    assert np.abs(back.poses - meas.poses).max() < 1e-15 * 10
    assert set(np.unique(meas.payload_kg)) <= {1.0, 2.5, 3.5, 5.0, 7.5}


def test_degrees_millimetres_and_matrix_forms(tmp_path, meas):
    deg = tmp_path / "deg.csv"
    lines = ["# tracker export", HEADER.replace("_rad", "_deg").replace("_m,", "_mm,")]
    for q, m, t in zip(meas.q_rad, meas.payload_kg, read_csv(write_csv(tmp_path / "r.csv", meas)).poses):
        w, x, y, z = _quat(t[:3, :3])
        lines.append(_row([*np.degrees(q), m, *(1e3 * t[:3, 3]), w, x, y, z]))
    deg.write_text("\n".join(lines) + "\n")
    a = read_csv(deg)
    assert np.allclose(a.q_rad, meas.q_rad, atol=1e-12) and np.allclose(a.poses, meas.poses, atol=1e-12)
    mat = tmp_path / "mat.csv"
    cols = [f"q{i}_rad" for i in range(1, 7)] + ["payload_kg"] + [f"t{r}{c}" for r in range(4) for c in range(4)]
    rows = [_row([*q, m, *t.ravel()]) for q, m, t in zip(meas.q_rad, meas.payload_kg, meas.poses)]
    mat.write_text(",".join(cols) + "\n" + "\n".join(rows) + "\n")
    b = read_csv(mat)
    assert np.allclose(b.poses, meas.poses, atol=1e-14)


@pytest.mark.parametrize("edit, message", [
    (lambda r: r.replace(r.split(",")[2], "nan", 1), "line 3: column 'q3_rad' is not a finite number"),
    (lambda r: r.replace(r.split(",")[0], "abc", 1), "line 3: column 'q1_rad' is not a number"),
    (lambda r: ",".join(r.split(",")[:-1] + ["0.9"]), "line 3: quaternion .* has norm"),
    (lambda r: ",".join(r.split(",")[:-2]), "line 3: 12 values, header has 14"),
])
def test_bad_rows_name_line_and_column(tmp_path, meas, edit, message):
    path = write_csv(tmp_path / "m.csv", meas)
    lines = path.read_text().splitlines()
    assert lines[0].startswith("#") and lines[1] == HEADER  # so file line 3 is the first measurement
    lines[2] = edit(lines[2])
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(InputFileError, match=message):
        read_csv(path)


def test_non_orthonormal_rotation_is_refused(tmp_path, meas):
    cols = [f"q{i}_rad" for i in range(1, 7)] + ["payload_kg"] + [f"t{r}{c}" for r in range(4) for c in range(4)]
    t = meas.poses[0].copy()
    t[:3, :3] *= 1.01  # scaled: not a rotation
    path = tmp_path / "mat.csv"
    path.write_text(",".join(cols) + "\n" + _row([*meas.q_rad[0], 1.0, *t.ravel()]) + "\n")
    with pytest.raises(InputFileError, match=r"line 2: rotation t00..t22 is not orthonormal"):
        read_csv(path)


@pytest.mark.parametrize("header, message", [
    ("q1_rad,q2_rad,x_m,y_m,z_m,qw,qx,qy,qz", "missing column 'payload_kg'"),
    ("q1_rad,q2_deg,payload_kg,x_m,y_m,z_m,qw,qx,qy,qz", "mix _rad and _deg"),
    ("q1_rad,q3_rad,payload_kg,x_m,y_m,z_m,qw,qx,qy,qz", "without gaps"),
    ("q1_rad,payload_kg,x_m,y_m,z_m", "need quaternion column .qw."),
    ("q1_rad,payload_kg,t00,t01", "missing pose columns"),
    ("payload_kg,x_m,y_m,z_m,qw,qx,qy,qz", "no joint columns"),
])
def test_bad_headers(tmp_path, header, message):
    path = tmp_path / "h.csv"
    path.write_text(header + "\n")
    with pytest.raises(InputFileError, match=message):
        read_csv(path)


def test_too_few_measurements_and_wrong_joint_count(irb4400, meas):
    nominal = irb4400[1]
    with pytest.raises(InputFileError, match=r"6 measurements are too few for the 42 parameters "
                                             r"of method 'poe' \(need at least 7\)"):
        check_enough(meas.subset(np.arange(6)), nominal, "poe", "m.csv")
    check_enough(meas.subset(np.arange(7)), nominal, "poe", "m.csv")
    check_enough(meas.subset(np.arange(2)), nominal, "base-tool", "m.csv")
    with pytest.raises(InputFileError, match="too few for the 12 parameters"):
        check_enough(meas.subset(np.arange(1)), nominal, "base-tool", "m.csv")
    from vcpp_calib.measurements import Measurements
    five = Measurements(q_rad=meas.q_rad[:, :5], payload_kg=meas.payload_kg, poses=meas.poses)
    with pytest.raises(InputFileError, match="5 joint columns, but the arm has 6 joints"):
        check_enough(five, nominal, "poe", "m.csv")


def _row(values) -> str:
    return ",".join(repr(float(v)) for v in values)


def _quat(r):
    from scipy.spatial.transform import Rotation
    x, y, z, w = Rotation.from_matrix(r).as_quat()
    return w, x, y, z


def test_simulated_tracker_noise_is_the_stated_one_far_from_the_base(irb4400):
    """Rotation noise turns the measured frame about the tool point: the position error is the
    30 um per axis alone (mean norm sqrt(8/pi) 30 um = 0.048 mm), however far the tool is; the
    rotation error is the stated 20 urad per axis (mean angle ~ 1.6 sigma)."""
    import numpy as np

    from vcpp_calib.simulate import Simulator

    rng = np.random.default_rng(4)
    sim = Simulator(*irb4400, rng)
    meas = sim.dataset(1500, rng)
    truth = np.stack([sim.true_pose(q, m) for q, m in zip(meas.q_rad, meas.payload_kg)])
    err_m = np.linalg.norm(meas.poses[:, :3, 3] - truth[:, :3, 3], axis=1)
    assert np.linalg.norm(truth[:, :3, 3], axis=1).mean() > 1.0  # the tool is ~1-2 m from the base
    assert abs(err_m.mean() - np.sqrt(8 / np.pi) * 30e-6) < 2e-6
    rel = np.einsum("kji,kjl->kil", truth[:, :3, :3], meas.poses[:, :3, :3])
    angle = np.arccos(np.clip((np.trace(rel, axis1=1, axis2=2) - 1) / 2, -1, 1))
    assert abs(angle.mean() - 1.596 * 20e-6) < 2e-6
