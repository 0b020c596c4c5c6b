"""strokelab.app: the teaching tool (analysis, reports, CLI, web); the only package using both
``sim`` and ``vision``.

    from app import analyze, Report
    report = analyze("swim.mp4", "front_crawl", "out/", model="pose.onnx", camera="cam.toml")
    Report.load("out/report.json").faults[0].text
"""

from __future__ import annotations

__all__ = ["Report", "analyze"]


def __getattr__(name: str):  # lazy: `import app` stays light for the CLI
    if name == "analyze":
        from app.pipeline.analyze import analyze

        return analyze
    if name == "Report":
        from app.report.report import Report

        return Report
    raise AttributeError(name)
