"""What a plan view shows, read from a plan folder: target, obstacles, patches by coverage count,
camera frustums in visiting order, the path split into sorties at home, and summary figures."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import trimesh

from vcpp.errors import InputFileError
from vcpp.planfile import read_plan_dir

CLASSES = (("uncovered (seen 0 times)", "#d62728"), ("seen, fewer than gamma times", "#ff7f0e"),
           ("covered (gamma times)", "#98df8a"), ("covered more than gamma times", "#2ca02c"))
"""Coverage classes of a patch (label, colour); uncovered is red so it stands out."""

FRUSTUM_SHARE = 0.08
"""Frustums are drawn to this share of the scene's diagonal (clipped to the camera's depth range)."""


@dataclass(frozen=True, kw_only=True, eq=False)
class Layers:
    """Geometry of one plan view, in the plan's local ENU metres."""

    targets: trimesh.Trimesh
    obstacles: trimesh.Trimesh | None
    patches_m: np.ndarray          # (p, 3, 3)
    patch_class: np.ndarray        # (p,) index into CLASSES
    frustums_m: np.ndarray         # (n, 5, 3): centre then 4 image corners, visiting order
    positions_m: np.ndarray        # (n, 3) camera centres, visiting order
    paths_m: tuple[np.ndarray, ...]  # one polyline per sortie (or the arm's tool path)
    path_names: tuple[str, ...]    # "sortie 2", "vehicle 1 sortie 1", "tool path"
    homes_m: np.ndarray            # (h, 3) take-off points (one per vehicle of a fleet)
    summary: dict[str, Any]


def coverage_class(counts: np.ndarray, multiplicity: int) -> np.ndarray:
    """0 uncovered, 1 seen < gamma, 2 seen exactly gamma, 3 more (CLASSES order)."""
    counts = np.asarray(counts)
    return np.select([counts == 0, counts < multiplicity, counts == multiplicity], [0, 1, 2], 3)


def read_layers(plan_dir: Path) -> Layers:
    """Everything the view draws, from plan.json and the scene files beside it."""
    record = read_plan_dir(plan_dir)
    raw = record.raw
    counts = np.asarray(raw.get("coverage", {}).get("per_patch_count", []), int)
    if len(counts) != len(record.patches.triangles_m):
        raise InputFileError(f"{plan_dir}: plan.json has {len(counts)} patch counts but the scene "
                             f"has {len(record.patches.triangles_m)} patches")
    gamma = int(record.requirement.multiplicity)
    targets = trimesh.util.concatenate(list(record.scene.targets))
    obstacles = trimesh.util.concatenate(list(record.scene.obstacles)) if record.scene.obstacles else None
    route = raw.get("route", {})
    home = np.asarray(route["home_m"], float) if route.get("home_m") is not None else None
    platform = str(raw.get("stages", {}).get("platform", {}).get("name", ""))
    fleet = raw.get("platform", {}).get("fleet") if isinstance(raw.get("platform"), dict) else None
    if fleet:
        paths, names, homes = fleet_paths(fleet)
    else:
        paths = split_at_home(join_legs(route.get("legs", [])), home)
        label = "tool path" if platform == "arm" else "sortie"
        names = [label if len(paths) == 1 else f"{label} {k + 1}" for k in range(len(paths))]
        homes = np.zeros((0, 3)) if home is None else home[None]
    diagonal = float(np.linalg.norm(np.ptp(targets.bounds, axis=0)))
    cam = record.camera
    depth = float(np.clip(FRUSTUM_SHARE * diagonal, cam.depth_min_m, cam.depth_max_m))
    summary = _summary(raw, counts, gamma, len(paths), platform)
    surface, classes = record.patches.surface, coverage_class(counts, gamma)
    if surface is not None:  # draw the pieces of the target surface each patch stands for
        drawn, classes = surface.triangles_m, classes[surface.patch]
    else:
        drawn = record.patches.triangles_m
    return Layers(targets=targets, obstacles=obstacles, patches_m=drawn,
                  patch_class=classes,
                  frustums_m=frustums(record.viewpoints.positions_m, record.viewpoints.rotations, cam, depth),
                  positions_m=record.viewpoints.positions_m, paths_m=tuple(paths),
                  path_names=tuple(names), homes_m=homes, summary=summary)


def fleet_paths(fleet: dict) -> tuple[list[np.ndarray], list[str], np.ndarray]:
    """A fleet plan's sorties (plan.json platform.fleet): polylines, 'vehicle v sortie k', homes."""
    paths, names, count = [], [], {}
    for sortie in fleet.get("sorties", []):
        v = int(sortie["vehicle"])
        count[v] = count.get(v, 0) + 1
        path = join_legs([{"points_m": leg[0]} for leg in sortie["legs"]])
        if len(path) >= 2:
            paths.append(path)
            names.append(f"vehicle {v} sortie {count[v]}")
    homes = np.array([v["home_m"] for v in fleet.get("vehicles", [])], float).reshape(-1, 3)
    return paths, names, homes


def frustums(positions_m: np.ndarray, rotations: np.ndarray, camera, depth_m: float) -> np.ndarray:
    """(n, 5, 3): each camera centre and its image corners at ``depth_m`` (OpenCV axes)."""
    w, h = camera.width_px, camera.height_px
    corners = np.array([[(u - camera.cx_px) / camera.fx_px, (v - camera.cy_px) / camera.fy_px, 1.0]
                        for u, v in ((0, 0), (w, 0), (w, h), (0, h))]) * depth_m
    world = np.einsum("nij,kj->nki", rotations, corners) + positions_m[:, None, :]
    return np.concatenate([positions_m[:, None, :], world], axis=1)


def join_legs(legs: list[dict]) -> np.ndarray:
    """The legs' polylines as one, without the repeated point where one leg meets the next."""
    pieces = [np.asarray(leg["points_m"], float).reshape(-1, 3) for leg in legs]
    pieces = [p for p in pieces if len(p)]
    if not pieces:
        return np.zeros((0, 3))
    out = [pieces[0]] + [p[1:] if np.allclose(p[0], q[-1]) else p for q, p in zip(pieces, pieces[1:])]
    return np.concatenate(out)


def split_at_home(path_m: np.ndarray, home_m: np.ndarray | None, tol_m: float = 1e-6) -> list[np.ndarray]:
    """One polyline per sortie: the path is cut where it passes through home (both ends kept)."""
    if len(path_m) < 2:
        return []
    if home_m is None:
        return [path_m]
    at_home = np.flatnonzero(np.linalg.norm(path_m - home_m, axis=1) <= tol_m)
    cuts = sorted({0, len(path_m) - 1, *at_home.tolist()})
    parts = [path_m[a:b + 1] for a, b in zip(cuts, cuts[1:]) if b > a]
    return [p for p in parts if len(p) >= 2 and np.ptp(p, axis=0).max() > 0]


def _summary(raw: dict, counts: np.ndarray, gamma: int, n_paths: int, platform: str) -> dict[str, Any]:
    cost, cov = raw.get("cost", {}), raw.get("coverage", {})
    return {
        "mission": raw.get("mission", {}).get("name", ""),
        "viewpoints": len(raw.get("viewpoints", [])),
        "gamma": gamma,
        "covered_ratio": float(cov.get("covered_ratio", float("nan"))),
        "patches": int(len(counts)),
        "uncovered": int((counts == 0).sum()),
        "path_length_m": float(cost.get("path_length_m", float("nan"))),
        "total_s": float(cost.get("total_s", float("nan"))),
        "paths": n_paths,
        "platform": platform,
        "solver": raw.get("stages", {}).get("solver", {}).get("name", ""),
    }


def summary_lines(s: dict[str, Any]) -> list[str]:
    """The summary figures as short lines (page header and --png picture)."""
    paths = "" if s["platform"] == "arm" else f", {s['paths']} sortie{'s' if s['paths'] != 1 else ''}"
    return [f"{s['mission']}: {s['viewpoints']} viewpoints ({s['solver']}, {s['platform']}){paths}",
            f"coverage at gamma={s['gamma']}: {s['covered_ratio']:.2%} of {s['patches']} patches, "
            f"{s['uncovered']} uncovered; path {s['path_length_m']:.1f} m, total {s['total_s']:.1f} s"]
