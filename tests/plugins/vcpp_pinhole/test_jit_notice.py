"""The first run compiles the kernels into numba's cache and says so in one line; the next is silent."""

import os
import subprocess
import sys

import pytest

RUN = """
import math, numpy as np, trimesh
from vcpp.model.camera import Camera
from vcpp.model.patches import Patches
from vcpp.model.scene import Scene
from vcpp.model.viewpoints import Viewpoints
from vcpp.progress import Progress
from vcpp.stages import StageContext, visibility_matrix
from vcpp.testing import instantiate
from vcpp_pinhole.pinhole import PinholeVisibility
box = trimesh.creation.box(extents=[4.0, 4.0, 4.0])
patches = Patches(triangles_m=box.triangles, normals=box.face_normals, part=np.zeros(len(box.faces), int))
camera = Camera.from_fov(width_px=640, height_px=480, hfov_deg=70.0, depth_min_m=1.0, depth_max_m=30.0,
                         max_incidence_rad=math.radians(80.0))
vps = Viewpoints.looking(np.array([[10.0, 0.0, 0.0]]), np.array([[-1.0, 0.0, 0.0]]))
vis = visibility_matrix(instantiate(PinholeVisibility), Scene(targets=(box,), obstacles=(), ground_z_m=None), patches,
                                             camera, vps, StageContext(mission_dir=".", rng=None, progress=Progress(True)))
print(vis.nnz)
"""


@pytest.mark.slow
def test_first_run_compiles_with_a_notice_and_the_second_loads_the_cache(tmp_path):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "numba"))
    first, second = (subprocess.run([sys.executable, "-c", RUN], env=env, capture_output=True, text=True, check=True)
                     for _ in range(2))
    assert first.stdout.split() == second.stdout.split() == ["2"]  # the two triangles of the facing side
    notices = [line for line in first.stderr.splitlines() if "visibility: compiling kernels" in line]
    assert len(notices) == 1 and str(tmp_path / "numba") in notices[0]
    assert "compiling" not in second.stderr
    assert any(name.endswith(".nbi") for _, _, files in os.walk(tmp_path / "numba") for name in files)
