"""``strokelab serve``: the coach's web app (:mod:`app.web`) on uvicorn."""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Annotated

import typer

from common.errors import StrokelabError

log = logging.getLogger(__name__)


def serve(
    host: Annotated[str, typer.Option("--host", help="Address to listen on; any other than "
                                      "loopback needs a token.")] = "127.0.0.1",
    port: Annotated[int, typer.Option("--port", help="TCP port.")] = 8000,
    data: Annotated[Path, typer.Option("--data", help="Folder for uploads, results and the "
                                       "database (kept across restarts).")] = Path(
        "strokelab-data"),
    token: Annotated[str | None, typer.Option(
        "--token", help="Access token every request must carry [default: none on loopback; "
                        "generated and printed on any other address].")] = None,
    max_upload_mb: Annotated[float | None, typer.Option(
        "--max-upload-mb", help="Largest upload in MB [default: web.yaml's].")] = None,
    workers: Annotated[int | None, typer.Option(
        "--workers", help="Analysis worker processes [default: web.yaml's: one per core].")
    ] = None,
    config: Annotated[Path | None, typer.Option(
        "--config", help="Web settings [default: sample_configs/web.yaml].")] = None,
) -> None:
    """Serve the web app: upload footage, watch it analysed, compare side by side, and swim the
    reference live."""
    import uvicorn

    from app.web.app import create_app
    from app.web.config import WebConfig
    from app.web.security import is_loopback, new_token

    if not 0 < port < 65536:
        raise StrokelabError(f"--port {port}: give a TCP port from 1 to 65535")
    if token is not None and len(token) < 8:
        raise StrokelabError("--token: give at least 8 characters")
    if not is_loopback(host) and token is None:
        token = new_token()
    app = create_app(data, token=token, config=WebConfig.load(config), workers=workers,
                     max_upload_mb=max_upload_mb)
    shown = f"[{host}]" if ":" in host else host
    if shown in ("0.0.0.0", "[::]"):
        shown = "THIS-MACHINE'S-ADDRESS"
    url = f"http://{shown}:{port}/" + (f"?token={token}" if token else "")
    typer.echo(f"strokelab serve: {url}  (data in {data.resolve()}; Ctrl-C stops)", err=True)
    logging.getLogger("app").setLevel(logging.INFO)
    uvicorn.run(app, host=host, port=port, log_level="warning", timeout_graceful_shutdown=5)
