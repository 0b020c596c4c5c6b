"""The web app's database: one SQLite file in the data folder (stdlib :mod:`sqlite3`), holding
athletes, pose models, cameras, analyses, simulations, the editor's styles and the in-app
calibrations. Every query takes its values as
parameters (never formatted into the SQL). The schema is versioned (``meta.schema_version``):
a database of a newer version is refused, an older one is migrated by :data:`MIGRATIONS`.

Rows come back as plain dicts; times are UNIX seconds (float). Ids are 32 hex digits
(:func:`new_id`), the only names the data folder uses for what users upload.
"""

from __future__ import annotations

import contextlib
import json
import logging
import re
import sqlite3
import threading
import time
import uuid
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from common.errors import StrokelabError

log = logging.getLogger(__name__)

SCHEMA_VERSION = 3
ID_RE = re.compile(r"^[0-9a-f]{32}$")
STATUSES = ("queued", "running", "done", "failed", "cancelled")

MIGRATIONS: dict[int, str] = {
    1: """
    CREATE TABLE athletes (
        id TEXT PRIMARY KEY, name TEXT NOT NULL UNIQUE, created REAL NOT NULL);
    CREATE TABLE models (
        id TEXT PRIMARY KEY, name TEXT NOT NULL, format TEXT, layout TEXT, keypoints INTEGER,
        builtin INTEGER NOT NULL DEFAULT 0, path TEXT NOT NULL, card_path TEXT,
        created REAL NOT NULL);
    CREATE TABLE cameras (
        id TEXT PRIMARY KEY, name TEXT NOT NULL, camera_name TEXT NOT NULL, medium TEXT,
        width INTEGER NOT NULL, height INTEGER NOT NULL, builtin INTEGER NOT NULL DEFAULT 0,
        path TEXT NOT NULL, created REAL NOT NULL);
    CREATE TABLE analyses (
        id TEXT PRIMARY KEY, athlete_id TEXT REFERENCES athletes(id), style TEXT NOT NULL,
        camera_id TEXT REFERENCES cameras(id), model_id TEXT NOT NULL REFERENCES models(id),
        video_name TEXT, video_path TEXT, height_m REAL,
        status TEXT NOT NULL, stage TEXT, progress REAL NOT NULL DEFAULT 0, error TEXT,
        created REAL NOT NULL, started REAL, finished REAL, video_removed REAL,
        summary TEXT);
    CREATE INDEX analyses_status ON analyses(status, created);
    CREATE INDEX analyses_athlete ON analyses(athlete_id, created);
    CREATE TABLE simulations (
        id TEXT PRIMARY KEY, style TEXT NOT NULL, cycle_s REAL, breathing TEXT, fluid TEXT,
        camera_id TEXT REFERENCES cameras(id), status TEXT NOT NULL, error TEXT,
        created REAL NOT NULL, stopped REAL, trajectory_path TEXT,
        report_status TEXT, report_stage TEXT, report_progress REAL, report_error TEXT,
        state TEXT);
    """,
    2: """
    CREATE TABLE styles (
        id TEXT PRIMARY KEY, athlete_id TEXT REFERENCES athletes(id), name TEXT NOT NULL,
        base TEXT NOT NULL, path TEXT NOT NULL, created REAL NOT NULL);
    ALTER TABLE analyses ADD COLUMN style_path TEXT;
    """,
    3: """
    CREATE TABLE calibrations (
        id TEXT PRIMARY KEY, name TEXT NOT NULL, board TEXT NOT NULL, medium TEXT,
        fisheye INTEGER NOT NULL DEFAULT 0, video_path TEXT, intrinsics_path TEXT,
        frame_path TEXT, frame_width INTEGER, frame_height INTEGER,
        status TEXT NOT NULL, stage TEXT, progress REAL NOT NULL DEFAULT 0, error TEXT,
        summary TEXT, pose TEXT, camera_id TEXT REFERENCES cameras(id),
        created REAL NOT NULL, finished REAL);
    """,
}


def new_id() -> str:
    return uuid.uuid4().hex


def valid_id(value: str) -> bool:
    return bool(ID_RE.match(value or ""))


class Store:
    """The database at ``path`` (made, or migrated, when opened)."""

    def __init__(self, path: Path):
        self.path = Path(path)
        self._lock = threading.Lock()  # one writer at a time within this process
        with self._connect() as db:
            db.execute("CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT)")
            row = db.execute("SELECT value FROM meta WHERE key = ?",
                             ("schema_version",)).fetchone()
            version = int(row["value"]) if row else 0
            if version > SCHEMA_VERSION:
                raise StrokelabError(
                    f"{self.path}: database schema version {version} is newer than this "
                    f"strokelab's ({SCHEMA_VERSION}); upgrade strokelab or use another --data")
            for v in range(version + 1, SCHEMA_VERSION + 1):
                db.executescript(MIGRATIONS[v])
                db.execute("INSERT OR REPLACE INTO meta (key, value) VALUES (?, ?)",
                           ("schema_version", str(v)))

    @contextlib.contextmanager
    def _connect(self) -> Iterator[sqlite3.Connection]:
        db = sqlite3.connect(self.path, timeout=30)
        db.row_factory = sqlite3.Row
        db.execute("PRAGMA foreign_keys = ON")
        db.execute("PRAGMA journal_mode = WAL")
        try:
            with db:
                yield db
        finally:
            db.close()

    def query(self, sql: str, params: tuple = ()) -> list[dict[str, Any]]:
        with self._connect() as db:
            return [dict(r) for r in db.execute(sql, params).fetchall()]

    def one(self, sql: str, params: tuple = ()) -> dict[str, Any] | None:
        rows = self.query(sql, params)
        return rows[0] if rows else None

    def execute(self, sql: str, params: tuple = ()) -> int:
        """Run one statement; the number of rows it changed."""
        with self._lock, self._connect() as db:
            return db.execute(sql, params).rowcount

    def insert(self, table: str, row: dict[str, Any]) -> None:
        if table not in TABLES:
            raise ValueError(f"unknown table {table}")
        cols = list(row)
        for c in cols:
            if not re.match(r"^[a-z_]+$", c):
                raise ValueError(f"bad column {c!r}")
        sql = (f"INSERT INTO {table} ({', '.join(cols)}) "
               f"VALUES ({', '.join('?' for _ in cols)})")
        self.execute(sql, tuple(row[c] for c in cols))

    def update(self, table: str, id_: str, **values: Any) -> int:
        if table not in TABLES:
            raise ValueError(f"unknown table {table}")
        for c in values:
            if not re.match(r"^[a-z_]+$", c):
                raise ValueError(f"bad column {c!r}")
        sets = ", ".join(f"{c} = ?" for c in values)
        return self.execute(f"UPDATE {table} SET {sets} WHERE id = ?",
                            (*values.values(), id_))

    def get(self, table: str, id_: str) -> dict[str, Any] | None:
        if table not in TABLES:
            raise ValueError(f"unknown table {table}")
        if not valid_id(id_):
            return None
        return self.one(f"SELECT * FROM {table} WHERE id = ?", (id_,))

    # --- athletes --------------------------------------------------------------------------

    def athlete_by_name(self, name: str, create: bool = True) -> dict[str, Any] | None:
        """The athlete called ``name`` (trimmed), made if ``create`` and new."""
        name = " ".join(name.split())
        row = self.one("SELECT * FROM athletes WHERE name = ?", (name,))
        if row is None and create:
            with contextlib.suppress(sqlite3.IntegrityError):  # made meanwhile
                self.insert("athletes", {"id": new_id(), "name": name, "created": time.time()})
            row = self.one("SELECT * FROM athletes WHERE name = ?", (name,))
        return row

    # --- analyses --------------------------------------------------------------------------

    def analysis(self, id_: str) -> dict[str, Any] | None:
        row = self.get("analyses", id_)
        if row is not None:
            row["summary"] = json.loads(row["summary"]) if row["summary"] else None
        return row

    def fail_running(self, reason: str) -> list[str]:
        """Mark every analysis left ``running`` (a server that stopped) failed with ``reason``;
        their ids."""
        rows = self.query("SELECT id FROM analyses WHERE status = ?", ("running",))
        for r in rows:
            self.update("analyses", r["id"], status="failed", error=reason,
                        finished=time.time())
        return [r["id"] for r in rows]


TABLES = ("athletes", "models", "cameras", "analyses", "simulations", "styles", "calibrations")
