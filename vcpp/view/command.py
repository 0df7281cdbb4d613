"""The `vcpp view` command: read a plan folder, write plan.html and plan.glb (and plan.png)."""

from __future__ import annotations

import argparse
from pathlib import Path

from vcpp.errors import InputFileError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("plan_dir", type=Path, help="a plan folder written by `vcpp plan` (holds plan.json)")
    parser.add_argument("-o", "--out", type=Path, default=None,
                        help="folder for plan.html / plan.glb / plan.png (default: PLAN_DIR itself)")
    parser.add_argument("--png", action="store_true",
                        help="also write plan.png, a picture of the page (needs headless Chromium)")
    parser.add_argument("--size", default="1600x1000", metavar="WxH", help="--png picture size in pixels")


def run(args: argparse.Namespace) -> int:
    from vcpp.atomic import atomic_open
    from vcpp.view.glb import glb_bytes
    from vcpp.view.html import page
    from vcpp.view.layers import read_layers, summary_lines

    width, height = _size(args.size)
    layers = read_layers(args.plan_dir)
    out = args.out or args.plan_dir
    out.mkdir(parents=True, exist_ok=True)
    with atomic_open(out / "plan.html") as fh:
        fh.write(page(layers))
    with atomic_open(out / "plan.glb", binary=True) as fh:
        fh.write(glb_bytes(layers))
    written = [out / "plan.html", out / "plan.glb"]
    if args.png:
        from vcpp.view.browser import screenshot

        written.append(screenshot(out / "plan.html", out / "plan.png", width, height))
    for line in summary_lines(layers.summary):
        print(line)
    for path in written:
        print(f"wrote {path}")
    return 0


def _size(text: str) -> tuple[int, int]:
    w, sep, h = text.lower().partition("x")
    if not sep or not w.isdigit() or not h.isdigit() or int(w) < 100 or int(h) < 100:
        raise InputFileError(f"--size: expected WIDTHxHEIGHT in pixels (at least 100x100), got {text!r}")
    return int(w), int(h)
