"""A tiny arm cell and cycle built without a mission: for conformance checks, tests and examples."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from vcpp.model.viewpoints import Viewpoints
from vcpp.options import parse_options
from vcpp.stages import Selection, StageContext


def demo_route(platform_options: dict | None = None, seed: int = 0):
    """(platform, scene, candidates, route): a 0.3 x 0.4 x 0.25 m box on the default table, four
    views (top, front, two sides) visited in the order the platform chooses."""
    from .platform import ArmPlatform
    from .target import ArmCellTarget

    ctx = StageContext(mission_dir=Path.cwd(), rng=np.random.default_rng(seed))
    target = ArmCellTarget(parse_options(ArmCellTarget.Options, {"size_m": [0.3, 0.4, 0.25]}, "target"))
    scene = target.build(ctx)
    centre = scene.target.bounds.mean(axis=0)
    dirs = np.array([[0.3, 0.0, -1.0], [1.0, 0.0, -0.6], [0.4, 1.0, -0.6], [0.4, -1.0, -0.6]])
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    cands = Viewpoints.looking(centre - 0.6 * dirs, dirs)
    platform = ArmPlatform(parse_options(ArmPlatform.Options, platform_options or {"tool_rpy_deg": [0, -30, 0]}, "platform"))
    cands = platform.realise(scene, cands, ctx)  # the kept views, rolled as the arm holds them
    travel = platform.travel_model(scene, cands, ctx)
    sel = Selection(chosen=np.arange(len(cands)), status="heuristic")
    return platform, scene, cands, platform.route(scene, cands, sel, travel, ctx)


def write_demo_plan(folder: Path, rate_hz: float = 100.0) -> Path:
    """The demo cycle's trajectory files and cell in ``folder``."""
    from .export import write_trajectory_files

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    route = demo_route()[3]
    write_trajectory_files(route, folder, rate_hz, 20.0)
    return folder
