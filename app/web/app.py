"""The web app: :func:`create_app` builds the FastAPI application over a data folder.

The data folder (``--data``) holds ``strokelab.db`` (:mod:`app.web.store`), ``analyses/<id>/``
(the uploaded video under a generated name and the pipeline's outputs in ``out/``),
``models/``, ``cameras/``, ``simulations/<id>/`` and ``cache/`` (the simulated references); it
survives restarts. The pages (:mod:`app.web.pages`) use the API (:mod:`app.web.api`); every
asset ships in the package (``templates/``, ``static/``).
"""

from __future__ import annotations

import contextlib
import logging
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from fastapi.staticfiles import StaticFiles
from starlette.exceptions import HTTPException

from app.jobs import LocalExecutor
from app.web.config import WebConfig
from app.web.jobs import JobQueue
from app.web.live import LiveManager
from app.web.security import TokenMiddleware
from app.web.store import Store, new_id
from common.errors import StrokelabError
from common.paths import sample_configs_dir

log = logging.getLogger(__name__)

HERE = Path(__file__).parent
RETENTION_CHECK_S = 3600.0


@dataclass
class Web:
    """What the request handlers share (``request.app.state.web``)."""

    data: Path
    config: WebConfig
    store: Store
    queue: JobQueue
    executor: LocalExecutor
    live: LiveManager
    token: str | None
    _stop: threading.Event = field(default_factory=threading.Event)

    def styles(self) -> list[str]:
        return sorted(p.stem for p in (sample_configs_dir() / "styles").glob("*.yaml"))

    def style_source(self, value: str, field: str = "style") -> tuple[str, str]:
        """(path of the style file, its name to show) of a shipped style's name or the id of
        a style of the library (the key-pose editor's); a clear error otherwise."""
        value = (value or "").strip()
        if value in self.styles():
            return str(sample_configs_dir() / "styles" / f"{value}.yaml"), value
        row = self.store.get("styles", value)
        if row is not None and Path(row["path"]).is_file():
            return row["path"], row["name"]
        raise StrokelabError(f"{field} {value!r}: not a style of this server; choose one of "
                             f"{', '.join(self.styles())} or a style of the library")

    def remove_expired_videos(self, now: float | None = None) -> list[str]:
        """Delete the uploaded videos of analyses whose report is older than
        ``retention_days`` (the outputs stay); their ids."""
        days = self.config.retention_days
        if days <= 0:
            return []
        now = time.time() if now is None else now
        rows = self.store.query("SELECT id, video_path FROM analyses WHERE status = ? AND "
                                "finished < ? AND video_removed IS NULL",
                                ("done", now - days * 86400.0))
        for r in rows:
            if r["video_path"]:
                Path(r["video_path"]).unlink(missing_ok=True)
            self.store.update("analyses", r["id"], video_removed=now)
            log.info("analysis %s: uploaded video removed after %g days", r["id"], days)
        return [r["id"] for r in rows]

    def _retention_loop(self) -> None:
        while True:
            try:
                self.remove_expired_videos()
            except Exception:
                log.exception("retention check failed")
            if self._stop.wait(RETENTION_CHECK_S):
                return


def _register_builtins(web: Web) -> None:
    """The sample cameras and the marker demo model, in the database once."""
    from vision.camera import load_cameras

    store = web.store
    for path in sorted((sample_configs_dir() / "cameras").glob("*.toml")):
        for cam in load_cameras(path):
            row = store.one("SELECT id FROM cameras WHERE builtin = 1 AND name = ?",
                            (cam.name,))
            values = {"camera_name": cam.name, "medium": cam.medium, "path": str(path),
                      "width": int(cam.size[0]), "height": int(cam.size[1])}
            if row is None:
                store.insert("cameras", {"id": new_id(), "name": cam.name, "builtin": 1,
                                         "created": time.time(), **values})
            else:
                store.update("cameras", row["id"], **values)
    model = web.data / "models" / "marker.onnx"
    if not model.is_file():
        from vision.pose.marker_model import write_marker_model

        model.parent.mkdir(parents=True, exist_ok=True)
        write_marker_model(model)
    if store.one("SELECT id FROM models WHERE builtin = 1") is None:
        store.insert("models", {"id": new_id(), "name": "marker (demo: rendered markers only)",
                                "format": "heatmap", "layout": "strokelab-18", "keypoints": 18,
                                "builtin": 1, "path": str(model),
                                "card_path": str(model.with_suffix(".yaml")),
                                "created": time.time()})


def create_app(data: Path, *, token: str | None = None, config: WebConfig | None = None,
               workers: int | None = None, max_upload_mb: float | None = None) -> FastAPI:
    """The application over the data folder ``data`` (made if needed). ``token``: required on
    every request when given (the CLI gives one for any non-loopback host)."""
    from common.configio import override

    config = config or WebConfig.load()
    config = override(config, "--max-upload-mb", max_upload_mb=max_upload_mb)
    config = override(config, "--workers", workers=workers)
    data = Path(data)
    try:
        data.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise StrokelabError(f"--data {data}: cannot create the folder ({e.strerror or e})"
                             ) from None
    store = Store(data / "strokelab.db")
    executor = LocalExecutor(config.workers or None, config.progress_interval_s)
    queue = JobQueue(store, executor, data, config.progress_interval_s,
                     config.calibration.max_board_rms_px)
    web = Web(data, config, store, queue, executor, LiveManager(config.live.max_running), token)
    _register_builtins(web)

    @contextlib.asynccontextmanager
    async def lifespan(app: FastAPI):
        queue.recover()
        threading.Thread(target=web._retention_loop, daemon=True, name="retention").start()
        try:
            yield
        finally:
            web._stop.set()
            web.live.shutdown()
            executor.shutdown(cancel=True)

    app = FastAPI(title="strokelab", version=_version(), lifespan=lifespan,
                  description="The coach's web app: upload footage, watch it analysed, "
                              "compare side by side, and swim the reference live. "
                              "See docs/web.md.")
    app.state.web = web
    if token:
        app.add_middleware(TokenMiddleware, token=token)

    @app.exception_handler(StrokelabError)
    async def _user_error(request: Request, exc: StrokelabError):
        return JSONResponse({"detail": str(exc)}, status_code=422)

    @app.exception_handler(RequestValidationError)
    async def _bad_request(request: Request, exc: RequestValidationError):
        first = exc.errors()[0] if exc.errors() else {"loc": (), "msg": "invalid request"}
        where = ".".join(str(p) for p in first.get("loc", ()) if p not in ("body", "query"))
        return JSONResponse({"detail": f"{where}: {first.get('msg')}" if where
                             else str(first.get("msg"))}, status_code=422)

    @app.exception_handler(HTTPException)
    async def _http_error(request: Request, exc: HTTPException):
        return JSONResponse({"detail": exc.detail}, status_code=exc.status_code,
                            headers=getattr(exc, "headers", None))

    @app.exception_handler(Exception)
    async def _bug(request: Request, exc: Exception):
        log.exception("%s %s failed", request.method, request.url.path)
        return JSONResponse({"detail": f"internal error ({type(exc).__name__}); the server log "
                                       "has the details"}, status_code=500)

    from app.web import api, api_calibrate, api_editor, api_live, pages

    app.include_router(api.router)
    app.include_router(api_live.router)
    app.include_router(api_editor.router)
    app.include_router(api_calibrate.router)
    app.include_router(pages.router)
    app.mount("/static", StaticFiles(directory=HERE / "static"), name="static")
    return app


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("strokelab")
    except PackageNotFoundError:
        return "checkout"
