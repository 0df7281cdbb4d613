"""The child process that reads a checked COLMAP model with pycolmap (run by path, with only
pycolmap and numpy imported: ~1 s instead of the ~6 s the plugin's imports take under load)."""

from __future__ import annotations

import sys

import numpy as np
import pycolmap


def model_arrays(reconstruction: pycolmap.Reconstruction) -> dict[str, np.ndarray]:
    """What the scores need, registered images sorted by name (SparseModel's fields), and
    every camera as pycolmap read it (for the parent to check again)."""
    images = sorted((im for im in reconstruction.images.values() if im.has_pose), key=lambda im: im.name)
    rotations = np.array([im.cam_from_world().rotation.matrix().T for im in images]).reshape(-1, 3, 3)
    points = list(reconstruction.points3D.values())
    cameras = list(reconstruction.cameras.items())
    width = max((len(c.params) for _, c in cameras), default=0)
    return {
        "names": np.array([im.name for im in images], dtype=str),
        "centres_m": np.array([im.projection_center() for im in images], float).reshape(-1, 3),
        "rotations": rotations,
        "points_m": np.array([p.xyz for p in points], float).reshape(-1, 3),
        "track_lengths": np.array([p.track.length() for p in points], int),
        "reprojection_px": np.array(reconstruction.compute_mean_reprojection_error()
                                    if points else np.nan),
        "camera_ids": np.array([k for k, _ in cameras], int),
        "camera_models": np.array([int(c.model) for _, c in cameras], int),
        "camera_sizes": np.array([(c.width, c.height) for _, c in cameras], int).reshape(-1, 2),
        "camera_params": np.array([list(c.params) + [np.nan] * (width - len(c.params))
                                   for _, c in cameras], float).reshape(len(cameras), width),
    }


def main(model_dir: str, fmt: str, out: str) -> int:
    reconstruction = pycolmap.Reconstruction()
    try:
        (reconstruction.read_binary if fmt == "bin" else reconstruction.read_text)(model_dir)
        arrays = model_arrays(reconstruction)
    except Exception as exc:  # pycolmap raises bare RuntimeError/ValueError from C++
        said = [line for line in str(exc).splitlines() if line.strip()]
        print(f"error: {type(exc).__name__}: {said[-1] if said else 'no message'}", file=sys.stderr)
        return 2
    np.savez(out, **arrays)
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:4]))
