"""Local search on a gamma/delta cover: drop redundant views, 2-for-1 swaps, k-for-(k-1) re-covers."""

from __future__ import annotations

import itertools

import numpy as np
import scipy.sparse as sp

from vcpp_algorithms.multicover import CoverTarget, counts, prune


class CoverMoves:
    """A cover under local search. ``count``: views per patch from ``chosen``; a patch counts as
    covered at ``gamma`` views (only seeable patches can reach it); the cover is feasible while
    at least ``target.needed`` are covered. ``weight`` (per candidate, e.g. the LP values) orders
    drops and breaks ties between equally good additions."""

    def __init__(self, vis: sp.csr_matrix, target: CoverTarget, chosen, weight: np.ndarray | None = None):
        self.vis, self.csc, self.target = vis, vis.tocsc(), target
        self.weight = np.zeros(vis.shape[0]) if weight is None else np.asarray(weight, float)
        self.chosen = [int(c) for c in chosen]
        self.count = counts(vis, self.chosen)

    def row(self, c: int) -> np.ndarray:
        return self.vis.indices[self.vis.indptr[c]:self.vis.indptr[c + 1]]

    @property
    def covered(self) -> int:
        return int((self.count >= self.target.gamma).sum())

    def feasible(self) -> bool:
        return self.covered >= self.target.needed

    def drop_redundant(self) -> int:
        """Remove views the requirement does not need, lowest weight first; how many went."""
        kept = prune(self.vis, self.chosen, self.target, order=lambda c: self.weight[c])
        dropped = len(self.chosen) - len(kept)
        self.chosen, self.count = kept.tolist(), counts(self.vis, kept)
        return dropped

    def best_addition(self, count: np.ndarray, exclude: set[int]) -> tuple[int, int]:
        """(candidate, patches it lifts to gamma) for the best single addition to ``count``."""
        short = np.flatnonzero((count == self.target.gamma - 1) & self.target.seeable)
        gain = np.asarray(self.csc[:, short].sum(axis=1)).ravel().astype(float)
        gain[list(exclude)] = -1.0
        pick = int(np.argmax(gain + 1e-3 * self.weight))
        return pick, int(gain[pick])

    def swap_two_for_one(self, rng: np.random.Generator, max_pairs: int = 4000) -> bool:
        """Replace some pair of chosen views by one candidate if that keeps the cover feasible
        (pairs sharing patches first: only those can usually be replaced by one view)."""
        gamma, needed = self.target.gamma, self.target.needed
        chosen = list(self.chosen)
        if len(chosen) < 2:
            return False
        sub = self.vis[chosen].astype(np.int32)
        overlap = (sub @ sub.T).toarray()
        pairs = [(overlap[i, j], i, j) for i, j in itertools.combinations(range(len(chosen)), 2)]
        rng.shuffle(pairs)
        pairs.sort(key=lambda t: -t[0])
        base_covered = self.covered
        for _, i, j in pairs[:max_pairs]:
            a, b = chosen[i], chosen[j]
            ra, rb = self.row(a), self.row(b)
            count = self.count.copy()
            count[ra] -= 1
            count[rb] -= 1
            touched = np.union1d(ra, rb)
            lost = int(np.sum((self.count[touched] >= gamma) & (count[touched] < gamma)))
            if base_covered - lost + len(touched) < needed:
                continue
            pick, gain = self.best_addition(count, set(self.chosen))
            if base_covered - lost + gain >= needed:
                self.chosen = [c for c in self.chosen if c not in (a, b)] + [pick]
                count[self.row(pick)] += 1
                self.count = count
                return True
        return False

    def recover(self, rng: np.random.Generator, k: int = 3, tries: int = 30) -> bool:
        """Remove ``k`` views that share patches and greedily re-cover; keep if fewer come back."""
        if len(self.chosen) < k:
            return False
        sub = self.vis[self.chosen].astype(np.int32)
        overlap = (sub @ sub.T).toarray()
        for _ in range(tries):
            first = int(rng.integers(len(self.chosen)))
            near = np.argsort(-overlap[first] + rng.random(len(self.chosen)) * 0.5)[:k]
            removed = [self.chosen[i] for i in near]
            count = self.count.copy()
            for c in removed:
                count[self.row(c)] -= 1
            rest = [c for c in self.chosen if c not in removed]
            added = self._greedy_fill(count, set(rest) | set(removed), limit=k - 1)
            if added is not None:
                self.chosen = rest + added
                self.count = count
                return True
        return False

    def _greedy_fill(self, count: np.ndarray, exclude: set[int], limit: int) -> list[int] | None:
        """Greedy additions (in place on ``count``) until feasible; None after ``limit`` picks."""
        added: list[int] = []
        while int((count >= self.target.gamma).sum()) < self.target.needed:
            if len(added) >= limit:
                return None
            short = np.flatnonzero((count < self.target.gamma) & self.target.seeable)
            gain = np.asarray(self.csc[:, short].sum(axis=1)).ravel().astype(float)
            gain[list(exclude | set(added))] = -1.0
            pick = int(np.argmax(gain + 1e-3 * self.weight))
            if gain[pick] <= 0:
                return None
            added.append(pick)
            count[self.row(pick)] += 1
        return added

    def improve(self, rng: np.random.Generator, deadline: float, clock, floor: int = 0) -> None:
        """Drop, swap and re-cover until none helps, the cover reaches ``floor`` (a lower bound)
        or ``clock()`` passes ``deadline``."""
        self.drop_redundant()
        while len(self.chosen) > floor and clock() < deadline:
            if self.swap_two_for_one(rng):
                self.drop_redundant()
                continue
            if not self.recover(rng):
                break
            self.drop_redundant()
