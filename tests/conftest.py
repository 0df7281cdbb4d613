"""Shared fixtures: the installed plugins, a small box problem, paths to the real test data."""

from __future__ import annotations

from pathlib import Path

import pytest

from vcpp.plugins import load_plugins
from vcpp.testing import small_problem

ROOT = Path(__file__).resolve().parents[1]
SHARED = ROOT.parent / "shared"
DATA = SHARED / "data"
MISSIONS = ROOT / "missions"


@pytest.fixture(scope="session")
def plugins():
    return load_plugins()


@pytest.fixture(scope="session")
def small(plugins):
    return small_problem(plugins.registries)


@pytest.fixture(scope="session")
def data_dir() -> Path:
    return DATA


@pytest.fixture
def recheck_coverage(plugins, tmp_path):
    """``recheck_coverage(plan)``: writes plan.json and the scene files, runs the independent
    `coverage` checker on them and asserts it agrees with the claimed coverage."""
    from vcpp.stages import export_plan, run_check
    from vcpp.testing import context, instantiate

    def check(plan):
        folder = tmp_path / "coverage-recheck"
        folder.mkdir(exist_ok=True)
        export_plan(instantiate(plugins.exporters.get("plan-json")), plan, folder)
        report = run_check(instantiate(plugins.checkers.get("coverage")), folder, None, folder, context())
        assert report.passed, "\n".join(report.lines)
        return report

    return check
