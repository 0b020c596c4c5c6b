"""strokelab's web app for coaches (``strokelab serve``): FastAPI, server-rendered pages,
analyses on worker processes, and the live simulation-only mode. See docs/web.md.

- :mod:`.app`: the application factory (:func:`create_app`) over a data folder;
- :mod:`.api` and :mod:`.pages`: the HTTP API and the pages;
- :mod:`.store`: the SQLite database; :mod:`.uploads`: streamed, checked uploads;
- :mod:`.jobs` and :mod:`.worker`: the job queue on :mod:`app.jobs`' executor;
- :mod:`.live`: live simulations, one process each; :mod:`.security`: the access token;
- :mod:`.config`: ``sample_configs/web.yaml``.
"""
