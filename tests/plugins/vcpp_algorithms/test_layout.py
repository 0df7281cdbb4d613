"""The shared-algorithm library's place: the core imports no plugin and no library, the library
imports only the core, and no plugin imports another plugin's internals."""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
PLUGINS = ROOT / "plugins"
LIBRARY = "vcpp_algorithms"


def imported_packages(folder: Path) -> dict[str, set[str]]:
    """{file: top-level packages it imports} over every .py below ``folder``."""
    out = {}
    for path in folder.rglob("*.py"):
        names = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                names |= {a.name.split(".")[0] for a in node.names}
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names.add(node.module.split(".")[0])
        out[str(path.relative_to(ROOT))] = names
    return out


def test_the_core_imports_no_plugin_and_holds_no_algorithm_moved_out():
    bad = {f: sorted(n for n in names if n.startswith("vcpp_")) for f, names in imported_packages(ROOT / "vcpp").items()}
    assert {f: n for f, n in bad.items() if n} == {}
    assert not (ROOT / "vcpp" / "rkga.py").exists() and not (ROOT / "vcpp" / "model" / "kinematics.py").exists()


def test_the_library_imports_only_the_core_and_itself():
    bad = {f: sorted(n for n in names if n.startswith("vcpp_") and n != LIBRARY)
           for f, names in imported_packages(PLUGINS / LIBRARY).items()}
    assert {f: n for f, n in bad.items() if n} == {}


@pytest.mark.parametrize("plugin", sorted(p.name for p in PLUGINS.glob("vcpp_*") if p.name != LIBRARY))
def test_a_plugin_imports_no_other_plugin(plugin):
    bad = {f: sorted(n for n in names if n.startswith("vcpp_") and n not in (plugin, LIBRARY))
           for f, names in imported_packages(PLUGINS / plugin).items()}
    assert {f: n for f, n in bad.items() if n} == {}


def test_no_plugin_loads_plugins():
    """Only the CLI and the pipeline load plugins; a plugin gets stages through the context,
    its problem (CommandProblem, MissionProblem) or vcpp.pipeline.mission_stages."""
    found = {}
    for path in PLUGINS.rglob("*.py"):
        uses = [node for node in ast.walk(ast.parse(path.read_text()))
                if (isinstance(node, ast.Name) and node.id == "load_plugins")
                or (isinstance(node, ast.Attribute) and node.attr == "load_plugins")
                or (isinstance(node, ast.alias) and node.name == "load_plugins")]
        if uses:
            found[str(path.relative_to(ROOT))] = len(uses)
    assert found == {}
