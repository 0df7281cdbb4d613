"""The potential field: chunked directions equal the plain sum, BLAS limits restored after."""

import numpy as np
from threadpoolctl import threadpool_info

import vcpp_viewplan.field as field


def brute_force(points, centers, normals, weights, inclusion, facing_only):
    """Sum of w_i d_i / |d_i|^3 over the pulling patches, one point at a time."""
    out = np.zeros_like(points)
    for k, p in enumerate(points):
        d = centers - p
        r = np.linalg.norm(d, axis=1)
        pull = (r < inclusion) & (r > 1e-9) & (weights > 0)
        if facing_only:
            pull &= np.einsum("ij,ij->i", normals, d) < 0
        out[k] = (weights[pull, None] * d[pull] / r[pull, None] ** 3).sum(axis=0)
    norm = np.linalg.norm(out, axis=1)
    return out / np.where(norm > 0, norm, 1.0)[:, None], norm > 0


def test_chunked_field_matches_the_plain_sum_and_restores_blas_limits(monkeypatch):
    rng = np.random.default_rng(0)
    centers = rng.uniform(-5, 5, (300, 3))
    normals = rng.normal(size=(300, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    weights = rng.uniform(0, 2, 300) * (rng.random(300) > 0.2)
    points = np.vstack([rng.uniform(-8, 8, (57, 3)), [[30.0, 0.0, 0.0], [0.0, -25.0, 3.0]]])  # 2 out of reach
    before = [(i["internal_api"], i["num_threads"]) for i in threadpool_info()]
    monkeypatch.setattr(field, "CHUNK_PAIRS", 1000)  # several chunks under one BLAS limit
    for facing_only in (True, False):
        dirs, ok = field.attraction(points, centers, normals, weights, 6.0, facing_only)
        want, want_ok = brute_force(points, centers, normals, weights, 6.0, facing_only)
        assert ok.any() and not ok.all()
        assert np.array_equal(ok, want_ok)
        assert np.allclose(dirs[ok], want[ok], atol=1e-9)
    assert [(i["internal_api"], i["num_threads"]) for i in threadpool_info()] == before
