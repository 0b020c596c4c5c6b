"""Where a sweep's runs go: ``local`` (a process pool on this machine, :class:`app.jobs.
LocalExecutor`) or ``ray`` (:class:`app.jobs.RayExecutor`: a running cluster at ``address``,
or a local Ray started and stopped for the sweep)."""

from __future__ import annotations

import os
import queue

from app.jobs import Executor, Job, LocalExecutor, RayExecutor
from common.errors import StrokelabError

BACKENDS = ("local", "ray")


def check_backend(backend: str, workers: int | None = None, address: str | None = None) -> None:
    """The options of :func:`make_executor` checked, before anything is started or written."""
    if backend not in BACKENDS:
        raise StrokelabError(f"--backend {backend!r}: choose one of {', '.join(BACKENDS)}")
    if workers is not None and workers < 1:
        raise StrokelabError(f"--workers {workers}: give at least 1")
    if backend == "local" and address is not None:
        raise StrokelabError("--address: only with --backend ray (the Ray cluster to join)")


def make_executor(backend: str, workers: int | None = None,
                  address: str | None = None) -> Executor:
    """The executor of ``backend`` with ``workers`` processes or CPUs (default: one per core;
    on a running Ray cluster the cluster's own CPUs decide and ``workers`` is not used)."""
    check_backend(backend, workers, address)
    if backend == "local":
        return LocalExecutor(workers=workers or os.cpu_count() or 1)
    return RayExecutor(workers=workers, address=address)


def next_done(done: queue.Queue) -> Job:
    """The next job put in ``done`` by its ``on_done``; waits in short slices so that a signal
    reaches the main thread (Ctrl-C ends a sweep or a batch with the finished rows kept)."""
    while True:
        try:
            return done.get(timeout=0.2)
        except queue.Empty:
            continue
