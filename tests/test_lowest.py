"""CI's second run installs every dependency at its declared floor (.ci/lowest.py): each
runtime and test dependency of pyproject.toml has exactly one, and the constraints pin it."""

from __future__ import annotations

import importlib.util
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / ".ci" / "lowest.py"


def _lowest():
    spec = importlib.util.spec_from_file_location("lowest", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_dependency_is_pinned_at_its_floor() -> None:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    declared = [*project["dependencies"], *project["optional-dependencies"]["test"]]
    out = subprocess.run(
        [sys.executable, str(SCRIPT)], capture_output=True, text=True, check=True
    ).stdout
    pins = out.splitlines()
    assert len(pins) == len(declared)
    for requirement, pin in zip(declared, pins, strict=True):
        name, version = pin.split("==")
        assert re.fullmatch(
            rf"{re.escape(name)}(\[[^\]]*\])?(>=|==){re.escape(version)}", requirement
        )


def test_a_dependency_without_a_floor_is_refused(tmp_path: Path) -> None:
    text = (ROOT / "pyproject.toml").read_text().replace('"pyyaml>=6.0"', '"pyyaml"')
    (tmp_path / "pyproject.toml").write_text(text)
    with pytest.raises(SystemExit, match="'pyyaml' has no single floor"):
        _lowest().floors(tmp_path / "pyproject.toml")
