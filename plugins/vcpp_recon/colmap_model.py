"""COLMAP sparse models: find them, read them safely (text or binary), pull out cameras and points."""

from __future__ import annotations

import os
import resource
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pycolmap

from vcpp.errors import InputFileError
from vcpp_recon.colmap_files import check_binary, check_camera
from vcpp_recon.colmap_text_files import check_text
from vcpp_recon.colmap_read_child import model_arrays

CHILD = Path(__file__).with_name("colmap_read_child.py")

MODEL_FILES = ("cameras", "images", "points3D")


@dataclass(frozen=True, kw_only=True, eq=False)
class SparseModel:
    """One reconstruction in its own frame.

    names       : (n,) image names (registered images only)
    centres_m   : (n, 3) camera centres
    rotations   : (n, 3, 3) camera-to-world rotations (OpenCV axes, as COLMAP uses)
    points_m    : (k, 3) sparse points
    track_lengths : (k,) int observations per point
    """

    names: tuple[str, ...]
    centres_m: np.ndarray
    rotations: np.ndarray
    points_m: np.ndarray
    track_lengths: np.ndarray
    mean_reprojection_error_px: float

    @staticmethod
    def of(reconstruction: pycolmap.Reconstruction) -> "SparseModel":
        return SparseModel.from_arrays(model_arrays(reconstruction))

    @staticmethod
    def from_arrays(a) -> "SparseModel":
        return SparseModel(names=tuple(str(n) for n in a["names"]), centres_m=a["centres_m"],
                           rotations=a["rotations"], points_m=a["points_m"],
                           track_lengths=a["track_lengths"],
                           mean_reprojection_error_px=float(a["reprojection_px"]))


LAYOUTS = (".", "sparse/0", "0", "sparse", "reconstruction", "reconstruction/0",
           "reconstruction/sparse/0")
"""Where a model sits under the folder given: itself, COLMAP's mapper output, kapture's
``reconstruction/`` (kapture_export_colmap), and that with COLMAP's numbering."""
READ_TIMEOUT_S = 10.0
READ_TIMEOUT_S_PER_MB = 0.2
READ_MEMORY_BYTES = 1 << 30
READ_MEMORY_PER_FILE_BYTE = 16
"""pycolmap reads in a child process held to READ_MEMORY_BYTES of address space (a bare
Python with pycolmap takes ~0.4 GB of it) plus 16 bytes per byte of model files, and to
READ_TIMEOUT_S plus 0.2 s per MB."""


def find_model_dir(path: Path) -> Path:
    """The folder holding the model: ``path`` itself or one of LAYOUTS under it."""
    path = Path(path)
    if not path.is_dir():
        raise InputFileError(f"{path}: COLMAP model folder not found")
    for candidate in LAYOUTS:
        if _format(path / candidate) is not None:
            return path / candidate if candidate != "." else path
    present = sorted(p.name for p in path.iterdir())[:8]
    missing = [f"{n}.txt|.bin" for n in MODEL_FILES
               if not ((path / f"{n}.txt").is_file() or (path / f"{n}.bin").is_file())]
    raise InputFileError(
        f"{path}: not a COLMAP model (missing {', '.join(missing) or 'a complete file set'}; "
        f"found: {', '.join(present) or 'nothing'}; also looked in {', '.join(LAYOUTS[1:])})")


def read_models(path: Path) -> list[SparseModel]:
    """Every model of a COLMAP project, largest first: ``path`` itself when it holds one, else
    the numbered sub-models COLMAP's mapper writes (``sparse/0``, ``sparse/1``, ... or ``0``, ``1``)."""
    path = Path(path)
    for parent in (path / "sparse", path / "reconstruction", path):
        subs = sorted((p for p in parent.glob("[0-9]*") if p.is_dir() and _format(p)),
                      key=lambda p: int(p.name) if p.name.isdigit() else 0)
        if subs and _format(path) is None:
            models = [read_model(p) for p in subs]
            return sorted(models, key=lambda m: len(m.names), reverse=True)
    return [read_model(path)]


def read_model(path: Path) -> SparseModel:
    """A COLMAP model from a folder of cameras/images/points3D as .txt or .bin: its files are
    checked first (colmap_files, colmap_text_files), then pycolmap reads it in a child process bounded in time
    and memory. Any problem is an InputFileError naming the file."""
    model_dir = find_model_dir(path)
    fmt = _format(model_dir)
    counts = check_binary(model_dir) if fmt == "bin" else check_text(model_dir)
    if not counts.images:
        raise InputFileError(f"{model_dir}: the COLMAP model has no registered images")
    files = [model_dir / f"{n}.{fmt}" for n in (*MODEL_FILES, "rigs", "frames")]
    size = sum(f.stat().st_size for f in files if f.is_file())
    with tempfile.TemporaryDirectory(prefix="vcpp_model_") as tmp:
        out = Path(tmp) / "model.npz"
        _bounded_read(model_dir, fmt, out, size)
        with np.load(out, allow_pickle=False) as z:
            arrays = {k: z[k] for k in z.files}
    for k, camera_id in enumerate(arrays["camera_ids"]):  # as pycolmap read them, again
        params = arrays["camera_params"][k]
        width, height = arrays["camera_sizes"][k]
        check_camera(f"{model_dir}/cameras.{fmt}: camera {camera_id}", int(arrays["camera_models"][k]),
                     int(width), int(height), list(params[~np.isnan(params)]))
    model = SparseModel.from_arrays(arrays)
    if not model.names:
        raise InputFileError(f"{model_dir}: the COLMAP model has no registered images")
    return model


def _bounded_read(model_dir: Path, fmt: str, out: Path, size_bytes: int) -> None:
    memory = READ_MEMORY_BYTES + READ_MEMORY_PER_FILE_BYTE * size_bytes
    timeout_s = READ_TIMEOUT_S + READ_TIMEOUT_S_PER_MB * size_bytes / 1e6

    def limits() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (memory, memory))

    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}
    try:
        done = subprocess.run([sys.executable, "-P", str(CHILD), str(model_dir), fmt, str(out)],
                              capture_output=True, text=True, timeout=timeout_s,
                              preexec_fn=limits, env=env)
    except subprocess.TimeoutExpired:
        raise InputFileError(f"{model_dir}: reading the COLMAP model took over {timeout_s:.0f} s") from None
    if done.returncode != 0:
        said = [line for line in done.stderr.strip().splitlines() if line.strip()]
        last = said[-1] if said else f"exit {done.returncode}"
        if "MemoryError" in done.stderr or "bad_alloc" in done.stderr:
            last = f"needs over {memory / 2**30:.1f} GB to read ({last})"
        elif done.returncode < 0:
            last = (f"pycolmap stopped on signal {-done.returncode}: a corrupt file, or over "
                    f"{memory / 2**30:.1f} GB needed")
        raise InputFileError(f"{model_dir}: unreadable COLMAP model ({last.removeprefix('error: ')})")


def _format(folder: Path) -> str | None:
    for ext in ("bin", "txt"):
        if all((folder / f"{n}.{ext}").is_file() for n in MODEL_FILES):
            return ext
    return None
