"""Small cover instances with known answers, shared by the viewplan tests (as fixtures)."""

from __future__ import annotations

import functools
import itertools
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp

from vcpp.model.requirement import Requirement
from vcpp.model.viewpoints import Viewpoints
from vcpp.stages import CoverProblem, StageContext


def problem(vis, requirement: Requirement, positions=None) -> CoverProblem:
    vis = sp.csr_matrix(vis, dtype=bool)
    n = vis.shape[0]
    pos = np.zeros((n, 3)) if positions is None else np.asarray(positions, float)
    return CoverProblem(visibility=vis, requirement=requirement,
                        candidates=Viewpoints.looking(pos, np.tile([1.0, 0.0, 0.0], (n, 1))))


@functools.cache
def _greedy():
    from vcpp.plugins import load_plugins

    return load_plugins().solvers.get("greedy")()


def ctx(seed: int = 0) -> StageContext:
    """With the installed `greedy` solver, which the warm-started solvers declare in ``uses``."""
    return StageContext(mission_dir=Path("."), rng=np.random.default_rng(seed), stages={("solvers", "greedy"): _greedy()})


def brute_force_min(vis: np.ndarray, gamma: int, needed: int) -> int | None:
    """Smallest number of rows covering ``needed`` columns ``gamma`` times (None: impossible)."""
    n = vis.shape[0]
    for k in range(n + 1):
        for rows in itertools.combinations(range(n), k):
            if ((vis[list(rows)].sum(axis=0) >= gamma).sum()) >= needed:
                return k
    return None


def banded(n: int, p: int, rng: np.random.Generator, lo: int = 40, hi: int = 200) -> sp.csr_matrix:
    """Visibility-like: candidate i sees a run of consecutive patches on a ring."""
    start = rng.integers(0, p, n)
    width = rng.integers(lo, hi, n)
    rows = np.repeat(np.arange(n), width)
    cols = np.concatenate([(s + np.arange(w)) % p for s, w in zip(start, width)])
    return sp.csr_matrix((np.ones(len(rows), bool), (rows, cols)), shape=(n, p))


class Kit:
    """The helpers above, handed to tests as one fixture."""

    problem = staticmethod(problem)
    ctx = staticmethod(ctx)
    brute_force_min = staticmethod(brute_force_min)
    banded = staticmethod(banded)


@pytest.fixture(scope="session")
def kit() -> Kit:
    return Kit()
