"""Installed size of a distribution with everything it requires (numpy and Cython left out).

Usage: python tools/dependency_size.py coal python-fcl > tools/results/collision_install_size.txt
"""

from __future__ import annotations

import importlib.metadata as md
import os
import re
import sys

SHARED = {"numpy", "Cython", "cython"}


def requirements(name: str, seen: set[str]) -> set[str]:
    """``name`` and every distribution it needs (not its extras), as installed here."""
    try:
        dist = md.distribution(name)
    except md.PackageNotFoundError:
        return seen
    seen.add(name)
    for req in dist.requires or []:
        if "extra ==" not in req:
            dep = re.split(r"[ ;\[<>=!~]", req, maxsplit=1)[0]
            if dep not in seen:
                requirements(dep, seen)
    return seen


def installed_bytes(name: str) -> int:
    files = md.distribution(name).files or []
    paths = (f.locate() for f in files)
    return sum(os.path.getsize(p) for p in paths if os.path.isfile(p) and not os.path.islink(p))


if __name__ == "__main__":
    for top in sys.argv[1:]:
        names = sorted(requirements(top, set()) - SHARED)
        print(f"{top}: {sum(installed_bytes(n) for n in names) / 1e6:.1f} MB installed with {', '.join(names)}")
