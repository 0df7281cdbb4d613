"""The GP residual: same likelihood as scikit-learn, interpolates held-out points, numpy mean = fit."""
import numpy as np
import pytest
from sklearn.gaussian_process import GaussianProcessRegressor
from threadpoolctl import threadpool_limits

from vcpp_algorithms.kinematics import ResidualGP
from vcpp_calib.gp import MarginalLikelihood, fit_residual, thesis_kernel_sklearn
from vcpp_calib.calibrate import fit, position_errors_mm


def test_log_marginal_likelihood_and_gradient_match_sklearn():
    rng = np.random.default_rng(0)
    z = rng.normal(size=(40, 4))
    y = np.sin(z[:, :1]) + 0.05 * rng.normal(size=(40, 1))
    params = np.array([1.3, 0.4, 0.02, 0.05, 0.01])
    ours = MarginalLikelihood(z)
    value, grad = ours.value_and_grad(np.log(params), y)
    gp = GaussianProcessRegressor(thesis_kernel_sklearn(*params), alpha=1e-10, optimizer=None).fit(z, y)
    # sklearn orders its log-hyperparameters theta0, length scale, theta2, theta3, noise
    ref, ref_grad = gp.log_marginal_likelihood(gp.kernel_.theta, eval_gradient=True)
    assert value == pytest.approx(ref, rel=1e-9)
    chain = np.array([1.0, -2.0, 1.0, 1.0, 1.0])  # d/dlog(l) = -2 d/dlog(theta1)
    assert np.allclose(grad * chain, ref_grad, rtol=1e-6)
    # and our numpy mean predicts what sklearn predicts
    gp_fixed = gp
    alpha = ours.alpha(np.log(params), y)
    resid = ResidualGP(uses_payload=False, input_mean=np.zeros(4), input_scale=np.ones(4), train_inputs=z,
                       theta=np.tile(params[:4], (6, 1)), alpha=np.tile(alpha, (1, 6)),
                       output_mean=np.zeros(6), output_scale=np.ones(6))
    zt = rng.normal(size=(7, 4))
    assert np.allclose(resid.predict(zt)[:, 0], gp_fixed.predict(zt).ravel(), atol=1e-10)


def test_ard_gradient_matches_finite_differences():
    rng = np.random.default_rng(1)
    z = rng.normal(size=(30, 3))
    y = np.column_stack([np.cos(z[:, 0]), z[:, 1] * z[:, 2]])
    lml = MarginalLikelihood(z, ard=True)
    lp = np.log([1.1, 0.5, 0.2, 0.05, 0.03, 0.02, 0.01])
    h = 1e-6
    with threadpool_limits(1):  # multi-threaded BLAS on tiny matrices is slow on a busy machine
        _, grad = lml.value_and_grad(lp, y)
        fd = [(lml.value_and_grad(lp + h * e, y)[0] - lml.value_and_grad(lp - h * e, y)[0]) / (2 * h)
              for e in np.eye(len(lp))]
    assert np.allclose(grad, fd, rtol=1e-5, atol=1e-6)


@pytest.mark.parametrize("kernel", ["thesis", "ard"])
def test_gp_interpolates_held_out_residuals(irb4400, payload_sim, kernel):
    """Shoulder/elbow sweep (q2, q3, payload vary): held-out residuals between training points
    are predicted, so the compensated error drops well below the POE model's."""
    nominal = irb4400[1]
    rng = np.random.default_rng(21)

    def sweep(k):
        q = np.tile([0.4, 0.0, 0.0, 0.3, 0.6, -0.2], (k, 1))
        q[:, 1], q[:, 2] = rng.uniform(-0.8, 1.0, k), rng.uniform(-0.7, 0.8, k)
        return payload_sim.measure(q, rng.choice([1.0, 2.5, 3.5, 5.0, 7.5], k), rng)

    train, test = sweep(60), sweep(30)
    poe = fit("poe", nominal, payload_sim.dataset(60, rng), rng).model
    gp = fit_residual(poe, train, use_payload=True, kernel=kernel, rng=rng)
    compensated = poe.with_residual(gp)
    before = position_errors_mm(poe, test)
    after = position_errors_mm(compensated, test)
    assert before.mean() > 0.2
    assert after.mean() < 0.35 * before.mean()
    assert after.mean() < 0.15  # a tenth of a millimetre; the tracker noise is 30 um per axis
    assert gp.train_inputs.shape == (60, 7) and gp.uses_payload


def test_constant_payload_column_is_harmless(irb4400, payload_sim):
    nominal = irb4400[1]
    rng = np.random.default_rng(22)
    train = payload_sim.dataset(40, rng, payloads_kg=(2.0,))
    poe = fit("poe", nominal, train, rng).model
    gp = fit_residual(poe, train, use_payload=True, rng=rng)
    assert np.all(np.isfinite(gp.predict(train.q_rad, 2.0)))
    assert gp.input_scale[-1] == 1.0
