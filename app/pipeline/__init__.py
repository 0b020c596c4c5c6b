"""The steps a user runs, as library functions: render a Trajectory, track a video, the demo.
The CLI (:mod:`app.cli`) is a thin layer over them, and the web app's workers will call them
directly: they check their inputs before any work, write their outputs atomically, report
through :mod:`common.progress`, and raise :class:`common.errors.StrokelabError` for bad input."""
