"""Pose-to-pose motions: the straight joint-space segment when free, else OMPL RRT-connect + shortcuts."""
from __future__ import annotations

import hashlib

import numpy as np

from .collision import CollisionChecker
from .timing import Limits, plan_path, segment_lower_bound_s, time_path

RRT_ITERATIONS = 5_000
"""RRT-connect's budget per attempt, in planner iterations, not seconds, so that a motion does not
depend on the machine's load (measured 0.6 ms per iteration in the thesis cell with 2 cores busy,
so about the old 2 s budget; every RRT-connect of mission 40's and 41's tours solved in <= 16)."""


class MotionPlanner:
    """``connect(qa, qb)`` -> (k, n) collision-free waypoints from qa to qb, or None.

    A motion depends only on its end configurations and the seed drawn from ``rng`` here: OMPL's
    process-wide generator is re-seeded from both before every RRT-connect attempt, the shortcuts
    draw from a generator seeded the same way, and RRT-connect stops after ``rrt_iterations``
    iterations. So the same mission plans the same motions alone, after other plans in the same
    process, or under load. ``rrt_timeout_s`` is only a safety stop (an attempt that hits it
    before its iteration budget is counted in ``stats["timeouts"]``: that motion then depends on
    the machine's speed)."""

    def __init__(self, checker: CollisionChecker, limits: Limits, rng: np.random.Generator, *,
                 step_rad: float = 0.02, rrt_timeout_s: float = 60.0, rrt_iterations: int = RRT_ITERATIONS,
                 shortcut_rounds: int = 60):
        self.checker = checker
        self.limits = limits
        self.seed = int(rng.integers(1, 2**31 - 1))
        self.step_rad = step_rad
        self.rrt_timeout_s = rrt_timeout_s
        self.rrt_iterations = rrt_iterations
        self.shortcut_rounds = shortcut_rounds
        self.lower = checker.arm.lower_rad
        self.upper = checker.arm.upper_rad
        self.stats = {"straight": 0, "rrt": 0, "failed": 0, "timeouts": 0}

    def connect(self, qa: np.ndarray, qb: np.ndarray) -> np.ndarray | None:
        qa, qb = np.asarray(qa, float), np.asarray(qb, float)
        if self.checker.segment_free(qa, qb, self.step_rad):
            self.stats["straight"] += 1
            return np.array([qa, qb])
        rng = self.pair_rng(qa, qb)
        for _ in range(2):  # RRT-connect is randomised: one retry before giving up
            path = self.rrt_connect(qa, qb, int(rng.integers(1, 2**31 - 1)))
            if path is not None and self.valid(path):
                self.stats["rrt"] += 1
                return self.shortcut(path, rng)
        self.stats["failed"] += 1
        return None

    def pair_rng(self, qa: np.ndarray, qb: np.ndarray) -> np.random.Generator:
        """A generator that depends only on the planner's seed and the two configurations."""
        digest = hashlib.blake2b(qa.tobytes() + qb.tobytes(), digest_size=16).digest()
        return np.random.default_rng([self.seed, *np.frombuffer(digest, np.uint32).tolist()])

    def valid(self, path: np.ndarray) -> bool:
        return all(self.checker.segment_free(a, b, self.step_rad) for a, b in zip(path[:-1], path[1:]))

    def rrt_connect(self, qa: np.ndarray, qb: np.ndarray, seed: int) -> np.ndarray | None:
        """OMPL's RRTConnect in the joint box, validity = our collision checker, OMPL seeded
        with ``seed`` and stopped after ``rrt_iterations`` iterations."""
        from ompl import base as ob, geometric as og

        _seed_ompl(seed)
        n = len(qa)
        space = ob.RealVectorStateSpace(n)
        bounds = ob.RealVectorBounds(n)
        for i in range(n):
            bounds.setLow(i, float(self.lower[i]))
            bounds.setHigh(i, float(self.upper[i]))
        space.setBounds(bounds)
        setup = og.SimpleSetup(space)
        checker = self.checker
        setup.setStateValidityChecker(lambda s: checker.free(np.array([s[i] for i in range(n)])))
        si = setup.getSpaceInformation()
        si.setStateValidityCheckingResolution(self.step_rad / max(space.getMaximumExtent(), 1e-9))
        start, goal = space.allocState(), space.allocState()
        for i in range(n):
            start[i], goal[i] = float(qa[i]), float(qb[i])
        setup.setStartAndGoalStates(start, goal)
        setup.setPlanner(og.RRTConnect(si))
        iterations = [0]

        def stop() -> bool:
            iterations[0] += 1
            return iterations[0] > self.rrt_iterations

        budget = ob.plannerOrTerminationCondition(ob.PlannerTerminationCondition(stop),
                                                  ob.timedPlannerTerminationCondition(self.rrt_timeout_s))
        status = setup.solve(budget)
        if "Exact" not in str(status) and iterations[0] <= self.rrt_iterations:
            self.stats["timeouts"] += 1
        if not setup.haveExactSolutionPath() or "Exact" not in str(status):
            return None
        path = setup.getSolutionPath()
        states = [path.getState(k) for k in range(path.getStateCount())]
        out = np.array([[s[i] for i in range(n)] for s in states])
        out[0], out[-1] = qa, qb
        return out

    def shortcut(self, path: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """Random shortcuts: replace a sub-path by its chord when the chord is free (fewer rests)."""
        path = list(path)
        for _ in range(self.shortcut_rounds):
            if len(path) <= 2:
                break
            i, j = sorted(rng.choice(len(path), size=2, replace=False))
            if j - i < 2:
                continue
            if self.checker.segment_free(path[i], path[j], self.step_rad):
                path = path[: i + 1] + path[j:]
        # then greedily from the start: jump as far as possible
        out, i = [path[0]], 0
        while i < len(path) - 1:
            j = len(path) - 1
            while j > i + 1 and not self.checker.segment_free(path[i], path[j], self.step_rad):
                j -= 1
            out.append(path[j])
            i = j
        return np.array(out)

    def timed(self, path: np.ndarray, start_s: float = 0.0):
        """ruckig segments along ``path``: one phase-synchronised segment for a straight motion;
        for a detour the faster of rest-to-rest and blended-through-waypoints (re-checked)."""
        if len(path) <= 2:
            return plan_path(path, self.limits, start_s)
        free = lambda a, b: self.checker.segment_free(a, b, self.step_rad)  # noqa: E731
        return time_path(path, self.limits, free, start_s, self.lower, self.upper)

    def path_time_s(self, path: np.ndarray) -> float:
        """Duration of ``timed(path)`` (closed form for straight motions)."""
        if len(path) <= 2:
            return float(np.sum(segment_lower_bound_s(path[:-1], path[1:], self.limits)))
        return float(sum(s.duration_s for s in self.timed(path)))


def _seed_ompl(seed: int) -> None:
    """Re-seed OMPL's process-wide seed generator: the samplers the next planner creates draw
    their seeds from it. (OMPL logs an error when seeds were drawn before: silenced, the re-seed
    is intended; its own generators only ever serve the planner set up next.)"""
    from ompl import util as ou

    ou.setLogLevel(ou.LogLevel.LOG_NONE)
    ou.RNG.setSeed(seed)
    ou.setLogLevel(ou.LogLevel.LOG_WARN)
