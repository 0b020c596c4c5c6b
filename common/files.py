"""Output files written whole or not at all: to a temporary file beside the target, then
renamed over it. A failure leaves no partial file behind."""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path

from common.errors import StrokelabError


@contextlib.contextmanager
def atomic_path(path: Path) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; on success it replaces ``path``, with the mode a
    new file gets (mkstemp's files are private); on error it is removed."""
    path = Path(path)
    if path.is_dir():
        raise IsADirectoryError(f"{path} is a folder; give a file name")
    if not path.parent.exists():
        raise FileNotFoundError(f"{path.parent}: no such folder for the output file")
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        yield Path(tmp)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def atomic_write_text(path: Path, text: str) -> Path:
    """Write ``text`` to ``path`` atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


def read_text(path: Path, what: str, error: type[Exception]) -> str:
    """The UTF-8 text of ``path``; a missing or unreadable file raises ``error`` with a message
    naming the file and ``what`` it should be ("config file", "track file")."""
    path = Path(path)
    try:
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise error(f"{path}: no such {what}") from None
    except (OSError, UnicodeDecodeError) as e:
        raise error(f"{path}: cannot read the {what}: {e}") from None


def check_writable(path: Path, flag: str = "--out", suffix: str | None = None,
                   example: str | None = None) -> Path:
    """Check, before any work, that ``path`` can be written: its folder exists and accepts a new
    file (tried with a real temporary file, which also catches read-only file systems and holds
    for root), it is not a folder, and it ends in ``suffix`` if one is given. Raises
    :class:`StrokelabError` naming ``flag``; returns ``path``."""
    path = Path(path)
    name = example or (f"out{suffix}" if suffix else "a file name")
    if suffix is not None and path.suffix.lower() != suffix:
        raise StrokelabError(f"{flag} {path}: the file must end in {suffix} (like {name})")
    if path.is_dir():
        raise StrokelabError(f"{flag} {path}: is a folder; give a file name like {name}")
    folder = path.parent
    if not folder.is_dir():
        raise StrokelabError(f"{flag} {path}: no such folder {folder}")
    try:
        fd, probe = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".probe", dir=folder)
    except OSError as e:
        raise StrokelabError(f"{flag} {path}: cannot write in {folder} "
                             f"({e.strerror or e}); choose a writable folder") from None
    os.close(fd)
    os.unlink(probe)
    return path
