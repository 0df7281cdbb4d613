"""Why a plan does or does not reconstruct, pair by pair: verified SIFT matches between its
rendered views next to what its geometry says they share.

Usage: python tools/recon_pairs.py PLAN_DIR IMAGE_DIR [--side 1024] [--json FILE]
       python tools/recon_pairs.py --format FILE

IMAGE_DIR holds the renders a `recon` check kept (PLAN_DIR/checks/recon/recon_images). The
check's own SIFT extraction and exhaustive matching (pycolmap, its settings for that render
size, seed 0) give the verified inlier matches of every pair; beside them, from plan.json and
scene/patches.npz alone, the patches both views see (centre in both frustums, facing both,
within depth) from directions at most --angle-deg apart (SIFT matches poorly beyond ~30 deg).
Prints both matrices and the components of the graph of pairs with >= --min-inliers matches."""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

import numpy as np
import pycolmap
from scipy.sparse.csgraph import connected_components

from vcpp_recon import sfm
from vcpp_recon.options import ReconOptions
from vcpp_recon.plan_input import load_plan
from vcpp_recon.predict import RenderSettings, scaled_camera


def verified_inliers(plan_dir: Path, image_dir: Path, side_px: int) -> tuple[list[str], np.ndarray]:
    plan = load_plan(plan_dir)
    camera = scaled_camera(plan.camera, RenderSettings(max_image_side_px=side_px))
    names = sorted(p.name for p in image_dir.glob("vp*.png"))
    settings = ReconOptions(max_image_side_px=side_px).sfm_settings(max(camera.width_px, camera.height_px))
    index = {n: k for k, n in enumerate(names)}
    inliers = np.zeros((len(names), len(names)), int)
    with tempfile.TemporaryDirectory() as tmp, sfm.quiet_colmap():
        db = Path(tmp) / "pairs.db"
        sfm._extract(db, image_dir, names, camera, settings)
        sfm._match(db, "exhaustive", settings)
        with pycolmap.Database.open(db) as d:
            ids = {im.image_id: im.name for im in d.read_all_images()}
            pair_ids, geometries = d.read_two_view_geometries()
    for pair_id, g in zip(pair_ids, geometries):
        a, b = (index[ids[i]] for i in pycolmap.pair_id_to_image_pair(pair_id))
        inliers[a, b] = inliers[b, a] = len(g.inlier_matches)
    return names, inliers


def shared_within(plan_dir: Path, angle_deg: float) -> np.ndarray:
    """(n, n) patches both views see from directions at most angle_deg apart (no occlusion
    test: enough for a convex target)."""
    doc = json.loads((plan_dir / "plan.json").read_text())
    with np.load(plan_dir / "scene" / "patches.npz") as z:
        centres, normals = z["centres_m"], z["normals"]
    cam = doc["camera"]
    pos = np.array([v["position_m"] for v in doc["viewpoints"]])
    rot = np.array([v["rotation"] for v in doc["viewpoints"]])
    rays = centres[None] - pos[:, None]
    dist = np.linalg.norm(rays, axis=2)
    unit = rays / dist[..., None]
    local = np.einsum("nkj,nji->nki", rays, rot)
    u = cam["fx_px"] * local[..., 0] / local[..., 2] + cam["cx_px"]
    v = cam["fy_px"] * local[..., 1] / local[..., 2] + cam["cy_px"]
    seen = ((local[..., 2] > 0) & (u >= 0) & (u < cam["width_px"]) & (v >= 0) & (v < cam["height_px"])
            & (np.einsum("nkj,kj->nk", unit, normals) < 0) & (dist < cam["depth_max_m"]))
    n = len(pos)
    shared = np.zeros((n, n), int)
    cos_max = np.cos(np.radians(angle_deg))
    for i in range(n):
        for j in range(i + 1, n):
            close = np.einsum("kj,kj->k", unit[i], unit[j]) >= cos_max
            shared[i, j] = shared[j, i] = int((seen[i] & seen[j] & close).sum())
    return shared


def components(matrix: np.ndarray, at_least: int) -> list[list[int]]:
    _, labels = connected_components(matrix >= at_least, directed=False)
    return [np.flatnonzero(labels == k).tolist() for k in range(labels.max() + 1)]


def show(record: dict) -> str:
    out = []
    for key, title in (("verified_inliers", "verified inlier matches"),
                       ("shared_patches", f"patches both see within {record['angle_deg']:g} deg")):
        m = np.array(record[key])
        out.append(f"{title}:\n      " + " ".join(f"{j:5d}" for j in range(len(m))))
        out += [f"{i:4d}  " + " ".join(f"{x:5d}" for x in row) for i, row in enumerate(m)]
    out.append(f"components of pairs with >= {record['min_inliers']} inliers: "
               f"{components(np.array(record['verified_inliers']), record['min_inliers'])}")
    out.append(f"components of pairs sharing >= 10 patches within {record['angle_deg']:g} deg: "
               f"{components(np.array(record['shared_patches']), 10)}")
    return "\n".join(out)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("plan", type=Path, nargs="?")
    ap.add_argument("images", type=Path, nargs="?")
    ap.add_argument("--side", type=int, default=1024, help="the renders' longer side, px")
    ap.add_argument("--angle-deg", type=float, default=30.0)
    ap.add_argument("--min-inliers", type=int, default=30, help="COLMAP's register_min_inliers")
    ap.add_argument("--json", type=Path)
    ap.add_argument("--format", type=Path, help="print a record written with --json")
    args = ap.parse_args()
    if args.format:
        print(show(json.loads(args.format.read_text())))
        return 0
    if not (args.plan and args.images):
        ap.error("PLAN_DIR and IMAGE_DIR are needed (or --format FILE)")
    names, inliers = verified_inliers(args.plan, args.images, args.side)
    record = {"plan": str(args.plan), "images": names, "side_px": args.side, "angle_deg": args.angle_deg,
              "min_inliers": args.min_inliers, "verified_inliers": inliers.tolist(),
              "shared_patches": shared_within(args.plan, args.angle_deg).tolist()}
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(record))
    print(show(record))
    return 0


if __name__ == "__main__":
    sys.exit(main())
