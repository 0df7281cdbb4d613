"""Headless Chromium for `vcpp view --png` (and the tests): screenshot or DOM of a local page.

Each run gets a new throw-away profile, none of Chromium's background networking and no name
resolution (so a page that needed the network would fail to draw), and leaves nothing behind. ``VCPP_CHROMIUM`` names the binary when it is not on PATH."""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from pathlib import Path

from vcpp.errors import VcppError

FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader", "--disable-quic",
         "--no-first-run", "--disable-background-networking", "--disable-component-update",
         "--disable-sync", "--hide-scrollbars", "--host-resolver-rules=MAP * ~NOTFOUND", "--enable-logging=stderr", "--v=0")
BUDGET_MS = 15000
"""Virtual time the page gets to load and draw before the picture or DOM is taken."""


def find_chromium() -> str:
    """The Chromium binary, or a one-line error saying how to get one."""
    for name in (os.environ.get("VCPP_CHROMIUM"), "chromium", "chromium-browser", "google-chrome"):
        if name and shutil.which(name):
            return shutil.which(name)
    raise VcppError("--png needs Chromium (Debian: apt-get install chromium; or set VCPP_CHROMIUM)")


def run_page(page: Path, *args: str, timeout_s: float = 120.0) -> subprocess.CompletedProcess:
    """Open ``page`` (a local file) headless with ``args`` (e.g. --screenshot=..., --dump-dom)."""
    with tempfile.TemporaryDirectory(prefix="vcpp-chromium-") as profile:
        cmd = [find_chromium(), *FLAGS, f"--user-data-dir={profile}", f"--virtual-time-budget={BUDGET_MS}",
               *args, Path(page).resolve().as_uri()]
        try:
            return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout_s)
        except subprocess.TimeoutExpired:
            raise VcppError(f"Chromium did not finish drawing {page} within {timeout_s:.0f} s") from None


def screenshot(page: Path, png: Path, width_px: int = 1600, height_px: int = 1000) -> Path:
    """``png``: a picture of ``page`` at the given window size."""
    png = Path(png).resolve()
    done = run_page(page, f"--window-size={width_px},{height_px}", f"--screenshot={png}")
    if not png.is_file():
        raise VcppError(f"Chromium wrote no screenshot of {page}: {done.stderr.strip()[-300:]}")
    return png


def console_lines(stderr: str) -> list[str]:
    """The page's console messages from Chromium's log (its CONSOLE lines)."""
    return [line.split("] ", 1)[-1] for line in stderr.splitlines() if ":CONSOLE" in line]
