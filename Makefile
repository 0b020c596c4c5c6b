# strokelab: every target sets the project up on first use (see scripts/setup.sh).
SHELL := bash
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
# Rendering is headless: the project sets the EGL platform itself.
export PYOPENGL_PLATFORM := egl

.PHONY: setup run test lint bench clean

setup: $(STAMP)

$(STAMP): pyproject.toml constraints.txt apt-packages.txt scripts/setup.sh
	@bash scripts/setup.sh

run: $(STAMP)
	$(VENV)/bin/strokelab demo --out out/demo

lint: $(STAMP)
	$(VENV)/bin/ruff check .

test: $(STAMP) lint
	$(PY) -m pytest

bench: $(STAMP)
	$(PY) bench/fluid.py
	$(PY) bench/swim.py
	$(PY) bench/track.py
	$(PY) bench/render.py
	$(PY) bench/report_video.py
	cd bench && ../$(PY) analyze.py
	$(PY) bench/sweep.py
	$(PY) bench/web.py

clean:
	rm -rf $(VENV) .pytest_cache .ruff_cache
