"""Fuzzing the model reader: every file of a small binary model truncated at many offsets, and
zero-filled. Every case ends within 10 s and 1 GB, either refused (exit 2 from the CLI) or read
back exactly; none is read as a model with a broken camera."""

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
FILES = ("cameras.bin", "rigs.bin", "frames.bin", "images.bin", "points3D.bin")


def offsets(size: int, rng: np.random.Generator, count: int = 14) -> list[int]:
    """The header's edges and the end, then a sample of the rest."""
    fixed = {0, 1, 4, 7, 8, 9, 12, 16, size - 1, size // 2}
    return sorted({o for o in fixed | set(rng.integers(0, size, count).tolist()) if 0 <= o < size})


def cases(model: Path) -> list[tuple[str, str, int]]:
    rng = np.random.default_rng(0)
    found = []
    for name in FILES:
        size = (model / name).stat().st_size
        found += [(name, "truncate", o) for o in offsets(size, rng)]
        found += [(name, "zero", 0), (name, "zero", size // 2)]  # all of it, its second half
    return found


def damage(folder: Path, name: str, how: str, at: int) -> None:
    path = folder / name
    data = path.read_bytes()
    path.write_bytes(data[:at] if how == "truncate" else data[:at] + bytes(len(data) - at))


@pytest.fixture(scope="module")
def small_model(tmp_path_factory, write_plan, ring_views, synthetic_model) -> tuple[Path, Path]:
    folder = tmp_path_factory.mktemp("fuzz")
    plan_dir = write_plan(folder / "plan", *ring_views)
    rec = synthetic_model(load_plan(plan_dir), np.arange(6), FRAME, n_points=120)
    (folder / "model").mkdir()
    rec.write_binary(folder / "model")
    return folder / "model", plan_dir


def test_every_truncated_or_zeroed_file_is_refused_or_read_exactly(small_model, tmp_path):
    model, _ = small_model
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
            outcomes["read"] += 1
        slowest_s = max(slowest_s, time.perf_counter() - start)
    assert slowest_s < 10.0
    assert outcomes["refused"] >= 80 and outcomes["read"] <= 2, outcomes
    # the pycolmap children ran under a 1 GB address-space limit; their peak resident size too.
    # RUSAGE_CHILDREN is the largest child this worker ever waited for: only a new peak is ours.
    peak_after = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    assert peak_after == peak_before or peak_after * 1024 < 1 << 30


@pytest.mark.parametrize("name, how, at", [("points3D.bin", "truncate", 0), ("cameras.bin", "truncate", 40),
                                           ("frames.bin", "truncate", 30)])
def test_the_cli_refuses_a_damaged_model_with_one_line_and_exit_2(small_model, tmp_path, name, how, at):
    model, plan_dir = small_model
    shutil.copytree(model, tmp_path / "model")
    damage(tmp_path / "model", name, how, at)
    done = subprocess.run([sys.executable, "-m", "vcpp.cli", "check", "colmap", str(tmp_path / "model"),
                           "--plan", str(plan_dir)], capture_output=True, text=True, timeout=120)
    assert done.returncode == 2, done.stdout + done.stderr
    assert len(done.stderr.strip().splitlines()) == 1 and f"{name}: truncated" in done.stderr
    assert sorted(p.name for p in (tmp_path / "model").iterdir()) == sorted(FILES)  # nothing added
    assert not (plan_dir / "checks" / "colmap").exists()  # no empty report folder either
