"""Fuzzing the model reader: every file of a small binary model, and of the same model written
as text, truncated at many offsets and zero-filled. Every case ends within 10 s and 1 GB,
either refused (exit 2 from the CLI) or read back exactly; none is read as a model with a
broken camera."""

from __future__ import annotations

import resource
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from vcpp.errors import InputFileError
from vcpp_recon.colmap_model import read_models
from vcpp_recon.align import Similarity
from vcpp_recon.plan_input import load_plan

FRAME = Similarity(scale=0.5, rotation=np.eye(3), translation_m=np.array([1.0, 2.0, 3.0]))
STEMS = ("cameras", "rigs", "frames", "images", "points3D")
FILES = tuple(f"{s}.bin" for s in STEMS)


def offsets(data: bytes, rng: np.random.Generator, count: int = 6) -> list[int]:
    """The edges of a binary header (count, first record's id/model/size fields) or of a text
    file's first data line and its last line (a cut at a line end drops whole records), the
    middle, the last byte, and a few random offsets."""
    size = len(data)
    if data.startswith(b"#"):  # text: the first data line and the last two line ends
        first = next(k for k, line in enumerate(data.splitlines(keepends=True)) if not line.startswith(b"#"))
        start = sum(len(line) for line in data.splitlines(keepends=True)[:first])
        ends = [k + 1 for k in range(size - 1) if data[k] == 10][-2:]
        fixed = {0, start, start + 1, start + 2, *ends}
    else:
        fixed = {0, 1, 4, 7, 8, 9, 12, 16}
    fixed |= {size - 1, size // 2}
    return sorted({o for o in fixed | set(rng.integers(0, size, count).tolist()) if 0 <= o < size})


def cases(model: Path) -> list[tuple[str, str, int]]:
    """Every file: truncated at offsets(), zero-filled whole and from its middle."""
    rng = np.random.default_rng(0)
    found = []
    for path in sorted(model.iterdir()):
        data = path.read_bytes()
        found += [(path.name, "truncate", o) for o in offsets(data, rng)]
        found += [(path.name, "zero", 0), (path.name, "zero", len(data) // 2)]
    return found


def damage(folder: Path, name: str, how: str, at: int) -> None:
    path = folder / name
    data = path.read_bytes()
    path.write_bytes(data[:at] if how == "truncate" else data[:at] + bytes(len(data) - at))


@pytest.fixture(scope="module")
def small_model(tmp_path_factory, write_plan, ring_views, synthetic_model) -> tuple[Path, Path]:
    """A binary model of six cameras and the points on the roof and the upper walls, and the
    same model as text in ``text/`` beside it."""
    folder = tmp_path_factory.mktemp("fuzz")
    plan_dir = write_plan(folder / "plan", *ring_views)
    rec = synthetic_model(load_plan(plan_dir), np.arange(6), FRAME, n_points=120,
                          point_mask=lambda p: p[:, 2] > 9.0)
    for name, write in (("model", rec.write_binary), ("text", rec.write_text)):
        (folder / name).mkdir()
        write(folder / name)
    return folder / "model", plan_dir


@pytest.mark.parametrize("layout", ["model", "text"])
def test_every_truncated_or_zeroed_file_is_refused_or_read_exactly(small_model, tmp_path, layout):
    model = small_model[0].parent / layout
    assert sorted(p.name for p in model.iterdir()) == sorted(
        f"{s}.{'bin' if layout == 'model' else 'txt'}" for s in STEMS)
    (original,) = read_models(model)
    outcomes, slowest_s = {"refused": 0, "read": 0}, 0.0
    peak_before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    for k, (name, how, at) in enumerate(cases(model)):
        folder = tmp_path / f"case{k}"
        shutil.copytree(model, folder)
        damage(folder, name, how, at)
        start = time.perf_counter()
        try:
            (got,) = read_models(folder)
        except InputFileError as exc:
            assert str(exc).startswith(str(folder)) and "\n" not in str(exc), (name, how, at, exc)
            outcomes["refused"] += 1
        else:  # only a damage that changed nothing may read: then it reads the same model
            assert got.names == original.names and np.array_equal(got.centres_m, original.centres_m), (name, how, at)
            assert np.array_equal(got.points_m, original.points_m), (name, how, at)
            outcomes["read"] += 1
        slowest_s = max(slowest_s, time.perf_counter() - start)
    assert slowest_s < 10.0
    assert outcomes["refused"] >= 60 and outcomes["read"] <= 2, outcomes
    # the pycolmap children ran under a 1 GB address-space limit; their peak resident size too.
    # RUSAGE_CHILDREN is the largest child this worker ever waited for: only a new peak is ours.
    peak_after = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    assert peak_after == peak_before or peak_after * 1024 < 1 << 30


def test_the_cli_refuses_a_damaged_model_with_one_line_and_exit_2(small_model, tmp_path):
    """The truncated cameras.bin that was read with fx = 0 and passed (exit 0); every other
    damage class goes the same InputFileError path, shown in-process by the fuzz above."""
    name, how, at = "cameras.bin", "truncate", 40
    model, plan_dir = small_model
    shutil.copytree(model, tmp_path / "model")
    damage(tmp_path / "model", name, how, at)
    done = subprocess.run([sys.executable, "-m", "vcpp.cli", "check", "colmap", str(tmp_path / "model"),
                           "--plan", str(plan_dir)], capture_output=True, text=True, timeout=120)
    assert done.returncode == 2, done.stdout + done.stderr
    assert len(done.stderr.strip().splitlines()) == 1 and f"{name}: truncated" in done.stderr
    assert sorted(p.name for p in (tmp_path / "model").iterdir()) == sorted(FILES)  # nothing added
    assert not (plan_dir / "checks" / "colmap").exists()  # no empty report folder either
