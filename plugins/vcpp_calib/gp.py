"""GP regression of the POE model's residual twist (thesis sec. 6.2.2): fit by marginal likelihood.

Inputs x = [q_1..q_n, m] (or [q] without the payload), standardised per column so that one length
scale serves joints in rad and payload in kg; outputs eps = log(T' T_POE(q)^-1) (six components),
standardised per component. The kernel is the thesis's eq. 6.5,

    k(a, b) = theta0 exp(-theta1 |a - b|^2 / 2) + theta2 + theta3 a.b      (+ noise on the diagonal)

i.e. scikit-learn's ConstantKernel*RBF + ConstantKernel + ConstantKernel*DotProduct(sigma_0=0) +
WhiteKernel with theta1 = 1 / length_scale^2. The hyperparameters maximise the log marginal
likelihood (L-BFGS-B on their logarithms, analytic gradient, optional random restarts). This is a
small scipy implementation rather than sklearn's GaussianProcessRegressor because it keeps the
pairwise distances between iterations and runs BLAS on one thread: on a shared 2-core machine
sklearn took ~30 s per 300-point fit, this takes well under a second (the tests check that both
give the same likelihood). ``shared=True`` fits one hyperparameter set to the six outputs' joint
likelihood; ``shared=False`` fits one per output as eq. 6.11 reads.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
from scipy.optimize import minimize
from threadpoolctl import threadpool_limits

from vcpp_algorithms.kinematics import CalibratedKinematics, ResidualGP

from vcpp_calib.measurements import Measurements
from vcpp_calib.poe import pose_errors

JITTER = 1e-10
BOUNDS = {"theta0": (1e-4, 1e3), "theta1": (1e-4, 1e4), "theta2": (1e-8, 1e2),
          "theta3": (1e-8, 1e2), "noise": (1e-8, 1e1)}
KERNELS = ("thesis", "ard")
"""thesis: eq. 6.5 as written (one length scale); ard: one theta1 per input (automatic relevance)."""


def fit_residual(model: CalibratedKinematics, meas: Measurements, *, use_payload: bool = True,
                 kernel: str = "thesis", shared: bool = True, restarts: int = 0,
                 rng: np.random.Generator) -> ResidualGP:
    """Fit g(q, m) to the residual twists of ``meas`` under the POE part of ``model``."""
    if kernel not in KERNELS:
        raise ValueError(f"kernel: expected one of {', '.join(KERNELS)}, got {kernel!r}")
    eps = pose_errors(model, meas)
    x = np.column_stack([meas.q_rad, meas.payload_kg]) if use_payload else meas.q_rad
    x_mean, x_scale = x.mean(0), _scale(x.std(0))
    z = (x - x_mean) / x_scale
    y_mean, y_scale = eps.mean(0), _scale(eps.std(0))
    targets = (eps - y_mean) / y_scale
    theta, alpha, relevance = np.empty((6, 4)), np.empty((len(z), 6)), np.ones((6, z.shape[1]))
    groups = [np.arange(6)] if shared else [np.array([j]) for j in range(6)]
    with threadpool_limits(1):
        lml = MarginalLikelihood(z, ard=(kernel == "ard"))
        for cols in groups:
            log_p = lml.maximise(targets[:, cols], restarts, rng)
            theta[cols], relevance[cols] = lml.split(log_p)
            alpha[:, cols] = lml.alpha(log_p, targets[:, cols])
    return ResidualGP(uses_payload=use_payload, input_mean=x_mean, input_scale=x_scale,
                      train_inputs=z, theta=theta, alpha=alpha, output_mean=y_mean,
                      output_scale=y_scale, relevance=relevance)


class MarginalLikelihood:
    """log p(Y | Z, params) of the eq. 6.5 kernel for fixed inputs Z (k, d).

    Parameters are logarithms: theta0, theta1 (one, or d with ``ard``), theta2, theta3, noise.
    """

    def __init__(self, z: np.ndarray, ard: bool = False):
        self.ard, self.n_inputs = ard, z.shape[1]
        self.dot = z @ z.T
        diff2 = (z[:, None, :] - z[None, :, :]) ** 2
        self.dist2 = np.moveaxis(diff2, 2, 0) if ard else diff2.sum(-1)[None]  # (d or 1, k, k)
        n1 = len(self.dist2)
        names = ["theta0"] + ["theta1"] * n1 + ["theta2", "theta3", "noise"]
        self.log_bounds = np.log(np.array([BOUNDS[n] for n in names]))

    def unpack(self, log_p: np.ndarray):
        p = np.exp(log_p)
        return p[0], p[1:-3], p[-3], p[-2], p[-1]

    def split(self, log_p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(theta (4,), relevance (d,)) for ResidualGP: ARD keeps theta1 = 1, weights per input."""
        t0, t1, t2, t3, _ = self.unpack(log_p)
        if self.ard:
            return np.array([t0, 1.0, t2, t3]), t1
        return np.array([t0, t1[0], t2, t3]), np.ones(self.n_inputs)

    def kernel(self, log_p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        t0, t1, t2, t3, noise = self.unpack(log_p)
        rbf = t0 * np.exp(-0.5 * np.tensordot(t1, self.dist2, 1))
        k = rbf + t2 + t3 * self.dot
        k[np.diag_indices_from(k)] += noise + JITTER
        return k, rbf

    def value_and_grad(self, log_p: np.ndarray, y: np.ndarray) -> tuple[float, np.ndarray]:
        """(log marginal likelihood summed over y's columns, its gradient w.r.t. log params)."""
        k, rbf = self.kernel(log_p)
        try:
            chol = sla.cholesky(k, lower=True)
        except np.linalg.LinAlgError:
            return -1e300, np.zeros(len(log_p))
        a = sla.cho_solve((chol, True), y)
        n, p = y.shape
        value = (-0.5 * np.sum(y * a) - p * np.log(np.diag(chol)).sum() - 0.5 * n * p * np.log(2 * np.pi))
        kinv, _ = sla.lapack.dpotri(chol, lower=1)
        kinv = np.tril(kinv) + np.tril(kinv, -1).T
        w = a @ a.T - p * kinv  # d(value)/dK = w / 2
        t0, t1, t2, t3, noise = self.unpack(log_p)
        wr = w * rbf
        g_t1 = -0.5 * t1 * np.tensordot(self.dist2, wr, ((1, 2), (0, 1)))
        grad = 0.5 * np.r_[wr.sum(), g_t1, t2 * w.sum(), t3 * np.sum(w * self.dot), noise * np.trace(w)]
        return float(value), grad

    def maximise(self, y: np.ndarray, restarts: int, rng: np.random.Generator) -> np.ndarray:
        """Best log params over fixed starts (three length scales) plus ``restarts`` random ones.

        The likelihood has a poor local optimum at very short length scales (the GP then explains
        everything as noise plus a linear trend), so several length scales are tried.
        """
        d2 = max(1e-12, float(np.median(self.dist2.sum(0))))
        n1 = len(self.dist2)
        starts = [np.log(np.r_[1.0, np.full(n1, c / d2), 1e-2, 1e-2, 1e-2])
                  for c in (1.0, 4.0, 16.0)]
        lo, hi = self.log_bounds.T
        starts += [rng.uniform(lo, hi) for _ in range(restarts)]
        best, best_value = starts[0], -np.inf
        for start in starts:
            res = minimize(lambda lp: tuple(-v for v in self.value_and_grad(lp, y)), start,
                           jac=True, method="L-BFGS-B", bounds=self.log_bounds)
            if -res.fun > best_value:
                best, best_value = res.x, -res.fun
        return best

    def alpha(self, log_p: np.ndarray, y: np.ndarray) -> np.ndarray:
        """(k, p) K^-1 Y: the weights of the GP mean."""
        k, _ = self.kernel(log_p)
        return sla.cho_solve((sla.cholesky(k, lower=True), True), y)


def _scale(std: np.ndarray) -> np.ndarray:
    # a constant column (e.g. a single payload) carries no information; keep it finite
    return np.where(std > 1e-12, std, 1.0)


def thesis_kernel_sklearn(theta0: float = 1.0, theta1: float = 1.0, theta2: float = 1e-2,
                          theta3: float = 1e-2, noise: float = 1e-2):
    """The same kernel as scikit-learn objects (for cross-checks): C*RBF + C + C*DotProduct + White."""
    from sklearn.gaussian_process.kernels import RBF, ConstantKernel, DotProduct, WhiteKernel

    return (ConstantKernel(theta0) * RBF(theta1 ** -0.5) + ConstantKernel(theta2)
            + ConstantKernel(theta3) * DotProduct(sigma_0=0.0, sigma_0_bounds="fixed")
            + WhiteKernel(noise))
