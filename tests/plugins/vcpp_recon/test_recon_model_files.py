"""A COLMAP model's files are checked before pycolmap reads them: broken files are one clear
error naming the file, never a hang, a memory blow-up or a camera read as fx = 0."""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
import pycolmap
import pytest
from scipy.spatial.transform import Rotation

from vcpp.errors import InputFileError
from vcpp_recon import colmap_model
from vcpp_recon.align import Similarity
from vcpp_recon.colmap_model import read_models
from vcpp_recon.plan_input import load_plan

FRAME = Similarity(scale=0.5, rotation=Rotation.from_euler("z", 30, degrees=True).as_matrix(),
                   translation_m=np.array([1.0, 2.0, 3.0]))


@pytest.fixture
def model_dir(ring_plan, tmp_path, synthetic_model) -> Path:
    rec = synthetic_model(load_plan(ring_plan), np.arange(8), FRAME, n_points=300)
    (tmp_path / "m").mkdir()
    rec.write_binary(tmp_path / "m")
    return tmp_path / "m"


def test_the_written_model_reads_back(model_dir):
    assert {p.name for p in model_dir.iterdir()} == {"cameras.bin", "images.bin", "points3D.bin",
                                                     "rigs.bin", "frames.bin"}
    (model,) = read_models(model_dir)
    assert len(model.names) == 8 and len(model.points_m) > 100


def test_an_empty_points3d_bin_is_refused_at_once(model_dir):
    (model_dir / "points3D.bin").write_bytes(b"")
    with pytest.raises(InputFileError, match=r"points3D.bin: truncated \(0 bytes"):
        read_models(model_dir)


@pytest.mark.parametrize("name", ["cameras.bin", "rigs.bin", "frames.bin", "images.bin"])
def test_a_truncated_file_is_refused_naming_it(model_dir, name):
    path = model_dir / name
    path.write_bytes(path.read_bytes()[:-5])
    with pytest.raises(InputFileError, match=rf"{name}: truncated"):
        read_models(model_dir)


def camera_bytes(fx: float, cx: float, model_id: int = 1) -> bytes:
    """cameras.bin with one PINHOLE camera 400 x 300."""
    return struct.pack("<QIiQQ4d", 1, 1, model_id, 400, 300, fx, fx, cx, 150.0)


@pytest.mark.parametrize("fx, cx, model_id, message", [
    (0.0, 200.0, 1, "focal length must be positive"),
    (-280.0, 200.0, 1, "focal length must be positive"),
    (float("nan"), 200.0, 1, "non-finite camera parameter"),
    (280.0, 900.0, 1, r"principal point \(900, 150\) lies outside the 400 x 300 px image"),
    (280.0, 200.0, 77, "unknown model id 77"),
])
def test_impossible_cameras_are_refused(model_dir, fx, cx, model_id, message):
    (model_dir / "cameras.bin").write_bytes(camera_bytes(fx, cx, model_id))
    with pytest.raises(InputFileError, match=rf"cameras.bin: camera 1.*{message}"):
        read_models(model_dir)


def test_a_text_camera_with_zero_focal_length_is_refused(model_dir, tmp_path):
    rec = pycolmap.Reconstruction()
    rec.read_binary(model_dir)
    (tmp_path / "t").mkdir()
    rec.write_text(tmp_path / "t")
    text = (tmp_path / "t" / "cameras.txt").read_text().splitlines()
    line = text[-1].split()
    (tmp_path / "t" / "cameras.txt").write_text("\n".join(text[:-1] + [" ".join(line[:4] + ["0"] + line[5:])]) + "\n")
    with pytest.raises(InputFileError, match=r"cameras.txt: line \d+: focal length must be positive"):
        read_models(tmp_path / "t")
    (tmp_path / "t" / "cameras.txt").write_text(" ".join(["1", "PINHOLEX", *line[2:]]) + "\n")
    with pytest.raises(InputFileError, match="cameras.txt: line 1: expected CAMERA_ID MODEL"):
        read_models(tmp_path / "t")


def test_an_image_of_an_undefined_camera_is_refused(model_dir):
    (model_dir / "cameras.bin").write_bytes(struct.pack("<QIiQQ4d", 1, 9, 1, 400, 300, 280.0, 280.0, 200.0, 150.0))
    with pytest.raises(InputFileError, match="images.bin: image 1 uses camera 1, which cameras.* does not define"):
        read_models(model_dir)


def test_reading_is_bounded_in_time(model_dir, monkeypatch):
    monkeypatch.setattr(colmap_model, "READ_TIMEOUT_S", 0.001)
    monkeypatch.setattr(colmap_model, "READ_TIMEOUT_S_PER_MB", 0.0)
    with pytest.raises(InputFileError, match=r"m: reading the COLMAP model took over 0 s"):
        read_models(model_dir)


def test_reading_is_bounded_in_memory(model_dir, monkeypatch):
    monkeypatch.setattr(colmap_model, "READ_MEMORY_BYTES", 64 << 20)  # below a bare pycolmap import
    with pytest.raises(InputFileError, match="m: unreadable COLMAP model"):
        read_models(model_dir)
