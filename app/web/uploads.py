"""Uploads: a multipart body streamed to disk in chunks, never whole in memory, under generated
names (never a client's path), with a size limit answered 413 before the body is stored (the
``Content-Length`` checked first, the bytes counted while they stream in); then each kind of
file checked by opening it the way the pipeline will: a video with the project's video reader
(415 otherwise), a pose model with onnxruntime and the pose-format detection, a camera with the
calibration reader.
"""

from __future__ import annotations

import contextlib
import logging
import shutil
import uuid
from dataclasses import dataclass, field
from pathlib import Path

from fastapi import HTTPException, Request
from python_multipart.multipart import MultipartParser, parse_options_header

log = logging.getLogger(__name__)

MAX_FIELD_BYTES = 64 * 1024  # a text field (a style name, an athlete's name)
MULTIPART_SLACK = 64 * 1024  # boundaries and part headers beyond the files' own bytes


@dataclass
class Saved:
    """One uploaded file: where it lies (a generated name in the upload folder), the name the
    client gave (for display only), its size in bytes."""

    path: Path
    client_name: str
    size: int


@dataclass
class Form:
    fields: dict[str, str] = field(default_factory=dict)
    files: dict[str, Saved] = field(default_factory=dict)

    def remove(self) -> None:
        """Delete every file of the form (on an error, or once they were moved)."""
        for f in self.files.values():
            f.path.unlink(missing_ok=True)


def too_large(limit: int) -> HTTPException:
    return HTTPException(413, f"the upload is larger than the server's limit of "
                              f"{limit / 1024 / 1024:.0f} MB; send a shorter or smaller clip, "
                              "or start the server with a larger --max-upload-mb")


async def read_form(request: Request, folder: Path, limit: int,
                    file_fields: tuple[str, ...]) -> Form:
    """Stream the multipart body of ``request`` into ``folder``: the parts named in
    ``file_fields`` to files, the others to text (at most :data:`MAX_FIELD_BYTES` each).
    413 when the body is (or declares itself) larger than ``limit`` bytes (plus the multipart
    framing); 400 when it is not multipart or a file field repeats."""
    ctype, params = parse_options_header(request.headers.get("content-type", ""))
    if ctype != b"multipart/form-data" or b"boundary" not in params:
        raise HTTPException(400, "send the upload as multipart/form-data (an HTML form with "
                                 "enctype=multipart/form-data)")
    declared = request.headers.get("content-length")
    if declared is not None:
        try:
            if int(declared) > limit + MULTIPART_SLACK:
                raise too_large(limit)
        except ValueError:
            raise HTTPException(400, f"Content-Length {declared!r} is not a number") from None
    folder.mkdir(parents=True, exist_ok=True)
    form = Form()
    state: dict = {"headers": {}, "field": b"", "value": b"", "name": None, "file": None,
                   "buf": bytearray(), "error": None, "total": 0}

    def on_part_begin():
        state.update(headers={}, name=None, file=None, buf=bytearray())

    def on_header_field(data, start, end):
        state["field"] += data[start:end]

    def on_header_value(data, start, end):
        state["value"] += data[start:end]

    def on_header_end():
        state["headers"][state["field"].decode("latin-1").lower()] = state["value"]
        state["field"], state["value"] = b"", b""

    def on_headers_finished():
        _, disp = parse_options_header(state["headers"].get("content-disposition", b""))
        name = disp.get(b"name", b"").decode("utf-8", "replace")
        state["name"] = name
        if name in file_fields:
            if name in form.files:
                state["error"] = HTTPException(400, f"the form has two files named {name!r}")
                return
            client = disp.get(b"filename", b"").decode("utf-8", "replace")
            path = folder / f".upload-{uuid.uuid4().hex}.part"
            form.files[name] = Saved(path, Path(client.replace("\\", "/")).name, 0)
            state["file"] = open(path, "wb")

    def on_part_data(data, start, end):
        n = end - start
        state["total"] += n
        if state["total"] > limit:
            state["error"] = too_large(limit)
            return
        f = state["file"]
        if f is not None:
            f.write(data[start:end])
            form.files[state["name"]].size += n
        elif state["name"] is not None:
            state["buf"] += data[start:end]
            if len(state["buf"]) > MAX_FIELD_BYTES:
                state["error"] = HTTPException(413, f"form field {state['name']!r} is longer "
                                                    f"than {MAX_FIELD_BYTES} bytes")

    def on_part_end():
        if state["file"] is not None:
            state["file"].close()
            state["file"] = None
        elif state["name"] is not None:
            form.fields[state["name"]] = state["buf"].decode("utf-8", "replace")

    parser = MultipartParser(params[b"boundary"], {
        "on_part_begin": on_part_begin, "on_header_field": on_header_field,
        "on_header_value": on_header_value, "on_header_end": on_header_end,
        "on_headers_finished": on_headers_finished, "on_part_data": on_part_data,
        "on_part_end": on_part_end})
    try:
        async for chunk in request.stream():
            parser.write(chunk)
            if state["error"] is not None:
                raise state["error"]
        parser.finalize()
        if state["error"] is not None:
            raise state["error"]
    except HTTPException:
        _abort(state, form)
        raise
    except Exception as e:  # a malformed body
        _abort(state, form)
        raise HTTPException(400, f"the multipart body cannot be read ({e})") from None
    return form


def _abort(state: dict, form: Form) -> None:
    if state["file"] is not None:
        with contextlib.suppress(OSError):
            state["file"].close()
    form.remove()


def keep(saved: Saved, dest: Path) -> Path:
    """Move an uploaded file to its place (a name the server chose) in one rename."""
    dest.parent.mkdir(parents=True, exist_ok=True)
    shutil.move(saved.path, dest)
    saved.path = dest
    return dest


def check_video(path: Path, client_name: str):
    """The :class:`vision.video.VideoInfo` of an uploaded video, after decoding its first
    frame with the project's reader; 415 saying what was found otherwise."""
    from vision.errors import VisionError
    from vision.video import open_video, video_info

    try:
        info = video_info(path)
        with open_video(path) as reader:
            next(iter(reader))
    except (VisionError, StopIteration) as e:
        raise HTTPException(415, f"{client_name or 'the upload'}: not a video strokelab can "
                                 f"read ({_tail(e, path, client_name)}); upload the clip as "
                                 "an MP4, MOV or AVI file from the camera") from None
    return info


def check_model(path: Path, card: Path | None, client_name: str):
    """The :class:`vision.pose.model.PoseModel` of an uploaded ONNX file: first opened by
    onnxruntime (415 if it cannot), then its pose format detected (422 if none fits)."""
    import onnxruntime as ort

    from vision.pose.model import load_model

    try:
        ort.InferenceSession(str(path), providers=["CPUExecutionProvider"])
    except Exception as e:  # onnxruntime's own untyped errors
        first = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
        raise HTTPException(415, f"{client_name or 'the upload'}: onnxruntime cannot open it "
                                 f"as an ONNX model ({first[:200]}); upload the .onnx file "
                                 "of a pose model") from None
    try:
        return load_model(path, card)
    except Exception as e:
        raise HTTPException(422, f"{client_name}: {_tail(e, path, client_name)}") from None


def check_camera(path: Path, camera_name: str | None, client_name: str):
    """The :class:`vision.camera.Camera` of an uploaded calibration.toml; 422 otherwise."""
    from vision.camera import load_camera

    try:
        return load_camera(path, camera_name or None)
    except Exception as e:
        raise HTTPException(422, f"{client_name or 'the camera file'}: not a calibration "
                                 f"strokelab can read ({_tail(e, path, client_name)}); upload "
                                 "a Pose2Sim/Anipose calibration.toml (strokelab calibrate "
                                 "writes one)") from None


def _tail(e: Exception, path: Path, client_name: str) -> str:
    """The error's message with the server's own file name replaced by the client's."""
    return str(e).replace(str(path), client_name or "the upload").replace(path.name,
                                                                         client_name or "")
