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
    """numpy arrays and scalars to lists and floats, recursively."""
    if isinstance(value, np.ndarray):
        return [to_jsonable(v) for v in value.tolist()]
    if isinstance(value, Mapping):
        return {str(k): to_jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [to_jsonable(v) for v in value]
    if isinstance(value, np.floating):
        return float(value)
    if isinstance(value, np.integer):
        return int(value)
    return value


def json_text(value: object) -> str:
    """JSON with full float precision (repr), stable key order as given."""
    return json.dumps(to_jsonable(value), indent=2, allow_nan=True) + "\n"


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
        """Write every staged file into ``folder`` atomically; returns the paths written."""
        folder.mkdir(parents=True, exist_ok=True)
        written = []
        for name, content in self.files.items():
            target = folder / name
            fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{name}.", suffix=".tmp")
            try:
                with os.fdopen(fd, "wb") as handle:
                    handle.write(content)
                os.replace(tmp, target)
            except BaseException:
                Path(tmp).unlink(missing_ok=True)
                raise
            written.append(target)
        return written
