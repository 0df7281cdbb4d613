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


@pytest.fixture
def text_dir(model_dir, tmp_path) -> Path:
    """The binary model rewritten by pycolmap as text (with rigs.txt and frames.txt)."""
    rec = pycolmap.Reconstruction()
    rec.read_binary(model_dir)
    (tmp_path / "t").mkdir()
    rec.write_text(tmp_path / "t")
    return tmp_path / "t"


def edit(path: Path, change) -> None:
    path.write_text("\n".join(change(path.read_text().splitlines())) + "\n")


def test_the_text_model_reads_back_as_the_binary_one(model_dir, text_dir):
    assert {p.name for p in text_dir.iterdir()} == {"cameras.txt", "images.txt", "points3D.txt",
                                                    "rigs.txt", "frames.txt"}
    (binary,), (text,) = read_models(model_dir), read_models(text_dir)
    assert binary.names == text.names and np.allclose(binary.centres_m, text.centres_m)
    assert np.allclose(binary.points_m, text.points_m)


@pytest.mark.parametrize("name, change, message", [
    ("images.txt", lambda lines: lines[:-2], r"images.txt: declares 8 images, holds 7 \(truncated\?\)"),
    ("points3D.txt", lambda lines: lines[:-1], r"points3D.txt: declares \d+ points, holds \d+"),
    ("cameras.txt", lambda lines: lines + ["2" + lines[-1][1:]], "cameras.txt: declares 1 cameras, holds 2"),
    ("cameras.txt", lambda lines: [l for l in lines if not l.startswith("# Number")] + lines[-1:],
     r"cameras.txt: line \d+: camera id 1 is defined twice"),
    ("cameras.txt", lambda lines: lines[:-1] + [lines[-1].replace(" 400 300 ", " 0 300 ")],
     r"cameras.txt: line \d+: image size 0 x 300 px is not plausible"),
    ("points3D.txt", lambda lines: lines[:-1] + [lines[-1] + " 8 99999"],
     r"points3D.txt: line \d+: point \d+ is seen as keypoint 99999 of image 8"),
    ("points3D.txt", lambda lines: lines[:2] + lines[4:], "images.txt: keypoints refer to 1 3-D points"),
    ("frames.txt", lambda lines: lines[:-1], "frames.txt: declares 8 frames, holds 7"),
    ("frames.txt", lambda lines: [l for l in lines if not l.startswith("# Number")][:-1],
     r"frames.txt: 1 images are in no frame \(e.g. image 8"),
    ("rigs.txt", lambda lines: lines[:-1] + [lines[-1] + " CAMERA 2"], r"rigs.txt: line \d+: expected RIG_ID"),
    ("images.txt", lambda lines: lines[:4] + [lines[4].replace(" 1 vp", " 7 vp")] + lines[5:],
     "images.txt: image 1 uses camera 7"),
])
def test_a_damaged_text_model_is_refused_naming_the_file_and_the_problem(text_dir, name, change, message):
    edit(text_dir / name, change)
    with pytest.raises(InputFileError, match=message):
        read_models(text_dir)


def test_a_text_file_cut_mid_line_is_refused(text_dir):
    path = text_dir / "cameras.txt"
    path.write_bytes(path.read_bytes()[:-5])  # "... 200 150\n" -> "... 200 1": a camera read wrong
    with pytest.raises(InputFileError, match="cameras.txt: ends mid-line"):
        read_models(text_dir)
