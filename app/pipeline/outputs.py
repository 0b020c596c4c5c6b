"""An output folder written all or nothing: the pipelines (demo, analyze) make it if needed,
hold it against a second run writing there at the same time, and on any failure, Ctrl-C
included, remove the files they had written (and the folder, if they made it)."""

from __future__ import annotations

import contextlib
import fcntl
import os
import shutil
from collections.abc import Iterator
from pathlib import Path

from common.errors import StrokelabError
from common.files import check_writable


@contextlib.contextmanager
def output_folder(out_dir: Path, command: str) -> Iterator[list[Path]]:
    """Yield the list the caller adds each file (or folder) it will write to (before writing
    it). One
    ``command`` at a time per folder: another's cleanup would take this one's files."""
    out_dir = Path(out_dir)
    if out_dir.exists() and not out_dir.is_dir():
        raise StrokelabError(f"--out {out_dir}: is a file; give a folder")
    made = not out_dir.exists()
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise StrokelabError(f"--out {out_dir}: cannot create the folder ({e.strerror or e})"
                             ) from None
    written: list[Path] = []
    lock = os.open(out_dir, os.O_RDONLY)
    try:
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise StrokelabError(f"--out {out_dir}: another strokelab {command} is writing "
                                 "there; wait for it to finish or choose another folder"
                                 ) from None
        check_writable(out_dir / "probe", flag="--out")
        yield written
    except BaseException:
        for path in written:
            if path.is_dir():
                shutil.rmtree(path, ignore_errors=True)
            else:
                path.unlink(missing_ok=True)
        if made:
            shutil.rmtree(out_dir, ignore_errors=True)
        raise
    finally:
        os.close(lock)  # releases the lock
