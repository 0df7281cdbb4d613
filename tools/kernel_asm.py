"""The machine code numba makes for the pinhole scan kernel, as a digest: equal digests mean a
refactor of the kernels' source changed no instruction (so no speed can be lost or gained).

Usage (once per tree, then compare the digests; it compiles afresh in a temporary cache):
    PYTHONPATH=OLD:OLD/plugins python tools/kernel_asm.py
    python tools/kernel_asm.py
"""

from __future__ import annotations

import atexit
import hashlib
import os
import re
import shutil
import tempfile

os.environ["NUMBA_CACHE_DIR"] = tempfile.mkdtemp(prefix="kernel_asm_")  # cached code cannot be inspected
atexit.register(shutil.rmtree, os.environ["NUMBA_CACHE_DIR"], True)

import numpy as np  # noqa: E402

import vcpp_pinhole.frustum_jit as fj  # noqa: E402
from vcpp.model.camera import Camera  # noqa: E402


def scan_asm() -> str:
    """``_scan``'s assembly (with ``_group_mask`` and ``_block_mask`` inlined), addresses masked."""
    camera = Camera(width_px=3000, height_px=2000, fx_px=2000.0, fy_px=2000.0, cx_px=1500.0, cy_px=1000.0,
                    depth_min_m=1.0, depth_max_m=30.0, max_incidence_rad=1.3)
    rng = np.random.default_rng(0)
    points = rng.normal(size=(400, 3))
    blocks = fj.PointBlocks(5.0 * points, points / np.linalg.norm(points, axis=1, keepdims=True))
    blocks.scan(camera, 20.0 * rng.normal(size=(20, 3)), np.repeat(np.eye(3)[None], 20, axis=0))
    return "".join(re.sub(r"0x[0-9a-f]+", "ADDR", asm) for asm in fj._scan.inspect_asm().values())


if __name__ == "__main__":
    asm = scan_asm()
    print(f"{fj.__file__}: {len(asm.splitlines())} lines, sha256 {hashlib.sha256(asm.encode()).hexdigest()[:16]}")
