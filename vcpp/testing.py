"""Conformance checkers: the invariants every implementation of a stage kind must keep.

Each ``check_<kind>`` takes a stage class and the inputs to run it on, raises
``ConformanceError`` with a numbered, specific message on the first broken rule, and returns the
stage's output for further assertions. ``small_problem()`` builds a shared small instance.
A stage class may set ``conformance_options: ClassVar[dict]`` (options used here), and, when the
shared small box problem does not suit it (an arm cannot reach a house), ``conformance_problem``
(a staticmethod ``registries -> SmallProblem``) or ``conformance_mission`` (a mission file whose
plan exporters and checkers are tried on).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import scipy.sparse as sp

from vcpp.model.camera import Camera
from vcpp.model.patches import Patches
from vcpp.model.plan import Coverage
from vcpp.model.requirement import Requirement
from vcpp.model.scene import Scene
from vcpp.model.viewpoints import Viewpoints
from vcpp.options import option_docs, parse_options
from vcpp.stages import (HOME, CheckReport, CoverProblem, PatchProblem, SamplingProblem, Selection, StageContext, Visibility,
                         VisibilityProblem, export_plan, prepare, realisable, run_check, visibility_matrix)
from vcpp.stages.base import uses_of
from vcpp.stages.protocol import capability, mismatches


class ConformanceError(AssertionError):
    """A stage broke its kind's contract; the message starts with the rule's number."""


def _fail(rule: str, cls: type, message: str) -> None:
    raise ConformanceError(f"{rule} [{getattr(cls, 'name', cls.__name__)}]: {message}")


def check_shape(cls: type, kind: str, rule: str) -> None:
    """Rule ``<rule>``: the class fits its kind's Protocol (what ``Registry.add`` checks)."""
    problems = mismatches(cls, kind)
    if problems:
        _fail(rule, cls, "; ".join(problems))


def instantiate(cls: type, options: dict | None = None) -> Any:
    """The stage with ``options`` (default: its ``conformance_options``), parsed like a mission,
    after ``check_options`` (every kind's conformance check starts here)."""
    check_options(cls)
    table = getattr(cls, "conformance_options", {}) if options is None else options
    return cls(parse_options(cls.Options, table, f"{cls.name}"))


def check_options(cls: type) -> None:
    """O1: every option has its one line of meaning (an attribute docstring or ``help``);
    O2: an option that accepts none says what none (a key left out) means ('none: ...',
    'unset: ...' or 'default: ...')."""
    for doc in option_docs(cls.Options):
        if not doc.help:
            _fail("O1", cls, f"option '{doc.name}' has no meaning: write a docstring line under the field")
        if "none" in doc.type.split(" | ") and not any(w in doc.help.lower() for w in ("none", "unset", "default:")):
            _fail("O2", cls, f"option '{doc.name}' accepts none but its meaning does not say what none "
                             "means ('(none: ...)', '(unset: ...)' or '(default: ...)')")


def context(seed: int = 0, mission_dir: Path | None = None, uses: dict | None = None) -> StageContext:
    """A context for one stage call; ``uses`` the stages it calls (see ``uses_for``)."""
    return StageContext(mission_dir=mission_dir or Path.cwd(), rng=np.random.default_rng(seed),
                        stages=uses or {})


def uses_for(stage: Any, registries=None) -> dict:
    """The instances of the stages ``stage`` declares in ``uses``, resolved from ``registries``
    as the pipeline does when a mission loads."""
    from vcpp.pipeline import resolve_uses

    if not uses_of(stage):
        return {}
    if registries is None:
        raise TypeError(f"{stage.name} declares 'uses': pass the registries to resolve them from")
    return resolve_uses({stage.name: stage}, registries)


# -- shared small instance -------------------------------------------------------------------------

@dataclass(frozen=True, kw_only=True, eq=False)
class SmallProblem:
    """A small shared instance every kind's checker runs on (see ``small_problem``)."""

    scene: Scene
    patches: Patches
    camera: Camera
    requirement: Requirement
    candidates: Viewpoints
    visibility: sp.csr_matrix
    platform: Any

    def sampling(self) -> SamplingProblem:
        """This instance as a sampler's problem (admissible as the platform says)."""
        return SamplingProblem(scene=self.scene, patches=self.patches, camera=self.camera,
                               requirement=self.requirement,
                               admissible=lambda p: self.platform.admissible(self.scene, p))


def problem_for(cls: type, registries, default: SmallProblem) -> SmallProblem:
    """The stage's own conformance problem (``conformance_problem``, else one built from its
    ``conformance_mission``), or ``default``."""
    make = getattr(cls, "conformance_problem", None)
    if make is not None:
        return make(registries)
    mission = getattr(cls, "conformance_mission", None)
    return problem_from_mission(Path(mission), registries) if mission is not None else default


def problem_from_mission(path: Path, registries) -> SmallProblem:
    """A mission's scene, patches, filtered candidates and visibility, with its platform
    prepared (the pipeline's first stages, without solving)."""
    from vcpp.model.mission import load_mission
    from vcpp.pipeline import KIND_REGISTRY, build_scene, context as mission_context, make_stage

    mission = load_mission(path)
    ctx = mission_context(mission)
    kinds = ("target", "patches", "sampler", "visibility", "platform")
    stages = {k: make_stage(registries[KIND_REGISTRY[k]], mission.stages[k]) for k in kinds}
    scene = build_scene(mission, stages, ctx)
    patches = stages["patches"].patch(PatchProblem(scene=scene), ctx)
    platform = stages["platform"]
    prepare(platform, scene, ctx)
    small = SmallProblem(scene=scene, patches=patches, camera=mission.camera, requirement=mission.requirement,
                         candidates=Viewpoints.empty(), visibility=sp.csr_matrix((0, len(patches))), platform=platform)
    candidates = stages["sampler"].sample(small.sampling(), ctx)
    candidates = realisable(platform, scene, candidates, ctx)
    visibility = visibility_matrix(stages["visibility"], scene, patches, mission.camera, candidates, ctx)
    return SmallProblem(scene=scene, patches=patches, camera=mission.camera, requirement=mission.requirement,
                        candidates=candidates, visibility=visibility, platform=platform)


def small_problem(registries, seed: int = 0) -> SmallProblem:
    """A 12 x 16 x 9 m box on the ground, ~300 patches, offset candidates, pinhole visibility,
    the multirotor platform: built from the first-party stages looked up by name."""
    ctx = context(seed)
    scene = instantiate(registries["targets"].get("box"), {"size_m": [12.0, 16.0, 9.0]}).build(ctx)
    patches = instantiate(registries["patchers"].get("uniform"), {"target_patches": 300}).patch(PatchProblem(scene=scene), ctx)
    camera = Camera.from_fov(width_px=640, height_px=480, hfov_deg=70.0, depth_min_m=1.0,
                             depth_max_m=25.0, max_incidence_rad=math.radians(75.0))
    requirement = Requirement(multiplicity=1, ratio=1.0)
    platform = instantiate(registries["platforms"].get("multirotor"), {"clearance_m": 1.0})
    small = SmallProblem(scene=scene, patches=patches, camera=camera, requirement=requirement,
                         candidates=Viewpoints.empty(), visibility=sp.csr_matrix((0, len(patches))),
                         platform=platform)
    sampler = instantiate(registries["samplers"].get("offset"), {"distance_m": 8.0})
    candidates = sampler.sample(small.sampling(), ctx)
    visibility = visibility_matrix(instantiate(registries["visibility_models"].get("pinhole"), {}),
                                   scene, patches, camera, candidates, ctx)
    return SmallProblem(scene=scene, patches=patches, camera=camera, requirement=requirement,
                        candidates=candidates, visibility=visibility, platform=platform)


# -- per kind --------------------------------------------------------------------------------------

def check_target(cls: type, ctx: StageContext | None = None) -> Scene:
    """T0-T5: the class fits Target; build() gives a Scene of finite, named target parts with faces,
    none below the ground."""
    check_shape(cls, "targets", "T0")
    scene = instantiate(cls).build(ctx or context())
    if not isinstance(scene, Scene):
        _fail("T1", cls, f"build() returned {type(scene).__name__}, not Scene")
    if not scene.targets or any(len(m.faces) == 0 for m in scene.targets):
        _fail("T2", cls, "every target part must have faces")
    for mesh in scene.targets + scene.obstacles:
        if not np.all(np.isfinite(mesh.vertices)):
            _fail("T3", cls, "vertices must be finite")
    if scene.target_names and len(scene.target_names) != len(scene.targets):
        _fail("T4", cls, "target_names must name every target part")
    if scene.ground_z_m is not None and scene.target.bounds[0, 2] < scene.ground_z_m - 1e-6:
        _fail("T5", cls, "targets must not reach below the ground")
    return scene


def check_patcher(cls: type, scene: Scene, ctx: StageContext | None = None) -> Patches:
    """P0-P6: the class fits Patcher; patch() gives non-empty patches of positive area with unit
    normals agreeing with the winding, on the target, indexing its parts."""
    check_shape(cls, "patchers", "P0")
    patches = instantiate(cls).patch(PatchProblem(scene=scene), ctx or context())
    if not isinstance(patches, Patches) or len(patches) == 0:
        _fail("P1", cls, "patch() must return non-empty Patches")
    if not np.allclose(np.linalg.norm(patches.normals, axis=1), 1.0, atol=1e-6):
        _fail("P2", cls, "normals must be unit vectors")
    if np.any(patches.areas_m2 <= 0):
        _fail("P3", cls, "every patch must have positive area")
    tri, normals, weight = patches.triangles_m, patches.normals, np.ones(len(patches))
    if patches.surface is not None:  # a patch's normal stands for the target surface it covers
        tri, normals = patches.surface.triangles_m, patches.normals[patches.surface.patch]
        weight = patches.surface.areas_m2
    geometric = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    if np.average(np.einsum("ij,ij->i", geometric, normals) > 0, weights=weight) < 0.98:
        _fail("P4", cls, "normals must agree with the triangles' winding")
    if patches.part.min() < 0 or patches.part.max() >= len(scene.targets):
        _fail("P5", cls, "part indices must index scene.targets")
    lo, hi = scene.target.bounds
    pad = 1e-3 * float(np.linalg.norm(hi - lo))
    if np.any(patches.centers_m < lo - pad) or np.any(patches.centers_m > hi + pad):
        _fail("P6", cls, "patches must lie on the target")
    return patches


def check_viewpoints(cls: type, vps: Viewpoints, rule: str) -> None:
    """RULE.1-3 (the caller's rule): Viewpoints with finite poses and proper orthonormal rotations."""
    if not isinstance(vps, Viewpoints):
        _fail(rule + ".1", cls, f"expected Viewpoints, got {type(vps).__name__}")
    if not (np.all(np.isfinite(vps.positions_m)) and np.all(np.isfinite(vps.rotations))):
        _fail(rule + ".2", cls, "poses must be finite")
    eye = np.einsum("nji,njk->nik", vps.rotations, vps.rotations)
    if len(vps) and (not np.allclose(eye, np.eye(3), atol=1e-6) or not np.allclose(np.linalg.det(vps.rotations), 1.0, atol=1e-6)):
        _fail(rule + ".3", cls, "rotations must be proper orthonormal (det +1)")


def check_sampler(cls: type, small: SmallProblem) -> Viewpoints:
    """S0-S4: the class fits Sampler; a plain box gets admissible candidates, the same ones for the
    same seed."""
    check_shape(cls, "samplers", "S0")
    problem = small.sampling()
    first = instantiate(cls).sample(problem, context(3))
    check_viewpoints(cls, first, "S1")
    if len(first) == 0:
        _fail("S2", cls, "no candidates for a plain box")
    if not np.all(problem.admissible(first.positions_m)):
        _fail("S3", cls, "every candidate must be admissible (platform limits)")
    again = instantiate(cls).sample(problem, context(3))
    if len(again) != len(first) or not np.allclose(again.positions_m, first.positions_m):
        _fail("S4", cls, "same seed must give the same candidates")
    return first


def check_visibility(cls: type, small: SmallProblem) -> sp.csr_matrix:
    """V0-V5: the class fits VisibilityModel; compute() gives a bool CSR Visibility (candidates x
    patches) that never sees behind the camera or a back face, and sees some patches."""
    check_shape(cls, "visibility_models", "V0")
    vps = small.candidates
    problem = VisibilityProblem(scene=small.scene, patches=small.patches, camera=small.camera, viewpoints=vps)
    result = instantiate(cls).compute(problem, context())
    if not isinstance(result, Visibility):
        _fail("V1", cls, f"compute() returned {type(result).__name__}, not Visibility")
    vis = result.matrix
    if not sp.issparse(vis) or vis.shape != (len(vps), len(small.patches)):
        _fail("V1", cls, f"expected a sparse ({len(vps)}, {len(small.patches)}) matrix")
    if vis.dtype != bool:
        _fail("V2", cls, f"matrix dtype must be bool, got {vis.dtype}")
    rows, cols = vis.nonzero()
    rel = small.patches.centers_m[cols] - vps.positions_m[rows]
    depth = np.einsum("ij,ij->i", rel, vps.directions[rows])
    if np.any(depth <= 0):
        _fail("V3", cls, "a patch behind the camera is never visible")
    facing = np.einsum("ij,ij->i", -rel, small.patches.normals[cols])
    if np.any(facing <= 0):
        _fail("V4", cls, "a patch facing away from the camera is never visible")
    if vis.nnz == 0:
        _fail("V5", cls, "offset candidates must see some patches")
    return vis


def check_solver(cls: type, small: SmallProblem, travel=None, registries=None) -> Selection:
    """C0-C7: the class fits Solver; solve() gives a Selection of distinct candidate indices that
    meets the requirement when it says so, the same for the same seed."""
    check_shape(cls, "solvers", "C0")
    solver = instantiate(cls)
    uses = uses_for(solver, registries)
    if getattr(cls, "sequencing", False) and travel is None:
        travel = small.platform.travel_model(small.scene, small.candidates, context())
    problem = CoverProblem(visibility=small.visibility, requirement=small.requirement,
                           candidates=small.candidates, travel=travel)
    sel = solver.solve(problem, context(5, uses=uses))
    if not isinstance(sel, Selection):
        _fail("C1", cls, f"solve() returned {type(sel).__name__}, not Selection")
    chosen = np.asarray(sel.chosen)
    if chosen.ndim != 1 or (len(chosen) and (chosen.min() < 0 or chosen.max() >= len(small.candidates))):
        _fail("C2", cls, "chosen must be candidate indices")
    if len(np.unique(chosen)) != len(chosen):
        _fail("C3", cls, "a candidate is chosen at most once")
    cov = Coverage.of(small.visibility, chosen, small.requirement)
    if sel.status != "infeasible" and not cov.met:
        _fail("C4", cls, f"status {sel.status!r} but the requirement is not met ({cov.covered_ratio:.3f})")
    if getattr(cls, "sequencing", False):
        _check_sequence(cls, sel, travel)
    again = instantiate(cls).solve(problem, context(5, uses=uses))
    if not np.array_equal(np.asarray(again.chosen), chosen):
        _fail("C7", cls, "same seed must give the same selection")
    return sel


def _check_sequence(cls: type, sel: Selection, travel) -> None:
    if not sel.ordered or sel.nodes is None or len(sel.nodes) != len(sel.chosen):
        _fail("C5", cls, "a sequencing solver returns ordered chosen with one node each")
    if not np.array_equal(travel.node_candidate[np.asarray(sel.nodes)], np.asarray(sel.chosen)):
        _fail("C6", cls, "each node must belong to the cluster of its chosen candidate")


def check_platform(cls: type, small: SmallProblem) -> Any:
    """R0-R9: the class fits Platform; filter, travel model and route are consistent (bounds below
    times, one visit per chosen viewpoint, len(order)+1 legs, durations >= 0), and a joint cycle
    (R8) or flight (R9) it returns is well formed."""
    check_shape(cls, "platforms", "R0")
    platform = instantiate(cls)
    ctx = context()
    prepare(platform, small.scene, ctx)
    keep = np.asarray(platform.filter(small.scene, small.candidates, ctx))
    if keep.dtype != bool or keep.shape != (len(small.candidates),):
        _fail("R1", cls, "filter() returns one bool per candidate")
    cands = small.candidates.subset(np.flatnonzero(keep))
    if capability(platform, "platforms", "realise") is not None:
        cands = _check_realise(cls, platform, small, cands, ctx)
    if len(cands) < 2:
        _fail("R7", cls, "the conformance problem leaves fewer than 2 usable candidates: give the "
              "platform its own (conformance_mission or conformance_problem)")
    travel = platform.travel_model(small.scene, cands, ctx)
    a = np.array([HOME, 0, 1, 0])
    b = np.array([0, 1, HOME, 0])
    lb, ex = travel.lower_bound_s(a, b), travel.travel_s(a, b)
    if np.any(lb > ex + 1e-9) or np.any(ex < 0):
        _fail("R2", cls, "lower_bound_s must not exceed travel_s, and times are >= 0")
    if abs(float(ex[3])) > 1e-9:
        _fail("R3", cls, "staying at a node costs no travel")
    nodes = np.array([np.flatnonzero(travel.node_candidate == 0)[0], np.flatnonzero(travel.node_candidate == 1)[0]])
    sel = Selection(chosen=np.array([1, 0]), status="heuristic", ordered=True, nodes=nodes[::-1])
    route = platform.route(small.scene, cands, sel, travel, ctx)
    if sorted(np.asarray(route.order).tolist()) != [0, 1] or len(route.legs) != 3:
        _fail("R4", cls, "route visits each chosen viewpoint once, with len(order)+1 legs")
    if route.travel_s < 0 or any(leg.duration_s < 0 for leg in route.legs):
        _fail("R5", cls, "durations are >= 0")
    if route.joint_cycle is not None:
        check_joint_cycle(cls, route)
    if route.flight is not None:
        check_flight(cls, route)
    return platform


def check_flight(cls: type, route) -> None:
    """R9: a flight's sorties split the route's visits in order, each from its home back to it,
    and its limits are a clearance >= 0 and an altitude band."""
    flight, n = route.flight, len(route.order)
    spans = [tuple(int(v) for v in s.visits) for s in flight.sorties]
    if n and (not spans or spans[0][0] != 0 or spans[-1][1] != n
              or any(a[1] != b[0] for a, b in zip(spans, spans[1:]))):
        _fail("R9.1", cls, f"flight: the sorties' visits {spans} must split 0..{n} in order")
    for k, s in enumerate(flight.sorties, 1):
        home = np.asarray(route.home_m if s.home_m is None else s.home_m, float)
        if not (np.allclose(s.legs[0].points_m[0], home) and np.allclose(s.legs[-1].points_m[-1], home)):
            _fail("R9.2", cls, f"flight: sortie {k} must start and end at its home {home.tolist()}")
    lim = flight.limits
    if not (lim.clearance_m >= 0 and lim.min_altitude_m <= lim.max_altitude_m):
        _fail("R9.3", cls, "flight: clearance_m >= 0 and min_altitude_m <= max_altitude_m")


def check_joint_cycle(cls: type, route) -> None:
    """R8: a joint cycle has one configuration and scan per visit, scans in time order within
    the cycle, and its samples start and end at home, one column per joint."""
    traj = route.joint_cycle.trajectory
    n, k = len(traj.joint_names), len(route.order)
    if np.shape(traj.configurations) != (k, n) or np.shape(traj.home) != (n,):
        _fail("R8.1", cls, f"joint_cycle: {k} configurations of {n} joints expected, got {np.shape(traj.configurations)}")
    scans = np.asarray(traj.scan_times_s, float)
    if np.any(np.diff(scans) < 0) or (k and (scans[0] < 0 or scans[-1] + traj.inspection_s > traj.duration_s + 1e-9)):
        _fail("R8.2", cls, "joint_cycle: scan times must increase and lie within the cycle")
    t, q, v, a = traj.sample(50.0)
    if q.shape != (len(t), n) or v.shape != q.shape or a.shape != q.shape:
        _fail("R8.3", cls, f"joint_cycle.sample: (m, {n}) positions, velocities, accelerations expected")
    if abs(t[0]) > 1e-12 or abs(t[-1] - traj.duration_s) > 1e-9 or np.any(np.diff(t) <= 0):
        _fail("R8.4", cls, "joint_cycle.sample: times increase from 0 to duration_s")
    if not (np.allclose(q[0], traj.home, atol=1e-9) and np.allclose(q[-1], traj.home, atol=1e-6)):
        _fail("R8.5", cls, "joint_cycle: the cycle starts and ends at home")


def _check_realise(cls: type, platform, small: SmallProblem, kept: Viewpoints, ctx: StageContext) -> Viewpoints:
    """R6: ``realise`` returns the kept candidates with only a roll about the optical axis changed,
    and realising its result again changes nothing."""
    real = platform.realise(small.scene, small.candidates, ctx)
    check_viewpoints(cls, real, "R6")
    if len(real) != len(kept) or not np.allclose(real.positions_m, kept.positions_m, atol=1e-9):
        _fail("R6.4", cls, "realise() keeps the candidates filter() keeps, in order, at their positions")
    relative = np.einsum("nji,njk->nik", kept.rotations, real.rotations)  # R_kept^T R_real
    if not np.allclose(relative[:, 2, 2], 1.0, atol=1e-6):
        _fail("R6.5", cls, "realise() may only rotate a view about its optical axis")
    again = platform.realise(small.scene, real, ctx)
    if len(again) != len(real) or not np.allclose(again.rotations, real.rotations, atol=1e-9):
        _fail("R6.6", cls, "realising realised viewpoints must keep them unchanged")
    return real


def check_exporter(cls: type, plan, out_dir: Path) -> list[Path]:
    """E0-E3: the class fits Exporter; export() reports the non-empty files it wrote, all inside the
    output folder."""
    check_shape(cls, "exporters", "E0")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = export_plan(instantiate(cls), plan, out_dir)
    if not paths:
        _fail("E1", cls, "export() must return the paths it wrote")
    for p in paths:
        p = Path(p)
        if not p.is_file() or p.stat().st_size == 0:
            _fail("E2", cls, f"{p} was reported but is missing or empty")
        if out_dir.resolve() not in p.resolve().parents:
            _fail("E3", cls, f"{p} is outside the output folder")
    return paths


def check_checker(cls: type, subject: Path, plan_dir: Path | None, out_dir: Path) -> CheckReport:
    """K0-K3: the class fits Checker; check() gives a CheckReport naming it, listing files that exist."""
    check_shape(cls, "checkers", "K0")
    report = run_check(instantiate(cls), Path(subject), plan_dir, Path(out_dir), context())
    if not isinstance(report, CheckReport):
        _fail("K1", cls, f"check() returned {type(report).__name__}, not CheckReport")
    if report.checker != cls.name:
        _fail("K2", cls, f"report names checker {report.checker!r}")
    for f in report.files:
        if not Path(f).exists():
            _fail("K3", cls, f"reported file {f} does not exist")
    return report


def check_command(cls: type) -> Any:
    """A command fits its Protocol, has a one-line ``help`` and adds its arguments to a parser."""
    import argparse

    check_shape(cls, "commands", "M0")
    parser = argparse.ArgumentParser(prog=f"vcpp {cls.name}")
    command = cls()
    command.add_arguments(parser)
    if not cls.help or not parser.format_help():
        _fail("M1", cls, "a command needs a one-line help")
    return command
