"""The one writer of files: CSV, JSON and figures, staged in memory and written atomically.

Nothing touches the disk until every output of a run has been produced; then each file goes to a
temporary name in the output folder and is renamed into place, so a failed run leaves no partial
files and a reader never sees half a file.
"""

from __future__ import annotations

import io
import json
import math
import os
import tempfile
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from ..errors import DrivetrainError


def fmt(value: float) -> str:
    """Shortest text that reads back to the same float (``repr``), 'nan' and 'inf' spelled out."""
    value = float(value)
    if math.isnan(value):
        return "nan"
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return repr(value)


def csv_bytes(columns: Mapping[str, Sequence[float] | np.ndarray | Sequence[str]]) -> bytes:
    """A CSV with one column per entry; floats round-trip exactly."""
    names = list(columns)
    data = [list(columns[n]) for n in names]
    rows = len(data[0]) if data else 0
    if any(len(d) != rows for d in data):
        raise ValueError("CSV columns differ in length")
    out = io.StringIO()
    out.write(",".join(_quote(n) for n in names) + "\n")
    for r in range(rows):
        out.write(",".join(_cell(d[r]) for d in data) + "\n")
    return out.getvalue().encode()


def _cell(value: object) -> str:
    if isinstance(value, str):
        return _quote(value)
    if isinstance(value, int | np.integer) and not isinstance(value, bool):
        return str(int(value))
    return fmt(float(value))  # type: ignore[arg-type]


def _quote(text: str) -> str:
    return '"' + text.replace('"', '""') + '"' if any(c in text for c in ',"\n') else text


def to_jsonable(value: object) -> object:
    """numpy arrays and scalars to lists and floats, recursively; NaN and ±inf become null."""
    if isinstance(value, np.ndarray):
        return [to_jsonable(v) for v in value.tolist()]
    if isinstance(value, Mapping):
        return {str(k): to_jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [to_jsonable(v) for v in value]
    if isinstance(value, float | np.floating):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, np.integer):
        return int(value)
    return value


def json_text(value: object) -> str:
    """JSON with full float precision (repr), stable key order as given."""
    return json.dumps(to_jsonable(value), indent=2, allow_nan=False) + "\n"


def figure_bytes(figure: object, fmt_: str = "png") -> bytes:
    """Render a matplotlib figure with fixed metadata, so the bytes repeat from run to run."""
    import matplotlib

    buffer = io.BytesIO()
    metadata = {"Software": None} if fmt_ == "png" else {"Date": None, "Creator": None}
    with matplotlib.rc_context({"svg.hashsalt": "drivetrain"}):
        figure.savefig(buffer, format=fmt_, metadata=metadata, dpi=120)  # type: ignore[attr-defined]
    import matplotlib.pyplot as plt

    plt.close(figure)  # type: ignore[arg-type]
    return buffer.getvalue()


class Outputs:
    """Files of one run, staged in memory and written together by :meth:`commit`."""

    def __init__(self) -> None:
        self.files: dict[str, bytes] = {}

    def add(self, name: str, content: bytes | str) -> None:
        if Path(name).name != name or name.startswith("."):
            raise ValueError(f"output name {name!r} must be a plain file name")
        self.files[name] = content.encode() if isinstance(content, str) else content

    def commit(self, folder: Path) -> list[Path]:
        """Write every staged file into ``folder`` atomically; returns the paths written.

        Two phases: every file goes to a temporary name first, then all are renamed into place,
        so a failure while writing (disk full, permissions) leaves the folder as it was. Only the
        staged names are touched; a name held by a folder or a link stops the run before anything
        is written. The folder is created only here.
        """
        targets = [folder / name for name in self.files]
        for target in targets:
            if target.is_symlink() or (target.exists() and not target.is_file()):
                raise DrivetrainError(
                    f"{target} exists and is not a regular file; not replacing it"
                )
        folder.mkdir(parents=True, exist_ok=True)
        mode = 0o666 & ~_umask()
        staged: list[str] = []
        try:
            for name, content in self.files.items():
                fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{name}.", suffix=".tmp")
                staged.append(tmp)
                os.fchmod(fd, mode)  # mkstemp makes 0600; give the usual permissions
                with os.fdopen(fd, "wb") as handle:
                    handle.write(content)
            for tmp, target in zip(staged, targets, strict=True):
                os.replace(tmp, target)
        finally:
            for tmp in staged:
                Path(tmp).unlink(missing_ok=True)
        return targets


def _umask() -> int:
    """The process umask (reading it means setting it; it is put back at once)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def junit_xml(suites: Sequence[tuple[str, Sequence[tuple[str, str, str]]]]) -> bytes:
    """JUnit XML for CI systems: one test suite per config, one test case per check.

    ``suites`` holds (suite name, cases), each case (name, status, message) with status
    'passed', 'failed' (a ``<failure>``) or anything else (an ``<error>``). No timestamps, so
    the bytes repeat from run to run.
    """
    import xml.etree.ElementTree as ET

    root = ET.Element("testsuites", name="drivetrain")
    totals = {"tests": 0, "failures": 0, "errors": 0}
    for suite_name, cases in suites:
        failures = sum(status == "failed" for _, status, _ in cases)
        errors = sum(status not in ("passed", "failed") for _, status, _ in cases)
        suite = ET.SubElement(
            root,
            "testsuite",
            name=suite_name,
            tests=str(len(cases)),
            failures=str(failures),
            errors=str(errors),
        )
        for name, status, message in cases:
            case = ET.SubElement(suite, "testcase", classname=suite_name, name=name)
            if status == "failed":
                ET.SubElement(case, "failure", message=message, type="design check").text = message
            elif status != "passed":
                ET.SubElement(case, "error", message=message, type=status).text = message
        totals["tests"] += len(cases)
        totals["failures"] += failures
        totals["errors"] += errors
    root.attrib.update({k: str(v) for k, v in totals.items()})
    ET.indent(root)
    return ET.tostring(root, encoding="utf-8", xml_declaration=True) + b"\n"
