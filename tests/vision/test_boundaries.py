"""The architecture's hard rule: sim and vision never import each other (nor vision MuJoCo);
common, which both use, imports neither."""

from __future__ import annotations

import ast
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
