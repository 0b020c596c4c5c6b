"""Shared fixtures: the shipped configs, and small variations of them written to tmp files."""

from __future__ import annotations

import pytest

from sim.body import build_body
from sim.config import SwimmerConfig, WaterConfig, sample_configs_dir


@pytest.fixture(scope="session")
def swimmer_cfg() -> SwimmerConfig:
    return SwimmerConfig.load()


@pytest.fixture(scope="session")
def water_cfg() -> WaterConfig:
    return WaterConfig.load()


@pytest.fixture(scope="session")
def body(swimmer_cfg):
    return build_body(swimmer_cfg)


@pytest.fixture
def edited_config(tmp_path):
    """Copy a shipped config with one text replacement; return (path, line of the change)."""

    def edit(name: str, old: str, new: str):
        text = (sample_configs_dir() / name).read_text()
        assert text.count(old) == 1, f"{old!r} must occur once in {name}"
        line = text[: text.index(old)].count("\n") + 1
        path = tmp_path / name
        path.write_text(text.replace(old, new))
        return path, line

    return edit
