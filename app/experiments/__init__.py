"""The thesis' experiments (chapter 5) and batch work: parameter sweeps of independent swims
(:mod:`app.experiments.sweep`), each run by :func:`app.experiments.runs.swim_row`, on a local
process pool or on Ray (:mod:`app.experiments.backends`, over :mod:`app.jobs`, the executor
the web app's workers use too); results as CSV, PNG plots and an HTML page
(:mod:`app.experiments.plots`)."""
