"""Print a pip constraints file that pins every dependency of pyproject.toml (the runtime ones
and the ``test`` extra) to its declared floor: ``name>=X`` becomes ``name==X``, an exact pin
stays, and a dependency without a floor is an error (CI must not test an unknown version).

Usage: ``python .ci/lowest.py > lowest.txt`` then ``pip install -c lowest.txt '.[test]'``.
"""

from __future__ import annotations

import re
import sys
import tomllib
from pathlib import Path

# name, optional [extras], then the one version clause: >= (a floor) or == (a pin)
SPEC = re.compile(r"^\s*([A-Za-z0-9_.-]+)\s*(\[[^\]]*\])?\s*(>=|==)\s*([0-9][0-9A-Za-z.]*)\s*$")


def floors(pyproject: Path) -> list[str]:
    """``name==version`` for each dependency, in pyproject's order."""
    project = tomllib.loads(pyproject.read_text(encoding="utf-8"))["project"]
    pins = []
    for requirement in [*project["dependencies"], *project["optional-dependencies"]["test"]]:
        match = SPEC.match(requirement)
        if match is None:
            raise SystemExit(f"{pyproject}: {requirement!r} has no single floor (name>=X)")
        name, _, _, version = match.groups()
        pins.append(f"{name}=={version}")
    return pins


if __name__ == "__main__":
    root = Path(__file__).resolve().parents[1]
    sys.stdout.write("".join(f"{pin}\n" for pin in floors(root / "pyproject.toml")))
