"""Run jobs in worker processes: a local pool of at most N processes, one process per job.

The web app's analyses run here, and the experiments' sweeps (:mod:`app.experiments`), on this
local pool or on Ray (:class:`RayExecutor`, the same interface). It knows nothing of the web::

    ex = LocalExecutor(workers=2)
    job = ex.submit(fn, *args, on_progress=cb, on_start=..., on_done=..., **kwargs)
    job.cancel()        # its process is ended: SIGTERM (the pipelines' cleanup runs), then kill
    job.wait(); job.status, job.result, job.error

``fn`` must be importable by name (a module-level function: the processes are started with
``spawn``, a fresh interpreter, since the parent holds threads) and takes ``progress=`` (the
:mod:`common.progress` callback); its return value must pickle. Progress reaches the parent
through a pipe, at most every ``progress_interval_s`` per stage (a new stage is always sent), and
``on_progress(job, stage, done, total)`` is called in the parent's monitor thread, as are
``on_start(job)`` and ``on_done(job)``. A job's ``status`` is ``queued``, ``running``, ``done``,
``failed`` (``error`` says why: a :class:`~common.errors.StrokelabError`'s message as it is, any
other exception with its type) or ``cancelled``.
"""

from __future__ import annotations

import logging
import multiprocessing as mp
import os
import signal
import threading
import time
import traceback
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

log = logging.getLogger(__name__)

TERM_GRACE_S = 5.0  # after SIGTERM, a job's process has this long before it is killed


@dataclass(eq=False)
class Job:
    """One submitted call. ``status`` changes in the executor's threads; :meth:`wait` blocks
    until it is final."""

    fn: Callable
    args: tuple
    kwargs: dict
    on_progress: Callable | None = None
    on_start: Callable | None = None
    on_done: Callable | None = None
    status: str = "queued"
    result: Any = None
    error: str | None = None
    pid: int | None = None
    _cancel: bool = False
    _process: Any = field(default=None, repr=False)
    _finished: threading.Event = field(default_factory=threading.Event, repr=False)
    _executor: Any = field(default=None, repr=False)

    def cancel(self) -> bool:
        """Stop the job: a queued one never starts, a running one's process is ended (SIGTERM,
        then SIGKILL after :data:`TERM_GRACE_S`). False if it had finished already."""
        return self._executor._cancel(self)

    def wait(self, timeout: float | None = None) -> bool:
        return self._finished.wait(timeout)

    @property
    def finished(self) -> bool:
        return self._finished.is_set()


class Executor:
    """What every backend offers: submit, cancel (through the job), shutdown."""

    def submit(self, fn: Callable, /, *args, on_progress=None, on_start=None, on_done=None,
               **kwargs) -> Job:
        raise NotImplementedError

    def shutdown(self, cancel: bool = True) -> None:
        raise NotImplementedError


def _child(conn, fn, args, kwargs, interval_s: float) -> None:
    """The worker process: run ``fn``, sending progress, then the result or the error."""
    from common.errors import Interrupted, StrokelabError

    def on_signal(signum, frame):
        raise Interrupted(signum)

    signal.signal(signal.SIGTERM, on_signal)
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the server's Ctrl-C is the server's
    _end_with_parent()
    last: dict[str, float] = {}

    def progress(stage: str, done: float, total: float | None) -> None:
        now = time.monotonic()
        final = total is not None and done >= total
        if stage in last and now - last[stage] < interval_s and not final:
            return
        last[stage] = now
        conn.send(("progress", stage, float(done), None if total is None else float(total)))

    try:
        result = fn(*args, progress=progress, **kwargs)
        conn.send(("done", result))
    except Interrupted:
        conn.send(("cancelled", None))
    except StrokelabError as e:
        conn.send(("failed", str(e)))
    except Exception as e:  # a bug: the message and where, for the log and the user
        log.error("job %s failed:\n%s", getattr(fn, "__name__", fn), traceback.format_exc())
        conn.send(("failed", f"{type(e).__name__}: {e}"))
    finally:
        conn.close()


def _end_with_parent(poll_s: float = 0.2, grace_s: float = 10.0) -> None:
    """End this worker when the process that started it is gone (killed with SIGKILL, say), so
    that no orphan keeps working: SIGTERM to itself (the job's cleanup runs), and if it is still
    alive ``grace_s`` later (stuck in a C call), exit. On Linux the kernel sends the SIGTERM at
    once (``PR_SET_PDEATHSIG``); a thread watches the parent everywhere else too."""
    parent = os.getppid()
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, signal.SIGTERM, 0, 0, 0)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass

    def watch():
        while os.getppid() == parent:
            time.sleep(poll_s)
        log.warning("the parent process %d is gone: ending job process %d", parent, os.getpid())
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(grace_s)
        os._exit(1)

    threading.Thread(target=watch, daemon=True, name="parent-watch").start()


class LocalExecutor(Executor):
    """At most ``workers`` jobs at once (default: one per core), each in its own process."""

    def __init__(self, workers: int | None = None, progress_interval_s: float = 0.5):
        self.workers = workers or os.cpu_count() or 1
        self.progress_interval_s = progress_interval_s
        self._ctx = mp.get_context("spawn")
        self._pending: deque[Job] = deque()
        self._running: set[Job] = set()
        self._lock = threading.Lock()
        self._closed = False

    def submit(self, fn: Callable, /, *args, on_progress=None, on_start=None, on_done=None,
               **kwargs) -> Job:
        job = Job(fn, args, kwargs, on_progress, on_start, on_done, _executor=self)
        with self._lock:
            if self._closed:
                raise RuntimeError("the executor is shut down")
            self._pending.append(job)
        self._fill()
        return job

    @property
    def busy(self) -> int:
        with self._lock:
            return len(self._running)

    def _fill(self) -> None:
        while True:
            with self._lock:
                if self._closed or not self._pending or len(self._running) >= self.workers:
                    return
                job = self._pending.popleft()
                self._running.add(job)
                job.status = "running"
            threading.Thread(target=self._run, args=(job,), daemon=True,
                             name=f"job-{id(job):x}").start()

    def _run(self, job: Job) -> None:
        parent, child = self._ctx.Pipe(duplex=False)
        outcome: tuple = ("failed", "the worker process ended without a result")
        try:
            proc = self._ctx.Process(target=_child, daemon=True,
                                     args=(child, job.fn, job.args, job.kwargs,
                                           self.progress_interval_s))
            proc.start()
            child.close()
            job._process, job.pid = proc, proc.pid
            if job._cancel:  # cancelled while it was starting
                self._terminate(job)
            self._call(job.on_start, job)
            while True:
                try:
                    msg = parent.recv()
                except (EOFError, OSError):
                    break
                if msg[0] == "progress":
                    self._call(job.on_progress, job, *msg[1:])
                else:
                    outcome = msg
            proc.join()
            if job._cancel:
                outcome = ("cancelled", None)
            elif outcome[0] == "failed" and proc.exitcode not in (0, None) and \
                    outcome[1].startswith("the worker process ended"):
                outcome = ("failed", f"the worker process ended with exit code "
                                     f"{proc.exitcode} before it finished")
        except Exception as e:
            log.exception("job runner failed")
            outcome = ("failed", f"{type(e).__name__}: {e}")
        finally:
            parent.close()
            status, value = outcome
            job.status = status
            if status == "done":
                job.result = value
            elif status == "failed":
                job.error = value
            with self._lock:
                self._running.discard(job)
            self._call(job.on_done, job)
            job._finished.set()
            self._fill()

    @staticmethod
    def _call(cb, *args) -> None:
        if cb is None:
            return
        try:
            cb(*args)
        except Exception:
            log.exception("job callback %s failed", cb)

    def _terminate(self, job: Job) -> None:
        proc = job._process
        if proc is None or not proc.is_alive():
            return
        proc.terminate()

        def reap():
            proc.join(TERM_GRACE_S)
            if proc.is_alive():
                proc.kill()

        threading.Thread(target=reap, daemon=True).start()

    def _cancel(self, job: Job) -> bool:
        with self._lock:
            if job.finished:
                return False
            job._cancel = True
            if job in self._pending:
                self._pending.remove(job)
                job.status = "cancelled"
                queued = True
            else:
                queued = False
        if queued:
            self._call(job.on_done, job)
            job._finished.set()
            return True
        self._terminate(job)
        return True

    def shutdown(self, cancel: bool = True) -> None:
        """No new jobs; with ``cancel`` the pending ones are dropped and the running ones
        ended."""
        with self._lock:
            self._closed = True
            pending, running = list(self._pending), list(self._running)
            self._pending.clear()
        if cancel:
            for job in pending:
                job.status = "cancelled"
                job._finished.set()
            for job in running:
                job._cancel = True
                self._terminate(job)


# --- Ray ---------------------------------------------------------------------------------------

RAY_CONNECT_TIMEOUT_S = 5.0  # an --address that does not answer a TCP connect in this long fails


def _ray_call(fn: Callable, args: tuple, kwargs: dict) -> tuple[str, Any]:
    """One job on a Ray worker: ``fn`` run as the local pool's child runs it (no progress:
    Ray tasks report only when they end), its outcome as ``(status, value)``."""
    from common.errors import StrokelabError

    try:
        return "done", fn(*args, progress=None, **kwargs)
    except StrokelabError as e:
        return "failed", str(e)
    except Exception as e:  # a bug: the message, and the traceback in the worker's log
        log.error("job %s failed:\n%s", getattr(fn, "__name__", fn), traceback.format_exc())
        return "failed", f"{type(e).__name__}: {e}"


def check_ray_address(address: str, timeout_s: float = RAY_CONNECT_TIMEOUT_S) -> None:
    """Fail at once, saying so, when nothing answers at ``address`` (``host:port`` of a Ray
    head's GCS, or ``ray://host:port`` of its client server): ``ray.init`` itself retries for
    minutes before it gives up."""
    import socket

    from common.errors import StrokelabError

    if address == "auto":
        return
    hostport = address.removeprefix("ray://")
    host, sep, port = hostport.rpartition(":")
    if not sep or not host or not port.isdigit():
        raise StrokelabError(f"--address {address!r}: give the Ray head as HOST:PORT (its GCS, "
                             "port 6379 by default) or ray://HOST:PORT (its client server, "
                             "10001), or auto for the cluster started on this machine")
    try:
        with socket.create_connection((host, int(port)), timeout=timeout_s):
            pass
    except OSError as e:
        raise StrokelabError(
            f"--address {address}: no Ray cluster answers there ({e.strerror or e}); start one "
            f"with `ray start --head --port {port}` on that machine, or leave --address out "
            "to run on a local Ray that strokelab starts and stops") from None


class RayExecutor(Executor):
    """Jobs as Ray tasks, one CPU each: on a running cluster (``address``: ``HOST:PORT``,
    ``ray://HOST:PORT`` or ``auto``) or on a local Ray this executor starts with ``workers``
    CPUs and stops at :meth:`shutdown` (``address=None``).

    The same contract as :class:`LocalExecutor`, with two differences: a job is ``running``
    from its submission (Ray does not say when a task starts), and it reports no progress, only
    its end. ``fn``, its arguments and its result travel by pickle, so the cluster's nodes need
    strokelab installed (the same version; docs/scaling.md)."""

    def __init__(self, workers: int | None = None, address: str | None = None,
                 poll_s: float = 0.2):
        import ray

        from common.errors import StrokelabError

        self.workers = workers or os.cpu_count() or 1
        self._own = False
        if not ray.is_initialized():
            if address is not None:
                check_ray_address(address)
            try:
                if address is None:
                    ray.init(num_cpus=self.workers, include_dashboard=False,
                             log_to_driver=False, configure_logging=False)
                    self._own = True
                else:
                    ray.init(address=address, log_to_driver=False, configure_logging=False)
            except (ConnectionError, RuntimeError, ValueError) as e:
                raise StrokelabError(f"Ray did not start{f' at {address}' if address else ''}: "
                                     f"{e}") from None
        self._ray = ray
        self._remote = ray.remote(num_cpus=1, max_retries=0)(_ray_call)
        self._jobs: dict[Any, Job] = {}  # ObjectRef -> its job
        self._lock = threading.Lock()
        self._closed = False
        self._stop = threading.Event()
        self._poll_s = poll_s
        self._monitor = threading.Thread(target=self._watch, daemon=True, name="ray-jobs")
        self._monitor.start()

    def submit(self, fn: Callable, /, *args, on_progress=None, on_start=None, on_done=None,
               **kwargs) -> Job:
        job = Job(fn, args, kwargs, on_progress, on_start, on_done, _executor=self)
        with self._lock:
            if self._closed:
                raise RuntimeError("the executor is shut down")
            ref = self._remote.remote(fn, args, kwargs)
            job._process = ref
            job.status = "running"
            self._jobs[ref] = job
        LocalExecutor._call(on_start, job)
        return job

    @property
    def busy(self) -> int:
        with self._lock:
            return len(self._jobs)

    def _watch(self) -> None:
        ray = self._ray
        while not self._stop.is_set():
            with self._lock:
                refs = list(self._jobs)
            if not refs:
                self._stop.wait(self._poll_s)
                continue
            ready, _ = ray.wait(refs, num_returns=len(refs), timeout=self._poll_s)
            for ref in ready:
                try:
                    status, value = ray.get(ref)
                except ray.exceptions.TaskCancelledError:
                    status, value = "cancelled", None
                except ray.exceptions.RayError as e:  # the worker died, the node was lost
                    status, value = "failed", f"the Ray task ended without a result: {e}"
                self._finish(ref, status, value)

    def _finish(self, ref, status: str, value: Any) -> None:
        with self._lock:
            job = self._jobs.pop(ref, None)
        if job is None or job.finished:
            return
        if job._cancel:
            status, value = "cancelled", None
        job.status = status
        if status == "done":
            job.result = value
        elif status == "failed":
            job.error = value
        LocalExecutor._call(job.on_done, job)
        job._finished.set()

    def _cancel(self, job: Job) -> bool:
        with self._lock:
            if job.finished:
                return False
            job._cancel = True
        try:
            self._ray.cancel(job._process, force=True)
        except Exception:  # finished meanwhile: its outcome is taken as cancelled
            log.debug("ray.cancel failed", exc_info=True)
        self._finish(job._process, "cancelled", None)
        return True

    def shutdown(self, cancel: bool = True) -> None:
        """No new jobs; with ``cancel`` the unfinished ones are cancelled; without, they are
        waited for. A local Ray this executor started is stopped."""
        with self._lock:
            self._closed = True
            jobs = list(self._jobs.values())
        for job in jobs:
            if cancel:
                job.cancel()
            else:
                job.wait()
        self._stop.set()
        self._monitor.join(5.0)
        if self._own and self._ray.is_initialized():
            self._ray.shutdown()
