"""Progress reporting for long stages: a tqdm bar on a terminal, silent in CI or with --quiet.

Stages get a ``Progress`` as ``ctx.progress`` and use it like this (tqdm is imported only when a
bar is really shown)::

    with ctx.progress.bar(generations, "rkga", unit="gen") as bar:
        for g in range(generations):
            ...
            bar.update(1, best=cost, bound=lower_bound)   # figures shown after the bar

    with ctx.progress.bar(None, "osm: reading", unit="elements") as bar:   # total unknown
        bar.update(1000)

    ctx.progress.note("visibility: compiling kernels (once per install)")   # one line, to stderr

Code that is not handed a context (a library loop deep inside a solver) uses ``current()``: the
Progress the running command activated (``with progress.activate(): ...``), quiet otherwise.

``VCPP_PROGRESS=1`` shows bars even when stderr is not a terminal; ``=0`` hides them.
"""

from __future__ import annotations

import contextvars
import os
import sys
from contextlib import contextmanager
from dataclasses import dataclass
from typing import IO, Any, Iterable, Iterator, TypeVar

ENV = "VCPP_PROGRESS"
X = TypeVar("X")


@dataclass(frozen=True)
class Progress:
    """Whether to show progress, and where (stderr unless a test passes a stream)."""

    enabled: bool
    stream: IO[str] | None = None

    @staticmethod
    def quiet() -> "Progress":
        return Progress(False)

    @staticmethod
    def auto(quiet: bool = False) -> "Progress":
        """On for an interactive terminal unless ``quiet``, CI, or VCPP_PROGRESS=0."""
        forced = os.environ.get(ENV, "")
        if quiet or forced == "0":
            return Progress(False)
        on = forced == "1" or (sys.stderr.isatty() and not os.environ.get("CI"))
        return Progress(on)

    @contextmanager
    def bar(self, total: int | float | None, desc: str, unit: str = "it") -> Iterator["Bar"]:
        """A bar of ``total`` steps (``None``: a counter with a rate), removed when done."""
        if not self.enabled:
            yield Bar(None)
            return
        from tqdm import tqdm

        with tqdm(total=total, desc=desc, unit=unit, leave=False, dynamic_ncols=True,
                  file=self.stream or sys.stderr, mininterval=0.2) as t:
            yield Bar(t)

    def iterate(self, items: Iterable[X], desc: str, total: int | None = None,
                unit: str = "it") -> Iterator[X]:
        """``for x in progress.iterate(xs, "sfm", unit="images")``: a bar that follows a loop."""
        if total is None and hasattr(items, "__len__"):
            total = len(items)  # type: ignore[arg-type]
        with self.bar(total, desc, unit) as bar:
            for item in items:
                yield item
                bar.update(1)

    @contextmanager
    def activate(self) -> Iterator["Progress"]:
        """Make this the Progress ``current()`` returns while the block runs."""
        token = _CURRENT.set(self)
        try:
            yield self
        finally:
            _CURRENT.reset(token)

    def note(self, message: str) -> None:
        """One line on stderr (between bars), e.g. 'compiling kernels'; nothing when quiet."""
        if not self.enabled:
            return
        from tqdm import tqdm

        tqdm.write(message, file=self.stream or sys.stderr)


_CURRENT: contextvars.ContextVar[Progress] = contextvars.ContextVar("vcpp_progress", default=Progress(False))


def current() -> Progress:
    """The Progress of the running command (see ``Progress.activate``); quiet by default."""
    return _CURRENT.get()


class Bar:
    """What ``Progress.bar`` yields: ``update(n, **figures)`` and ``set(**figures)``."""

    def __init__(self, tqdm_bar) -> None:
        self._t = tqdm_bar

    def update(self, n: int | float = 1, **figures: Any) -> None:
        if self._t is None:
            return
        if figures:
            self._t.set_postfix(_fmt(figures), refresh=False)
        self._t.update(n)

    def set(self, **figures: Any) -> None:
        """Show named figures after the bar (best cost, bound, gap ...) without advancing it."""
        if self._t is not None:
            self._t.set_postfix(_fmt(figures))

    def describe(self, desc: str) -> None:
        """Change the label (e.g. the phase of a multi-phase stage)."""
        if self._t is not None:
            self._t.set_description_str(desc)


_Bar = Bar  # the old private name, for code written before Bar was public


def _fmt(figures: dict[str, Any]) -> dict[str, str]:
    return {k: (f"{v:.6g}" if isinstance(v, float) else str(v)) for k, v in figures.items()}
