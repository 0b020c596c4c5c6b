"""The architecture's hard rule: sim and vision never import each other (nor vision MuJoCo);
common, which both use, imports neither."""

from __future__ import annotations

import ast
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _imports(package: str) -> set[str]:
    found = set()
    for path in (ROOT / package).rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                found |= {a.name.split(".")[0] for a in node.names}
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                found.add(node.module.split(".")[0])
    return found


@pytest.mark.parametrize(("package", "forbidden"), [
    ("sim", {"vision", "app"}),
    ("vision", {"sim", "app", "mujoco"}),
    ("common", {"sim", "vision", "app", "mujoco", "cv2"}),
])
def test_package_boundaries(package, forbidden):
    assert not _imports(package) & forbidden


def test_importing_vision_reads_no_config(tmp_path):
    """`vision/keypoints.py` read skeleton.yaml at import, so `import vision.pose` failed where
    the configs were not found. Every vision module imports with an empty configs folder; the
    skeleton is read when first asked for."""
    code = ("import pkgutil, importlib, vision\n"
            "for m in pkgutil.walk_packages(vision.__path__, 'vision.'):\n"
            "    importlib.import_module(m.name)\n"
            "from vision import keypoints\n"
            "try:\n"
            "    keypoints.SKELETON\n"
            "except Exception as e:\n"
            "    print(type(e).__name__, e)\n")
    empty = tmp_path / "configs"
    empty.mkdir()
    run = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True,
                         text=True, timeout=120, check=False,
                         env={**os.environ, "STROKELAB_CONFIGS": str(empty),
                              "PYTHONPATH": str(ROOT)})
    assert run.returncode == 0, run.stderr
    assert run.stdout == f"ConfigError {empty / 'skeleton.yaml'}: no such config file\n"


def test_vision_finds_configs_only_through_common_paths():
    """No path arithmetic of its own (``__file__``, ``parents[``): the configs are found through
    common.paths.sample_configs_dir, which resolves them once for installed and repo use."""
    offenders = [f"{p.relative_to(ROOT)}:{i}" for p in (ROOT / "vision").rglob("*.py")
                 for i, line in enumerate(p.read_text().splitlines(), 1)
                 if "__file__" in line or "parents[" in line]
    assert offenders == []
