"""Progress: long stages show what they do (GA generations with the best cost, ILP best and
bound), --quiet silences everything, and no library prints its own noise."""

import io
import os
import subprocess
import sys
from pathlib import Path

import pytest

from vcpp.progress import Progress, current

MISSIONS = Path(__file__).resolve().parents[1] / "missions"
BOX = (MISSIONS / "01_box_inspection.toml").read_text()


def test_bar_shows_label_unit_and_figures():
    stream = io.StringIO()
    with Progress(True, stream).bar(10, "rkga: generations", unit="gen") as bar:
        bar.update(3, best=12.0, bound=10)
        bar.set(best=11.0)
    text = stream.getvalue()
    assert "rkga: generations" in text and "gen" in text and "best=11" in text


def test_quiet_writes_nothing_and_current_follows_activate():
    stream = io.StringIO()
    loud, quiet = Progress(True, stream), Progress(False, stream)
    assert current().enabled is False
    with loud.activate():
        assert current() is loud
        with quiet.activate():
            with current().bar(5, "x") as bar:
                bar.update(5, best=1.0)
            current().note("nothing")
        assert current() is loud
    assert stream.getvalue() == "" and current().enabled is False
    assert list(quiet.iterate([1, 2, 3], "y")) == [1, 2, 3]


def test_env_forces_progress(monkeypatch):
    monkeypatch.setenv("VCPP_PROGRESS", "1")
    assert Progress.auto().enabled and not Progress.auto(quiet=True).enabled
    monkeypatch.setenv("VCPP_PROGRESS", "0")
    assert not Progress.auto().enabled


def plan(tmp_path: Path, text: str, *flags: str, progress: str = "1") -> subprocess.CompletedProcess:
    mission = tmp_path / "m.toml"
    mission.write_text(text)
    env = {**os.environ, "VCPP_PROGRESS": progress}
    return subprocess.run([sys.executable, "-m", "vcpp.cli", "plan", str(mission), "-o", str(tmp_path / "out"), *flags],
                          capture_output=True, text=True, env=env, timeout=300)


RKGA = BOX.replace('[solver]\nname = "greedy"', '[solver]\nname = "rkga"\npopulation = 60\ngenerations = 15')
ILP = BOX.replace('[solver]\nname = "greedy"', '[solver]\nname = "ilp"\ntime_limit_s = 5.0')


@pytest.mark.slow
def test_plan_shows_ga_generations_and_quiet_silences_them(tmp_path):
    done = plan(tmp_path, RKGA)
    assert done.returncode == 0, done.stderr
    assert "rkga: generations" in done.stderr and "best=" in done.stderr and "visibility" in done.stderr
    quiet = plan(tmp_path, RKGA, "--quiet")
    assert quiet.returncode == 0 and quiet.stderr == ""


@pytest.mark.slow
def test_ilp_prints_no_highs_banner(tmp_path):
    done = plan(tmp_path, ILP, "--quiet")
    assert done.returncode == 0, done.stderr
    assert done.stderr == "" and "HiGHS" not in done.stdout and "Running" not in done.stdout
