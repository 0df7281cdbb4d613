"""Writing planned cameras as a COLMAP text model (cameras.txt, images.txt, empty points3D.txt)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from vcpp.atomic import atomic_open
from vcpp.model.camera import Camera
from vcpp.model.viewpoints import Viewpoints


def world_to_camera(viewpoints: Viewpoints) -> tuple[np.ndarray, np.ndarray]:
    """COLMAP's pose convention: (n, 4) quaternions (w, x, y, z, w >= 0) of R_cw = R^T, and
    (n, 3) translations t = -R_cw @ C, so that x_cam = R_cw @ x_world + t."""
    r_cw = np.transpose(viewpoints.rotations, (0, 2, 1))
    xyzw = Rotation.from_matrix(r_cw).as_quat()
    wxyz = np.concatenate([xyzw[:, 3:], xyzw[:, :3]], axis=1)
    wxyz *= np.where(wxyz[:, :1] < 0, -1.0, 1.0)
    t = -np.einsum("nij,nj->ni", r_cw, viewpoints.positions_m)
    return wxyz, t


def model_text(camera: Camera, viewpoints: Viewpoints, names: list[str]) -> dict[str, str]:
    """File name -> contents of the three COLMAP text files (one PINHOLE camera, id 1)."""
    cameras = ("# Camera list with one line of data per camera:\n"
               "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n# Number of cameras: 1\n"
               f"1 PINHOLE {camera.width_px} {camera.height_px} {camera.fx_px!r} {camera.fy_px!r} "
               f"{camera.cx_px!r} {camera.cy_px!r}\n")
    q, t = world_to_camera(viewpoints)
    lines = ["# Image list with two lines of data per image:",
             "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME",
             "#   POINTS2D[] as (X, Y, POINT3D_ID)",
             f"# Number of images: {len(names)}, mean observations per image: 0"]
    for k, (qk, tk, name) in enumerate(zip(q, t, names), start=1):
        values = " ".join(repr(float(v)) for v in (*qk, *tk))
        lines += [f"{k} {values} 1 {name}", ""]
    points = ("# 3D point list with one line of data per point:\n"
              "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n"
              "# Number of points: 0, mean track length: 0\n")
    return {"cameras.txt": cameras, "images.txt": "\n".join(lines) + "\n", "points3D.txt": points}


def write_model_text(camera: Camera, viewpoints: Viewpoints, names: list[str], out_dir: Path) -> list[Path]:
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    for file_name, text in model_text(camera, viewpoints, names).items():
        path = out_dir / file_name
        with atomic_open(path) as fh:
            fh.write(text)
        paths.append(path)
    return paths
