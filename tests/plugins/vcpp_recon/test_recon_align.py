"""The robust similarity alignment recovers a known transform despite outliers, with an inlier
radius set by the data's scatter rather than by the placement tolerance."""

import numpy as np
from scipy.spatial.transform import Rotation

from vcpp_recon.align import Similarity, align_similarity, rotation_errors_deg


def test_alignment_recovers_known_similarity_with_outliers():
    rng = np.random.default_rng(3)
    model = rng.normal(size=(40, 3)) * 5.0
    truth = Similarity(scale=3.7, rotation=Rotation.from_euler("zyx", [40, -20, 75], degrees=True).as_matrix(),
                       translation_m=np.array([120.0, -35.0, 18.0]))
    plan = truth.points(model) + rng.normal(scale=0.01, size=(40, 3))
    plan[:8] += rng.normal(scale=30.0, size=(8, 3))  # a fifth of the cameras misplaced
    fit = align_similarity(model, plan, max_inlier_m=0.1)
    assert fit is not None
    sim = fit.similarity
    assert fit.inliers.tolist() == [False] * 8 + [True] * 32
    assert 0.005 < fit.sigma_m < 0.02 and fit.threshold_m < 0.06  # from the 1 cm noise
    assert abs(sim.scale - 3.7) < 0.01
    assert rotation_errors_deg(sim.rotation[None], truth.rotation[None])[0] < 0.1
    assert np.allclose(sim.translation_m, truth.translation_m, atol=0.1)
    residual = np.linalg.norm(sim.points(model) - plan, axis=1)
    assert np.all(residual[8:] < 0.1) and np.all(residual[:8] > 1.0)


def test_alignment_moves_camera_rotations_with_the_frame():
    r = Rotation.from_euler("z", 90, degrees=True).as_matrix()
    sim = Similarity(scale=2.0, rotation=r, translation_m=np.zeros(3))
    cams = np.stack([np.eye(3), Rotation.from_euler("x", 30, degrees=True).as_matrix()])
    moved = sim.rotations(cams)
    assert np.allclose(moved[0], r)
    # optical axes turn with the frame: camera 0 looked along +z, still does; its x axis is now +y
    assert np.allclose(moved[0][:, 0], [0.0, 1.0, 0.0])


def test_too_few_cameras_give_no_alignment():
    pts = np.array([[0.0, 0, 0], [1.0, 0, 0]])
    assert align_similarity(pts, pts, max_inlier_m=0.1) is None
    line = np.array([[0.0, 0, 0], [1.0, 0, 0], [2.0, 0, 0], [3.0, 0, 0]])
    assert align_similarity(line, line, max_inlier_m=0.1) is None  # no triangle: no rotation


def test_rotation_errors_are_angles():
    a = np.stack([np.eye(3)] * 3)
    b = Rotation.from_euler("y", [[0.0], [5.0], [170.0]], degrees=True).as_matrix()
    assert np.allclose(rotation_errors_deg(a, b), [0.0, 5.0, 170.0], atol=1e-6)


def test_three_cameras_off_by_0_7_m_stay_off_after_the_fit():
    """Issue 18: a fit with the 0.4 m tolerance as its inlier radius spread three 0.7 m errors
    over all sixteen cameras (~0.25 m each, all 'placed'); the fit of the majority leaves the
    13 at their 2 cm noise and the three at ~0.7 m."""
    rng = np.random.default_rng(7)
    angles = np.linspace(0, 2 * np.pi, 16, endpoint=False)
    plan = np.stack([22 * np.cos(angles), 22 * np.sin(angles), 5 + 8 * (np.arange(16) % 2)], axis=1)
    model_from_plan = Similarity(scale=0.3, rotation=Rotation.from_euler("z", 20, degrees=True).as_matrix(),
                                 translation_m=np.array([1.0, 2.0, 3.0]))
    noisy = plan + rng.normal(scale=0.02, size=plan.shape)
    off = [2, 3, 4]
    noisy[off] += 0.7 * np.array([[0.0, 0.0, 1.0]] * 3)
    fit = align_similarity(model_from_plan.points(noisy), plan, max_inlier_m=0.4)
    assert fit is not None
    assert np.flatnonzero(~fit.inliers).tolist() == off
    assert np.all(fit.residuals_m[off] > 0.6) and np.all(np.delete(fit.residuals_m, off) < 0.1)
    assert fit.threshold_m < 0.15
