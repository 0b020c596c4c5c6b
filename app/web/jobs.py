"""The web app's job queue: analyses (and the reports of kept live swims) queued in the
database and run on the executor's worker processes (:mod:`app.jobs`).

An analysis goes ``queued`` -> ``running`` -> ``done`` | ``failed`` | ``cancelled``; its stage
and overall progress (0-1) are written to the database at most every ``progress_interval_s``,
which is what the pages' event streams read. At start-up an analysis left ``running`` by a
server that stopped is marked failed, saying so, and the queued ones are submitted again.
A cancelled or failed analysis' partial outputs are removed (the pipeline removes its own on
SIGTERM; the folder goes too).
"""

from __future__ import annotations

import json
import logging
import shutil
import threading
import time
from pathlib import Path

from app.jobs import Executor, Job
from app.web import worker
from app.web.store import Store

log = logging.getLogger(__name__)

RESTART_REASON = ("the server stopped while this analysis was running; delete it and "
                  "upload the clip again")
CALIBRATION_RESTART_REASON = ("the server stopped while the board was being calibrated; upload "
                              "the board video again")


class JobQueue:
    def __init__(self, store: Store, executor: Executor, data: Path,
                 progress_interval_s: float = 0.5, max_board_rms_px: float = 1.0):
        self.store, self.executor, self.data = store, executor, Path(data)
        self.interval = progress_interval_s
        self.max_board_rms_px = max_board_rms_px  # px: a board calibration over it fails
        self._jobs: dict[str, Job] = {}
        self._lock = threading.Lock()
        self._last_write: dict[str, float] = {}

    # --- paths -----------------------------------------------------------------------------

    def analysis_dir(self, id_: str) -> Path:
        return self.data / "analyses" / id_

    def out_dir(self, id_: str) -> Path:
        return self.analysis_dir(id_) / "out"

    # --- start-up --------------------------------------------------------------------------

    def recover(self) -> None:
        """After a restart: analyses left running failed (with the reason), queued ones
        submitted again."""
        for id_ in self.store.fail_running(RESTART_REASON):
            log.warning("analysis %s was running when the server stopped: marked failed", id_)
            shutil.rmtree(self.out_dir(id_), ignore_errors=True)
        self.store.execute("UPDATE simulations SET report_status = ?, report_error = ? "
                           "WHERE report_status IN (?, ?)",
                           ("failed", "the server stopped while the report was made", "queued",
                            "running"))
        self.store.execute("UPDATE simulations SET status = ?, error = ? WHERE status IN "
                           "(?, ?, ?)", ("stopped", "the server stopped during this live swim",
                                         "starting", "running", "ended"))
        for row in self.store.query("SELECT id FROM analyses WHERE status = ? ORDER BY created",
                                    ("queued",)):
            self.submit(row["id"])
        self.store.execute("UPDATE calibrations SET status = ?, error = ?, finished = ? "
                           "WHERE status = ?", ("failed", CALIBRATION_RESTART_REASON,
                                                time.time(), "running"))
        for row in self.store.query("SELECT id FROM calibrations WHERE status = ? "
                                    "ORDER BY created", ("queued",)):
            self.submit_calibration(row["id"])

    # --- analyses --------------------------------------------------------------------------

    def submit(self, id_: str) -> None:
        """Queue the analysis ``id_`` (its row is ``queued``) on the executor."""
        row = self.store.analysis(id_)
        cam = self.store.get("cameras", row["camera_id"]) if row["camera_id"] else None
        model = self.store.get("models", row["model_id"])
        job = self.executor.submit(
            worker.run_analysis, row["video_path"], row["style_path"] or row["style"],
            str(self.out_dir(id_)),
            model=model["path"], camera=cam["path"] if cam else None,
            camera_name=cam["camera_name"] if cam else None, height_m=row["height_m"],
            cache=str(self.data / "cache"),
            on_start=lambda job: self._started(id_),
            on_progress=lambda job, stage, done, total: self._progress(id_, stage, done, total),
            on_done=lambda job: self._finished(id_, job))
        with self._lock:
            self._jobs[id_] = job

    def _started(self, id_: str) -> None:
        self.store.execute("UPDATE analyses SET status = ?, started = ?, stage = ? "
                           "WHERE id = ? AND status = ?",
                           ("running", time.time(), "starting", id_, "queued"))

    def _progress(self, id_: str, stage: str, done: float, total: float | None) -> None:
        frac = worker.overall(stage, done, total)
        row = self.store.one("SELECT progress FROM analyses WHERE id = ?", (id_,))
        if row is None:
            return
        frac = max(row["progress"] or 0.0, frac if frac is not None else 0.0)
        self.store.execute("UPDATE analyses SET stage = ?, progress = ? WHERE id = ? AND "
                           "status = ?", (stage, round(frac, 4), id_, "running"))

    def _finished(self, id_: str, job: Job) -> None:
        with self._lock:
            self._jobs.pop(id_, None)
        now = time.time()
        if job.status == "done":
            self.store.execute(
                "UPDATE analyses SET status = ?, progress = 1, stage = ?, finished = ?, "
                "summary = ?, error = NULL WHERE id = ? AND status IN (?, ?)",
                ("done", "done", now, json.dumps(job.result, allow_nan=False), id_, "running",
                 "queued"))
            return
        shutil.rmtree(self.out_dir(id_), ignore_errors=True)
        if job.status == "cancelled":
            self.store.execute("UPDATE analyses SET status = ?, finished = ?, error = ? "
                               "WHERE id = ? AND status IN (?, ?)",
                               ("cancelled", now, "cancelled by the user", id_, "running",
                                "queued"))
        else:
            self.store.execute("UPDATE analyses SET status = ?, finished = ?, error = ? "
                               "WHERE id = ? AND status IN (?, ?)",
                               ("failed", now, job.error, id_, "running", "queued"))

    def cancel(self, id_: str) -> bool:
        """Cancel a queued or running analysis; False when it had finished."""
        with self._lock:
            job = self._jobs.get(id_)
        if job is not None:
            return job.cancel()
        n = self.store.execute("UPDATE analyses SET status = ?, finished = ?, error = ? "
                               "WHERE id = ? AND status IN (?, ?)",
                               ("cancelled", time.time(), "cancelled by the user", id_,
                                "queued", "running"))
        return n > 0

    def wait(self, id_: str, timeout: float | None = None) -> bool:
        with self._lock:
            job = self._jobs.get(id_)
        return True if job is None else job.wait(timeout)

    # --- reports of live swims -------------------------------------------------------------

    def submit_sim_report(self, sim_id: str, trajectory: Path, out: Path) -> None:
        self.store.update("simulations", sim_id, report_status="queued", report_progress=0.0,
                          report_error=None)

        def progress(job, stage, done, total):
            frac = min(1.0, done / total) if total else 0.0
            self.store.update("simulations", sim_id, report_status="running",
                              report_stage=stage, report_progress=round(frac, 3))

        def done(job):
            if job.status == "done":
                self.store.update("simulations", sim_id, report_status="done",
                                  report_progress=1.0, report_stage="done")
            else:
                shutil.rmtree(out, ignore_errors=True)
                self.store.update("simulations", sim_id, report_status=job.status,
                                  report_error=job.error or job.status)

        self.executor.submit(worker.run_sim_report, str(trajectory), str(out),
                             on_progress=progress, on_done=done)

    # --- in-app calibrations (intrinsics from a board video) -------------------------------

    def submit_calibration(self, id_: str) -> None:
        """Queue the intrinsics of calibration ``id_`` (its row is ``queued``, its board video
        uploaded) on the executor; the camera goes to ``intrinsics_path``."""
        row = self.store.get("calibrations", id_)
        from common.paths import sample_configs_dir

        board = sample_configs_dir() / "boards" / f"{row['board']}.yaml"

        def started(job):
            self.store.execute("UPDATE calibrations SET status = ?, stage = ? WHERE id = ? "
                               "AND status = ?", ("running", "starting", id_, "queued"))

        def progress(job, stage, done, total):
            frac = worker.calibration_overall(stage, done, total)
            old = self.store.one("SELECT progress FROM calibrations WHERE id = ?", (id_,))
            if old is None or frac is None:
                return
            self.store.execute("UPDATE calibrations SET stage = ?, progress = ? WHERE id = ? "
                               "AND status = ?", (stage, round(max(old["progress"], frac), 4),
                                                  id_, "running"))

        def done(job):
            now = time.time()
            if job.status == "done":
                self.store.execute(
                    "UPDATE calibrations SET status = ?, progress = 1, stage = ?, summary = ?, "
                    "finished = ?, error = NULL WHERE id = ?",
                    ("done", "done", json.dumps(job.result, allow_nan=False), now, id_))
                Path(row["video_path"]).unlink(missing_ok=True)  # the intrinsics are kept
                self.store.update("calibrations", id_, video_path=None)
            else:
                Path(row["intrinsics_path"]).unlink(missing_ok=True)
                self.store.update("calibrations", id_, status=job.status, finished=now,
                                  error=job.error or job.status)

        self.executor.submit(
            worker.run_intrinsics, row["video_path"], str(board), row["intrinsics_path"],
            name=row["name"], medium=row["medium"], fisheye=bool(row["fisheye"]),
            max_rms_px=self.max_board_rms_px, board_label=f"sample_configs/boards/"
                                                          f"{row['board']}.yaml",
            on_start=started, on_progress=progress, on_done=done)
