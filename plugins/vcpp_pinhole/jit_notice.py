"""One progress note while numba compiles this plugin's kernels (the first run after install)."""

from __future__ import annotations

from contextlib import contextmanager

from numba.core import event

from vcpp.progress import Progress


class _Notice(event.Listener):
    """Says so at the first compile of a ``vcpp_pinhole`` kernel, once per process; a run that
    loads the kernels from numba's cache compiles nothing and says nothing."""

    shown = False

    def __init__(self, progress: Progress):
        self.progress = progress

    def on_start(self, ev: event.Event) -> None:
        func = ev.data["dispatcher"].py_func
        if _Notice.shown or not func.__module__.startswith("vcpp_pinhole"):
            return
        _Notice.shown = True
        self.progress.note(f"visibility: compiling kernels, once per install: a few seconds "
                           f"({_where(ev.data['dispatcher'])})")

    def on_end(self, ev: event.Event) -> None:
        pass


def _where(dispatcher) -> str:
    """Where numba keeps them: NUMBA_CACHE_DIR, else beside the package, else the user's cache dir."""
    path = getattr(getattr(dispatcher, "_cache", None), "cache_path", None)
    return f"cached in {path}" if path else "no writable cache directory: compiled again next run"


@contextmanager
def compile_notice(progress: Progress):
    """Within the block, the first compile of one of this plugin's kernels notes it on
    ``progress`` (a line on stderr between the bars; nothing with --quiet)."""
    with event.install_listener("numba:compile", _Notice(progress)):
        yield
