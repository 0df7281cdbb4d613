"""Multi-cover on a visibility matrix, one home for every solver: the target, counts, greedy, pruning."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
import scipy.sparse as sp

from vcpp.errors import StageError
from vcpp.model.requirement import Requirement

PruneOrder = Literal["last-added", "least-critical"]


@dataclass(frozen=True, kw_only=True, eq=False)
class CoverTarget:
    """What a selection must achieve on a visibility matrix (candidates x patches).

    seeable : (p,) bool  patches that at least ``gamma`` candidates see
    needed  : int        patches that must reach ``gamma`` views: the requirement's share of all
                         patches, capped to the seeable ones (as the thesis's Alg. 3 drops
                         patches no candidate can cover)
    capped  : bool       the cap applied (the requirement is unreachable with these candidates)
    """

    gamma: int
    seeable: np.ndarray
    needed: int
    capped: bool

    @staticmethod
    def of(visibility: sp.csr_matrix, requirement: Requirement) -> "CoverTarget":
        n_patches = visibility.shape[1]
        seeable = np.asarray(visibility.sum(axis=0)).ravel() >= requirement.multiplicity
        wanted = requirement.patches_needed(n_patches)
        needed = min(wanted, int(seeable.sum()))
        return CoverTarget(gamma=requirement.multiplicity, seeable=seeable, needed=needed,
                           capped=needed < wanted)

    def covered(self, visibility: sp.csr_matrix, chosen: np.ndarray) -> int:
        """How many patches ``chosen`` covers ``gamma`` times."""
        return int((counts(visibility, chosen) >= self.gamma).sum())

    def met(self, visibility: sp.csr_matrix, chosen: np.ndarray) -> bool:
        return self.covered(visibility, chosen) >= self.needed


def as_csr(visibility) -> sp.csr_matrix:
    """The visibility as a canonical bool CSR (sorted indices, no duplicates)."""
    vis = sp.csr_matrix(visibility, dtype=bool)
    vis.sum_duplicates()
    vis.sort_indices()
    return vis


def counts(visibility: sp.csr_matrix, chosen: np.ndarray) -> np.ndarray:
    """(p,) int: views of each patch from the ``chosen`` rows."""
    chosen = np.asarray(chosen, int)
    if len(chosen) == 0:
        return np.zeros(visibility.shape[1], int)
    return np.asarray(visibility[chosen].sum(axis=0)).ravel().astype(int)


def prune(visibility: sp.csr_matrix, chosen: np.ndarray, target: CoverTarget,
          keep: "callable | None" = None, *, order: "PruneOrder | callable" = "last-added") -> np.ndarray:
    """Drop viewpoints the requirement does not need; the survivors keep their order.

    ``order`` is which are tried first: "last-added", "least-critical" (fewest patches
    depending on them, counted before any removal), or a key per viewpoint (lowest first);
    ties in ``chosen`` order.
    ``keep(rest) -> bool`` may veto a removal (e.g. to keep the selection connected).
    """
    chosen = [int(c) for c in chosen]
    count = counts(visibility, chosen)
    covered = int((count >= target.gamma).sum())

    def lost(c: int) -> int:
        return int(np.sum(count[_row(visibility, c)] == target.gamma))

    if order == "last-added":
        tries = list(reversed(chosen))
    else:
        tries = sorted(chosen, key=lost if order == "least-critical" else order)
    for c in tries:
        loss = lost(c)
        if covered - loss < target.needed:
            continue
        rest = [x for x in chosen if x != c]
        if keep is not None and not keep(np.array(rest, int)):
            continue
        chosen = rest
        count[_row(visibility, c)] -= 1
        covered -= loss
    return np.array(chosen, int)


def _row(visibility: sp.csr_matrix, c: int) -> np.ndarray:
    return visibility.indices[visibility.indptr[c]:visibility.indptr[c + 1]]


class CoverState:
    """Incremental multi-cover bookkeeping: views per patch, patches done, each candidate's gain
    (patches still short of ``gamma`` it sees)."""

    def __init__(self, visibility: sp.csr_matrix, target: CoverTarget):
        self.vis, self.csc, self.target = visibility, visibility.tocsc(), target
        self.count = np.zeros(visibility.shape[1], int)
        self.open = target.seeable.copy()
        self.gain = np.asarray(visibility[:, self.open].sum(axis=1)).ravel().astype(np.int64)
        self.chosen: list[int] = []
        self.mask = np.zeros(visibility.shape[0], bool)
        self.covered = 0

    @property
    def met(self) -> bool:
        return self.covered >= self.target.needed

    def add(self, c: int) -> None:
        vis = self.vis
        self.chosen.append(int(c))
        self.mask[c] = True
        row = vis.indices[vis.indptr[c]:vis.indptr[c + 1]]
        self.count[row] += 1
        done = row[(self.count[row] == self.target.gamma) & self.open[row]]
        self.open[done] = False
        self.covered += len(done)
        if len(done):
            self.gain -= np.asarray(self.csc[:, done].sum(axis=1)).ravel().astype(np.int64)

    def best(self, allowed: np.ndarray | None = None) -> tuple[int, int]:
        """(candidate, gain) of the best unchosen (allowed) candidate."""
        score = np.where(self.mask, -1, self.gain)
        if allowed is not None:
            score = np.where(allowed, score, -1)
        pick = int(np.argmax(score))
        return pick, int(score[pick])


def greedy(visibility: sp.csr_matrix, target: CoverTarget, *, stop_when_stuck: bool = False,
           start=()) -> np.ndarray:
    """Max-gain greedy multi-cover (thesis Alg. 3), completing ``start`` (views taken first, e.g.
    a cover of some of the patches). When nothing adds coverage before the target is met it
    raises StageError, or returns what it has with ``stop_when_stuck``."""
    state = CoverState(visibility, target)
    for c in start:
        state.add(int(c))
    while not state.met:
        pick, gain = state.best()
        if gain <= 0:
            if stop_when_stuck:
                break
            raise StageError(
                f"greedy cover stuck after {len(state.chosen)} viewpoints: {state.covered} of "
                f"{target.needed} patches covered and no candidate adds coverage")
        state.add(pick)
    return np.array(state.chosen, int)
