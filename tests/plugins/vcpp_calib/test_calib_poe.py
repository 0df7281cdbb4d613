"""POE identification recovers a perturbed arm exactly from noise-free data; base-tool cannot."""
import numpy as np
import pytest

from vcpp_algorithms.kinematics import CalibratedKinematics
from vcpp_calib.calibrate import position_errors_mm
from vcpp_calib.poe import identify, pose_errors
from vcpp_calib.simulate import Simulator

from .conftest import EXACT


@pytest.fixture(scope="module")
def exact_data(exact_sim):
    rng = np.random.default_rng(5)
    return exact_sim.dataset(25, rng), exact_sim.dataset(25, rng)


def test_noise_free_identification_recovers_the_true_kinematics(irb4400, exact_sim, exact_data):
    train, held_out = exact_data
    nominal = irb4400[1]
    before = np.abs(pose_errors(nominal, held_out)).max()
    result = identify(nominal, train)
    assert result.converged and result.iterations <= 8
    assert result.rank == 30  # 6R arm: 4 r + 2 p + 6 = 30 identifiable of the 42 local-POE parameters
    assert before > 1e-3
    assert np.abs(pose_errors(result.model, train)).max() < 1e-6
    # not just a fit: the identified model is the true arm everywhere
    assert np.abs(pose_errors(result.model, held_out)).max() < 1e-6
    q = exact_sim.sample_joints(10, np.random.default_rng(6))
    for qi in q:
        assert np.abs(result.model.pose(qi) - exact_sim.truth.pose(qi)).max() < 1e-8
    assert result.rms_history[-1] < 1e-9 < result.rms_history[0]


def test_damped_step_converges_to_the_same_accuracy(irb4400, exact_data):
    train, held_out = exact_data
    result = identify(irb4400[1], train, damping=1e-6)
    assert result.converged
    assert np.abs(pose_errors(result.model, held_out)).max() < 1e-6


def test_base_tool_calibration_fixes_only_base_and_tool(irb4400, exact_sim, exact_data):
    train, held_out = exact_data
    nominal = irb4400[1]
    bt = identify(nominal, train, frames="base-tool")
    assert bt.converged and bt.rank == 12
    # joint frames 2..6 are untouched
    assert np.array_equal(bt.model.frame_params[1:-1], nominal.frame_params[1:-1])
    err_nom = position_errors_mm(nominal, held_out).mean()
    err_bt = position_errors_mm(bt.model, held_out).mean()
    assert err_bt < err_nom  # it helps...
    assert err_bt > 0.1      # ...but inner-frame errors remain (mm level)


def test_base_and_tool_errors_alone_are_recovered_exactly(irb4400):
    """A truth that differs only in base and tool is fixed completely by base-tool calibration."""
    model, nominal = irb4400
    sim = Simulator(model, nominal, np.random.default_rng(3), EXACT)
    params = nominal.frame_params.copy()
    params[0] = sim.truth.frame_params[0]
    params[-1] = sim.truth.frame_params[-1]
    truth = nominal.with_frame_params(params)
    q = sim.sample_joints(10, np.random.default_rng(4))
    from vcpp_calib.measurements import Measurements
    meas = Measurements(q_rad=q, payload_kg=np.zeros(10), poses=np.stack([truth.pose(qi) for qi in q]))
    bt = identify(nominal, meas, frames="base-tool")
    assert np.abs(pose_errors(bt.model, meas)).max() < 1e-9


def test_identification_on_a_generic_urdf_with_a_prismatic_joint(tmp_path):
    from ..vcpp_algorithms.test_kinematics import RPR_URDF as urdf_text
    from vcpp_calib.measurements import Measurements
    from vcpp_calib.simulate import perturbed

    urdf = tmp_path / "rpr.urdf"
    urdf.write_text(urdf_text)
    nominal = CalibratedKinematics.from_urdf(urdf, "tip")
    rng = np.random.default_rng(8)
    truth = perturbed(nominal, rng, 1e-3, 0.1)
    q = np.column_stack([rng.uniform(-2, 2, 20), rng.uniform(0, 0.5, 20), rng.uniform(-2, 2, 20)])
    meas = Measurements(q_rad=q, payload_kg=np.zeros(20), poses=np.stack([truth.pose(qi) for qi in q]))
    result = identify(nominal, meas)
    assert result.rank == 4 * 2 + 2 * 1 + 6
    assert np.abs(pose_errors(result.model, meas)).max() < 1e-9


def test_converges_from_a_far_off_measurement_frame(irb4400, exact_sim):
    """Tracker frame 2.3 m and 40 deg away from the robot base: the base frame absorbs it."""
    from vcpp_algorithms.kinematics import exp6
    from vcpp_calib.measurements import Measurements

    tracker = exp6([2.0, -1.0, 0.3, 0.0, 0.0, np.radians(40)])
    q = exact_sim.sample_joints(30, np.random.default_rng(9))
    meas = Measurements(q_rad=q, payload_kg=np.zeros(30),
                        poses=np.stack([tracker @ exact_sim.truth.pose(qi) for qi in q]))
    result = identify(irb4400[1], meas)
    assert result.converged and result.iterations <= 8
    assert np.abs(pose_errors(result.model, meas)).max() < 1e-9
