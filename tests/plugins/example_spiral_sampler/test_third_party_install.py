"""A third-party plugin installed into a throw-away venv is listed, plans, and is gone when
uninstalled; a plugin that fails to import is listed as unavailable, never breaking vcpp; a plugin
written for the stage shape before #12 is refused in one line naming it and what changed."""

import json
import os
import shutil
import site
import subprocess
import sys
import textwrap
import venv
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
PLUGIN = ROOT / "plugins" / "example_spiral_sampler"
MISSION = ROOT / "missions" / "01_box_inspection.toml"

pytestmark = pytest.mark.slow


def run(py: Path, *args, **kw) -> subprocess.CompletedProcess:
    env = {**os.environ, "PIP_NO_INDEX": "1", "PIP_DISABLE_PIP_VERSION_CHECK": "1"}
    return subprocess.run([str(py), *args], capture_output=True, text=True, env=env, timeout=300, **kw)


def plugin_rows(py: Path) -> dict:
    done = run(py, "-m", "vcpp.cli", "plugins", "--json")
    assert done.returncode == 0, done.stderr
    return {r["name"]: r for r in json.loads(done.stdout)}


def running_site_dirs() -> list[str]:
    """The site directories of the interpreter running the tests (a virtualenv's own and, when it
    has them, the system's), in its sys.path order."""
    dirs = [*site.getsitepackages(), site.getusersitepackages()]
    return [p for p in sys.path if p in dirs and Path(p).is_dir()]


@pytest.fixture(scope="module")
def env_python(tmp_path_factory) -> Path:
    """A throw-away venv that sees exactly the running interpreter's packages (vcpp included,
    however it is installed) behind its own site-packages, where the tests install plugins.
    ``system_site_packages=True`` would see the *base* interpreter's packages instead, which,
    from inside a virtualenv, lack the ones installed there."""
    where = tmp_path_factory.mktemp("venv")
    venv.EnvBuilder(system_site_packages=False, with_pip=False).create(where)
    py = where / "bin" / "python"
    own = run(py, "-c", "import site; print(site.getsitepackages()[0])").stdout.strip()
    lines = [f"import site; site.addsitedir({d!r})" for d in running_site_dirs()]
    (Path(own) / "_running_interpreter.pth").write_text("\n".join(lines) + "\n")
    return py


def pip(py: Path, *args):
    # the venv sees the system's pip and setuptools; no network, no build isolation
    done = run(py, "-m", "pip", *args, "--no-build-isolation", "--no-deps") if args[0] == "install" else run(py, "-m", "pip", *args)
    assert done.returncode == 0, done.stdout + done.stderr
    return done


def distribution(where: Path, name: str, files: dict[str, str]) -> Path:
    """A source distribution ``vcpp-NAME`` 0.0.1 whose package ``vcpp_NAME`` (``files``) is the
    entry point ``NAME`` of the vcpp group."""
    dist = where / name
    (dist / f"vcpp_{name}").mkdir(parents=True)
    for file, text in files.items():
        (dist / f"vcpp_{name}" / file).write_text(text)
    (dist / "pyproject.toml").write_text(textwrap.dedent(f"""
        [build-system]
        requires = ["setuptools>=64"]
        build-backend = "setuptools.build_meta"
        [project]
        name = "vcpp-{name}"
        version = "0.0.1"
        [project.entry-points.vcpp]
        {name} = "vcpp_{name}"
        [tool.setuptools]
        packages = ["vcpp_{name}"]
    """))
    return dist


def test_install_list_plan_uninstall(env_python, tmp_path):
    assert "spiral" not in plugin_rows(env_python)
    source = tmp_path / "src"  # build a copy, so the checkout gets no build/ or egg-info
    shutil.copytree(PLUGIN, source, ignore=shutil.ignore_patterns("build", "*.egg-info", "__pycache__"))
    pip(env_python, "install", str(source))
    rows = plugin_rows(env_python)
    assert rows["spiral"]["stages"] == {"samplers": ["spiral"]}
    assert rows["spiral"]["distribution"] == "vcpp-spiral-sampler" and rows["spiral"]["version"] == "0.1.0"

    mission = tmp_path / "spiral.toml"
    text = MISSION.read_text().replace('name = "offset"\ndistance_m = 12.0', 'name = "spiral"\ncount = 200\nturns = 5')
    mission.write_text(text.replace("seed = 1", "seed = 1\n# spiral sampler from the third-party plugin"))
    done = run(env_python, "-m", "vcpp.cli", "plan", str(mission), "-o", str(tmp_path / "out"), "--quiet")
    assert done.returncode in (0, 1), done.stderr
    plan = json.loads((tmp_path / "out" / "plan.json").read_text())
    assert plan["stages"]["sampler"]["name"] == "spiral" and plan["candidates"]["count"] > 50

    pip(env_python, "uninstall", "-y", "vcpp-spiral-sampler")
    assert "spiral" not in plugin_rows(env_python)


def test_broken_plugin_is_listed_unavailable(env_python, tmp_path):
    dist = distribution(tmp_path, "broken", {"__init__.py": "import a_module_that_does_not_exist\n"})
    pip(env_python, "install", str(dist))
    try:
        rows = plugin_rows(env_python)
        assert "No module named 'a_module_that_does_not_exist'" in rows["broken"]["error"]
        assert rows["cover"]["stages"] == {"solvers": ["greedy"]}
        done = run(env_python, "-c", "import vcpp, vcpp.pipeline; print('ok')")
        assert done.stdout.strip() == "ok"
    finally:
        pip(env_python, "uninstall", "-y", "vcpp-broken")


OLD_EXPORTER = textwrap.dedent("""
    from dataclasses import dataclass

    from vcpp.options import Options


    class OldCsvExporter:
        \"\"\"Written for the exporter shape before #12: export(plan, out_dir), no context.\"\"\"

        name = "old-csv"

        @dataclass(frozen=True, kw_only=True)
        class Options(Options):
            pass

        def __init__(self, options=None):
            self.options = options

        def export(self, plan, out_dir):
            path = out_dir / "old.csv"
            path.write_text("x")
            return [path]
""")


def test_plugin_of_the_old_shape_gets_a_clear_error(env_python, tmp_path):
    hook = ("import vcpp\n\n\n@vcpp.hookimpl\ndef vcpp_register_exporters(register):\n"
            "    register.lazy('old-csv', 'vcpp_oldcsv.exporter:OldCsvExporter')\n")
    dist = distribution(tmp_path, "oldcsv", {"__init__.py": hook, "exporter.py": OLD_EXPORTER})
    pip(env_python, "install", str(dist))
    try:
        line = ("plugin 'oldcsv': exporter 'old-csv' (vcpp_oldcsv.exporter.OldCsvExporter) does not fit the "
                "exporter contract: export(plan, out_dir) where vcpp calls export(problem, ctx) "
                "(see vcpp's docs/architecture.md)")
        mission = tmp_path / "old.toml"
        mission.write_text(MISSION.read_text() + '\n[[outputs]]\nname = "old-csv"\n')
        done = run(env_python, "-m", "vcpp.cli", "plan", str(mission), "-o", str(tmp_path / "out"), "--quiet")
        assert done.returncode == 2, done.stdout + done.stderr
        assert done.stderr.strip().splitlines()[-1].endswith(line), done.stderr
        assert not (tmp_path / "out").exists()  # refused before anything was planned or written
        listed = run(env_python, "-m", "vcpp.cli", "plugins", "--check")
        assert line in listed.stdout + listed.stderr
    finally:
        pip(env_python, "uninstall", "-y", "vcpp-oldcsv")
