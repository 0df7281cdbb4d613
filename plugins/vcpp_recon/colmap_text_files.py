"""Checking a COLMAP text model before pycolmap reads it, as thoroughly as a binary one: the
counts each file declares against its lines, every line's tokens, ids across files, cameras.

A text file has no byte counts to check, so truncation is found three ways: COLMAP ends every
line with a newline (a file that does not ends mid-line), its ``# Number of ...: N`` header
gives the record count, and every id a record refers to must be defined (a track naming an
image or keypoint that is not there, an image naming a 3-D point that is not there)."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np

from vcpp.errors import InputFileError
from vcpp_recon.colmap_files import MODEL_IDS, Counts, check_camera, check_pose, cross_check

DECLARED = re.compile(r"^#\s*Number of (cameras|images|points|rigs|frames):\s*(\d+)")


def check_text(folder: Path) -> Counts:
    """cameras.txt, images.txt (two lines per image), points3D.txt, and rigs.txt / frames.txt
    when present (pycolmap 4 writes them): a refused model raises InputFileError."""
    counts = Counts()
    rigs, frames = folder / "rigs.txt", folder / "frames.txt"
    if rigs.is_file() != frames.is_file():
        raise InputFileError(f"{folder}: rigs.txt and frames.txt come together (one is missing)")
    rig_ids = _rigs(rigs) if rigs.is_file() else None
    _cameras(folder / "cameras.txt", counts)
    keypoints, referenced = _images(folder / "images.txt", counts)
    points = _points(folder / "points3D.txt", keypoints)
    missing = referenced - points
    if missing:
        raise InputFileError(f"{folder / 'images.txt'}: keypoints refer to {len(missing)} 3-D "
                             f"points points3D.txt does not define (e.g. {min(missing)})")
    if rig_ids is not None:
        counts.framed_images = _frames(frames, rig_ids, counts.images)
    cross_check(folder / "images.txt", counts)
    return counts


def _cameras(path: Path, counts: Counts) -> None:
    for lineno, tokens in _records(path):
        where = f"{path}: line {lineno}"
        if len(tokens) < 4 or tokens[1] not in MODEL_IDS:
            raise InputFileError(f"{where}: expected CAMERA_ID MODEL WIDTH HEIGHT PARAMS, got "
                                 f"{' '.join(tokens[:6])}")
        camera_id, width, height = _integers(where, [tokens[0], tokens[2], tokens[3]])
        params = _numbers(where, tokens[4:])
        check_camera(where, MODEL_IDS[tokens[1]], width, height, params)
        _new_id(where, "camera", camera_id, counts.cameras)


def _images(path: Path, counts: Counts) -> tuple[dict[int, int], set[int]]:
    """-> keypoints per image, the 3-D point ids the keypoints refer to."""
    keypoints, referenced = {}, set()
    for lineno, head, points in _image_records(path):
        where = f"{path}: line {lineno}"
        if len(head) < 10:
            raise InputFileError(f"{where}: expected IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME")
        (image_id,) = _integers(where, head[:1])
        check_pose(path, f"image {image_id}", _numbers(where, head[1:8]))
        (camera_id,) = _integers(where, head[8:9])
        if len(points) % 3:
            raise InputFileError(f"{path}: line {lineno + 1}: keypoints need X Y POINT3D_ID triples")
        triples = _array(f"{path}: line {lineno + 1}", points).reshape(-1, 3)
        ids = triples[:, 2]
        if np.any(ids != np.round(ids)) or np.any(ids < -1):
            raise InputFileError(f"{path}: line {lineno + 1}: a POINT3D_ID is not -1 or an id")
        _new_id(where, "image", image_id, counts.images)
        counts.image_cameras[image_id] = camera_id
        keypoints[image_id] = len(triples)
        referenced.update(int(i) for i in ids[ids >= 0])
    _declared(path, "images", len(keypoints))
    return keypoints, referenced


def _points(path: Path, keypoints: dict[int, int]) -> set[int]:
    """-> the 3-D point ids; every track element names a keypoint of a defined image."""
    found: set[int] = set()
    for lineno, tokens in _records(path):
        where = f"{path}: line {lineno}"
        if len(tokens) < 8 or (len(tokens) - 8) % 2:
            raise InputFileError(f"{where}: expected POINT3D_ID X Y Z R G B ERROR and "
                                 f"(IMAGE_ID, POINT2D_IDX) pairs")
        (point_id,) = _integers(where, tokens[:1])
        _numbers(where, tokens[1:8])
        track = _array(where, tokens[8:]).reshape(-1, 2)
        if np.any(track != np.round(track)):
            raise InputFileError(f"{where}: point {point_id}: a track element is not two ids")
        images, index = track.astype(np.int64).T
        held = np.array([keypoints.get(int(i), 0) for i in images], dtype=np.int64)
        bad = np.flatnonzero((index < 0) | (index >= held))
        if len(bad):
            raise InputFileError(f"{where}: point {point_id} is seen as keypoint {index[bad[0]]} "
                                 f"of image {images[bad[0]]}, which images.txt does not have")
        _new_id(where, "point", point_id, found)
    return found


def _rigs(path: Path) -> set[int]:
    rig_ids: set[int] = set()
    for lineno, tokens in _records(path):
        where = f"{path}: line {lineno}"
        if not _rig_layout_holds(where, tokens):
            raise InputFileError(f"{where}: expected RIG_ID NUM_SENSORS REF_SENSOR_TYPE "
                                 f"REF_SENSOR_ID and per other sensor TYPE ID HAS_POSE [pose]")
        _new_id(where, "rig", _integers(where, tokens[:1])[0], rig_ids)
    return rig_ids


def _rig_layout_holds(where: str, tokens: list[str]) -> bool:
    if len(tokens) < 2:
        return False
    (sensors,) = _integers(where, tokens[1:2])
    at = 2 + 2 * (sensors > 0)
    for _ in range(sensors - 1):
        if at + 3 > len(tokens) or tokens[at + 2] not in ("0", "1"):
            return False
        at += 3 + 7 * (tokens[at + 2] == "1")
    return sensors >= 0 and at == len(tokens)


def _frames(path: Path, rig_ids: set[int], image_ids: set[int]) -> set[int]:
    """-> the images the frames hold."""
    frame_ids: set[int] = set()
    framed: set[int] = set()
    for lineno, tokens in _records(path):
        where = f"{path}: line {lineno}"
        if len(tokens) < 10:
            raise InputFileError(f"{where}: expected FRAME_ID RIG_ID QW QX QY QZ TX TY TZ NUM_DATA_IDS")
        frame_id, rig_id = _integers(where, tokens[:2])
        check_pose(path, f"frame {frame_id}", _numbers(where, tokens[2:9]))
        (data,) = _integers(where, tokens[9:10])
        if data < 0 or len(tokens) != 10 + 3 * data:
            raise InputFileError(f"{where}: frame {frame_id} declares {data} data ids, the line "
                                 f"holds {(len(tokens) - 10) / 3:g}")
        if rig_id not in rig_ids:
            raise InputFileError(f"{where}: frame {frame_id} uses rig {rig_id}, which rigs.txt does not define")
        for sensor, _, data_id in zip(*[iter(tokens[10:])] * 3):
            if sensor == "CAMERA":
                (image_id,) = _integers(where, [data_id])
                if image_id not in image_ids:
                    raise InputFileError(f"{where}: frame {frame_id} holds image {image_id}, "
                                         f"which images.txt does not define")
                framed.add(image_id)
        _new_id(where, "frame", frame_id, frame_ids)
    return framed


def _records(path: Path):
    """(line number, tokens) of the data lines (COLMAP skips blank and '#' lines); at the end,
    their number against the header's."""
    count = 0
    for lineno, line in enumerate(_text(path), start=1):
        if line.strip() and not line.lstrip().startswith("#"):
            count += 1
            yield lineno, line.split()
    _declared(path, None, count)


def _image_records(path: Path):
    """(line number, header tokens, keypoint tokens) per image: as COLMAP reads images.txt,
    the line after a header holds its keypoints, even when blank."""
    lines = _text(path)
    k = 0
    while k < len(lines):
        if lines[k].strip() and not lines[k].lstrip().startswith("#"):
            if k + 1 >= len(lines):
                raise InputFileError(f"{path}: line {k + 1}: image has no keypoint line (truncated?)")
            yield k + 1, lines[k].split(), lines[k + 1].split()
            k += 2
        else:
            k += 1


def _text(path: Path) -> list[str]:
    """The file's lines; it must be UTF-8 and end with a newline, as COLMAP writes it."""
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise InputFileError(f"{path}: cannot be read ({exc.strerror})") from None
    if raw and not raw.endswith(b"\n"):
        raise InputFileError(f"{path}: ends mid-line (truncated? COLMAP ends every line with a newline)")
    try:
        return raw.decode("utf-8").splitlines()
    except UnicodeDecodeError:
        raise InputFileError(f"{path}: not UTF-8 text") from None


def _declared(path: Path, what: str | None, count: int) -> None:
    """The ``# Number of X: N`` header (when the file has one) must match the records."""
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            if not line.startswith("#"):
                return
            found = DECLARED.match(line)
            if found and (what is None or found.group(1) == what):
                if int(found.group(2)) != count:
                    raise InputFileError(f"{path}: declares {found.group(2)} {found.group(1)}, "
                                         f"holds {count} (truncated?)")
                return


def _new_id(where: str, what: str, value: int, seen: set[int]) -> None:
    if value in seen:
        raise InputFileError(f"{where}: {what} id {value} is defined twice")
    seen.add(value)


def _integers(where: str, tokens: list[str]) -> list[int]:
    try:
        return [int(t) for t in tokens]
    except ValueError:
        raise InputFileError(f"{where}: not an integer id in {' '.join(tokens)}") from None


def _numbers(where: str, tokens: list[str]) -> list[float]:
    try:
        values = [float(t) for t in tokens]
    except ValueError:
        raise InputFileError(f"{where}: not a number in {' '.join(tokens[:10])}") from None
    if not all(math.isfinite(v) for v in values):
        raise InputFileError(f"{where}: non-finite number in {' '.join(tokens[:10])}")
    return values


def _array(where: str, tokens: list[str]) -> np.ndarray:
    """Many numbers at once (keypoint lines hold thousands)."""
    try:
        values = np.array(tokens, dtype=np.float64)
    except ValueError:
        raise InputFileError(f"{where}: not a number among the {len(tokens)} values") from None
    if not np.all(np.isfinite(values)):
        raise InputFileError(f"{where}: non-finite number among the {len(tokens)} values")
    return values
