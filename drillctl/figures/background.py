"""A run's figures drawn by a helper process (:mod:`drillctl.prefork`) forked at the start of
``drillctl run``: it imports matplotlib and warms it up while the run parses its scenario and
simulates, then draws the figures at once, each in a process of its own (the helper and one it
forks), into the run's staging folder, and reports what it wrote.

Messages: the run sends ``(traces, plant, out_dir, title, stage_starts)`` (or None: nothing to
draw); the helper answers ``("ok", [file names])`` or ``("error", traceback text)``. Stopped
with SIGTERM, the helper first stops and waits for the process it forked, so that nothing
writes into the staging folder once the helper has exited.
"""
from __future__ import annotations

import os
import signal
import traceback

__all__ = ["serve", "TARGET"]

#: what :func:`drillctl.prefork.start` runs
TARGET = "drillctl.figures.background:serve"


def serve(conn) -> None:
    """The helper: import and warm up matplotlib, then draw the one job it is sent."""
    from ..core.aot import current_path
    from ..prefork import HELPER_NICE

    if current_path() is None:          # numba's JIT: the simulation is the longer path
        os.nice(HELPER_NICE)
    from . import run as figrun

    figrun.warm_up()
    job = conn.recv()
    if job is None:
        return
    conn.send(_draw_all(figrun, *job))


def _draw(figrun, name: str, traces, plant, out_dir, title, starts) -> str:
    """Draw one figure; the traceback text when it failed, else ''."""
    try:
        figrun.plot_one(name, traces, plant, out_dir, title, starts)
        return ""
    except BaseException:
        return traceback.format_exc()


def _draw_all(figrun, traces, plant, out_dir, title, starts) -> tuple[str, object]:
    first, *others = figrun.FIGURES
    me = os.getpid()
    children: list[tuple[int, int]] = []        # (pid, read end of its report pipe)

    def stop(signum, frame):                    # SIGTERM: the run stops; so do the drawers
        if os.getpid() != me:                   # a drawer that has not reset it yet
            os._exit(1)
        for pid, _ in children:
            try:
                os.kill(pid, signal.SIGKILL)
                os.waitpid(pid, 0)
            except (ProcessLookupError, ChildProcessError):
                pass
        os._exit(1)

    signal.signal(signal.SIGTERM, stop)
    for name in others:
        r, w = os.pipe()
        pid = os.fork()
        if pid == 0:                            # a drawer: one figure, its report, exit
            signal.signal(signal.SIGTERM, signal.SIG_DFL)
            os.close(r)
            from ..prefork import die_with_parent
            die_with_parent(me)
            os.write(w, _draw(figrun, name, traces, plant, out_dir, title, starts).encode())
            os._exit(0)
        os.close(w)
        children.append((pid, r))
    errors = [_draw(figrun, first, traces, plant, out_dir, title, starts)]
    for pid, r in children:
        chunks = []
        while chunk := os.read(r, 65536):
            chunks.append(chunk)
        os.close(r)
        _, status = os.waitpid(pid, 0)
        text = b"".join(chunks).decode()
        if not text and status != 0:
            text = f"the process drawing a figure exited with status {status}"
        errors.append(text)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    bad = [e for e in errors if e]
    return ("error", "\n".join(bad)) if bad else ("ok", list(figrun.FIGURES))
