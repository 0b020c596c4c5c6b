"""The executor (app/jobs.py): jobs in their own processes, progress, errors, cancel."""

from __future__ import annotations

import time

from app.jobs import LocalExecutor
from tests.app.web import jobfns


def test_a_job_runs_in_a_process_and_reports_progress():
    ex = LocalExecutor(workers=1, progress_interval_s=0.0)
    seen = []
    job = ex.submit(jobfns.count, 3, on_progress=lambda j, *p: seen.append(p))
    assert job.wait(60)
    assert job.status == "done" and job.result == 6
    assert seen[-1] == ("count", 3.0, 3.0)
    ex.shutdown()


def test_errors_say_what_went_wrong():
    ex = LocalExecutor(workers=2)
    user, bug = ex.submit(jobfns.bad_input), ex.submit(jobfns.bug)
    assert user.wait(60) and bug.wait(60)
    assert user.status == "failed" and user.error == "the clip has no swimmer in it"
    assert bug.status == "failed" and bug.error == "ZeroDivisionError: division by zero"
    ex.shutdown()


def test_cancel_ends_the_running_process_and_its_cleanup_runs(tmp_path):
    ex = LocalExecutor(workers=1)
    marker = tmp_path / "running"
    job = ex.submit(jobfns.slow, str(marker))
    queued = ex.submit(jobfns.count, 1)
    end = time.monotonic() + 60
    while not marker.exists() and time.monotonic() < end:
        time.sleep(0.1)
    assert marker.exists()
    assert queued.cancel() and queued.status == "cancelled"  # never started
    assert job.cancel()
    assert job.wait(30)
    assert job.status == "cancelled"
    assert not marker.exists()  # SIGTERM first: the job's own cleanup ran
    assert not job._process.is_alive()
    ex.shutdown()
