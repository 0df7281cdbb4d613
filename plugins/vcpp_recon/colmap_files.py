"""Checking a COLMAP binary model's files before pycolmap reads them: every count against the
bytes it claims, and every camera's parameters (known model, positive focal length, principal
point inside the image); the text layout is checked in colmap_text_files.

pycolmap trusts the counts in a file: a 0-byte points3D.bin made it allocate past 16 GB, a
truncated frames.bin looped forever, a truncated cameras.bin was read with fx = 0 (issue 18).
The binary walk below reads only the record headers (counts, ids, names) and skips the
payloads; the layouts are COLMAP's ``reconstruction_io_binary.cc``."""

from __future__ import annotations

import math
import struct
from dataclasses import dataclass, field
from pathlib import Path

import pycolmap

from vcpp.errors import InputFileError

MAX_IMAGE_SIDE_PX = 1_000_000
CAMERA_SENSOR = int(pycolmap.SensorType.CAMERA)


def _camera_models() -> dict[int, tuple[str, int, tuple[int, ...], tuple[int, ...]]]:
    """model id -> (name, number of params, focal length indices, principal point indices)."""
    table = {}
    for name, model in pycolmap.CameraModelId.__members__.items():
        if name == "INVALID":
            continue
        cam = pycolmap.Camera.create_from_model_id(1, model, 1.0, 2, 2)
        table[int(model)] = (name, len(cam.params), tuple(cam.focal_length_idxs()),
                             tuple(cam.principal_point_idxs()))
    return table


CAMERA_MODELS = _camera_models()
MODEL_IDS = {name: k for k, (name, *_) in CAMERA_MODELS.items()}


@dataclass
class Counts:
    """What a model's files declare, for the checks across files."""

    cameras: set[int] = field(default_factory=set)
    images: set[int] = field(default_factory=set)
    image_cameras: dict[int, int] = field(default_factory=dict)
    framed_images: set[int] | None = None
    """Images the frames file holds (None: the model has no rigs/frames, COLMAP 3.8's layout)."""


def check_camera(where: str, model_id: int, width: int, height: int, params) -> None:
    """One camera: known model, the right number of finite params, a positive focal length,
    the principal point inside the image."""
    if model_id not in CAMERA_MODELS:
        raise InputFileError(f"{where}: unknown camera model {model_id}")
    name, n, focal, principal = CAMERA_MODELS[model_id]
    if not (0 < width <= MAX_IMAGE_SIDE_PX and 0 < height <= MAX_IMAGE_SIDE_PX):
        raise InputFileError(f"{where}: image size {width} x {height} px is not plausible")
    if len(params) != n:
        raise InputFileError(f"{where}: {name} needs {n} parameters, got {len(params)}")
    if not all(math.isfinite(p) for p in params):
        raise InputFileError(f"{where}: non-finite camera parameter in {list(params)}")
    if not all(params[i] > 0 for i in focal):
        raise InputFileError(f"{where}: focal length must be positive, got "
                             f"{[params[i] for i in focal]}")
    if principal:
        cx, cy = params[principal[0]], params[principal[1]]
        if not (0 <= cx <= width and 0 <= cy <= height):
            raise InputFileError(f"{where}: principal point ({cx:g}, {cy:g}) lies outside the "
                                 f"{width} x {height} px image")


def check_binary(folder: Path) -> Counts:
    """Walk cameras.bin, images.bin, points3D.bin (and rigs.bin / frames.bin when present)."""
    counts = Counts()
    rigs, frames = folder / "rigs.bin", folder / "frames.bin"
    if rigs.is_file() != frames.is_file():
        raise InputFileError(f"{folder}: rigs.bin and frames.bin come together (one is missing)")
    if rigs.is_file():
        _walk(rigs, _rig, 8)
        counts.framed_images = set()
        _walk(frames, lambda r: _frame(r, counts.framed_images), 68)
    _walk(folder / "cameras.bin", lambda r: counts.cameras.add(_camera(r)), 48)
    _walk(folder / "images.bin", lambda r: _image(r, counts), 73)
    _walk(folder / "points3D.bin", _point, 51)
    cross_check(folder / "images.bin", counts)
    return counts


class _Reader:
    """Bounds-checked little-endian reads from one file's bytes."""

    def __init__(self, path: Path):
        self.path, self.data, self.at = path, path.read_bytes(), 0

    def take(self, fmt: str) -> tuple:
        size = struct.calcsize(fmt)
        if self.at + size > len(self.data):
            raise InputFileError(f"{self.path}: truncated ({len(self.data)} bytes, a record "
                                 f"runs past the end at byte {self.at})")
        values = struct.unpack_from(fmt, self.data, self.at)
        self.at += size
        return values

    def skip(self, count: int, item_bytes: int) -> None:
        if count < 0 or self.at + count * item_bytes > len(self.data):
            raise InputFileError(f"{self.path}: truncated (declares {count} items of "
                                 f"{item_bytes} bytes at byte {self.at}, file has {len(self.data)})")
        self.at += count * item_bytes

    def name(self) -> str:
        end = self.data.find(b"\0", self.at)
        if end < 0:
            raise InputFileError(f"{self.path}: truncated (an image name has no end)")
        raw, self.at = self.data[self.at:end], end + 1
        try:
            return raw.decode("utf-8")
        except UnicodeDecodeError:
            raise InputFileError(f"{self.path}: image name at byte {end - len(raw)} is not UTF-8") from None


def _walk(path: Path, record, min_record_bytes: int) -> None:
    r = _Reader(path)
    (count,) = r.take("<Q")
    if count * min_record_bytes > len(r.data):
        raise InputFileError(f"{path}: truncated or corrupt ({count} records declared, its "
                             f"{len(r.data)} bytes hold at most {len(r.data) // min_record_bytes})")
    for _ in range(count):
        record(r)
    if r.at != len(r.data):
        raise InputFileError(f"{path}: {len(r.data) - r.at} bytes after the {count} records it declares")


def _camera(r: _Reader) -> int:
    camera_id, model_id, width, height = r.take("<IiQQ")
    if model_id not in CAMERA_MODELS:
        raise InputFileError(f"{r.path}: camera {camera_id} has unknown model id {model_id}")
    params = r.take(f"<{CAMERA_MODELS[model_id][1]}d")
    check_camera(f"{r.path}: camera {camera_id}", model_id, width, height, params)
    return camera_id


def _image(r: _Reader, counts: Counts) -> None:
    image_id, *pose, camera_id = r.take("<I7dI")
    check_pose(r.path, f"image {image_id}", pose)
    r.name()
    (points2d,) = r.take("<Q")
    r.skip(points2d, 24)
    counts.images.add(image_id)
    counts.image_cameras[image_id] = camera_id


def _point(r: _Reader) -> None:
    point_id, x, y, z = r.take("<Q3d")
    r.skip(1, 3 + 8)  # colour, error
    (track,) = r.take("<Q")
    if not all(math.isfinite(v) for v in (x, y, z)):
        raise InputFileError(f"{r.path}: point {point_id} has a non-finite position")
    r.skip(track, 8)


def _rig(r: _Reader) -> None:
    _, sensors = r.take("<II")
    if sensors:
        r.take("<iI")
    for _ in range(max(sensors - 1, 0)):
        _, _, has_pose = r.take("<iIB")
        if has_pose:
            r.skip(7, 8)


def _frame(r: _Reader, framed_images: set[int]) -> None:
    frame_id, _, *pose = r.take("<II7d")
    check_pose(r.path, f"frame {frame_id}", pose)
    (data_ids,) = r.take("<I")
    for _ in range(data_ids):
        sensor_type, _, data_id = r.take("<iIQ")
        if sensor_type == CAMERA_SENSOR:
            framed_images.add(data_id)


def check_pose(path: Path, what: str, pose) -> None:
    if not all(math.isfinite(v) for v in pose) or sum(q * q for q in pose[:4]) < 1e-12:
        raise InputFileError(f"{path}: {what} has an invalid pose (quaternion {list(pose[:4])})")


def cross_check(images_path: Path, counts: Counts) -> None:
    """Every image's camera is defined; with frames, every image is in a frame (pycolmap 4
    stops on an image without one)."""
    for image_id, camera_id in counts.image_cameras.items():
        if camera_id not in counts.cameras:
            raise InputFileError(f"{images_path}: image {image_id} uses camera {camera_id}, "
                                 f"which cameras.* does not define")
    if counts.framed_images is not None:
        unframed = counts.images - counts.framed_images
        if unframed:
            raise InputFileError(f"{images_path.with_stem('frames')}: {len(unframed)} images are "
                                 f"in no frame (e.g. image {min(unframed)}; truncated?)")
