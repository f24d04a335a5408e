"""The views every results object shares: table, dict, DataFrame, plot, save and load.

A results object is a frozen dataclass that holds SI arrays and names. It declares its tabular
view once, :meth:`Results.columns` (units in every header), and its ``--json`` payload,
:meth:`Results.payload`; everything else is derived here:

- ``table()``: a :class:`ResultTable` (title + columns) that prints in a terminal (rich) and in
  Jupyter (``_repr_html_``); the CLI prints exactly this.
- ``to_dict()``: the CLI's JSON document, ``{"kind", "schema_version", **payload}``.
- ``to_dataframe()``: the columns as a pandas DataFrame (pandas imported on call, optional).
- ``plot()``: the CLI's figure, drawn by ``report/plots`` (matplotlib imported on call), never
  shown; it returns a :class:`PlotHandle` (the figure, its axes, the lines on each). A kind whose
  figure can go into the caller's axes takes ``plot(ax=...)`` and draws there; a kind that lays
  out panels of its own takes no ``ax``.
- ``save(path)`` / :func:`load`: the whole object, by suffix (``.json`` or ``.npz``), rebuilt
  field by field with its class.

Naming rule for every results object: stored data and argument-free views are attributes or
properties (``frequencies_hz``, ``mobility``); anything that takes arguments is a method
(``scaled_shapes(refer_to)``, ``response(quantity, dof)``).

This module imports numpy only; pandas, matplotlib and the file writers are imported inside the
methods that need them. These lazy imports of ``report/`` (tables, plots, writers, ``to_uff()``)
are the one arrow of the package that runs back up, deliberately, as python-control's and
scikit-rf's do: the views stay with their results, the drawing and writing stay in report/.
"""

from __future__ import annotations

import dataclasses
import html
import io
import json
import math
import os
import stat
import zipfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from ..errors import DrivetrainError

SCHEMA_VERSION = 1
#: modules that define results classes: :func:`load` imports them, so a file written by one
#: process reads back in another that has not yet imported its class
#: every module that defines a results kind: :func:`load` imports them all, so that a fresh
#: process reads back any kind (tests/test_load_results.py finds them by their source)
RESULTS_MODULES = (
    "drivetrain_cli.analysis.checks",
    "drivetrain_cli.analysis.clutch_results",
    "drivetrain_cli.analysis.model_compare",
    "drivetrain_cli.analysis.excitation",
    "drivetrain_cli.analysis.frf",
    "drivetrain_cli.analysis.gear_table",
    "drivetrain_cli.analysis.hb.results",
    "drivetrain_cli.analysis.modal",
    "drivetrain_cli.analysis.order_rattle",
    "drivetrain_cli.analysis.orders",
    "drivetrain_cli.analysis.design_compare",
    "drivetrain_cli.analysis.statespace",
    "drivetrain_cli.analysis.study_results",
    "drivetrain_cli.analysis.sweep",
    "drivetrain_cli.analysis.time.simulation",
    "drivetrain_cli.analysis.time.steady_states",
    "drivetrain_cli.analysis.tune",
    "drivetrain_cli.analysis.tune_objective",
    "drivetrain_cli.analysis.tune_pareto",
    "drivetrain_cli.analysis.time.runup",
    "drivetrain_cli.analysis.validation",
)
_REGISTRY: dict[str, type] = {}
_EXTRA: list[type] = []


class ResultsError(DrivetrainError):
    """A results file that cannot be read back, or a missing optional dependency."""


@dataclass(frozen=True)
class ResultTable:
    """A titled table of named columns (units in the names), as the CLI prints it.

    digits : significant digits of the floats shown. notes : lines printed under the table.
    more : further tables printed after this one (a second view of the same results).
    formats : column name → format spec of its numbers (``"+.3f"``), shown as that text.
    """

    title: str
    columns: Mapping[str, Sequence[Any]]
    digits: int = 4
    notes: tuple[str, ...] = ()
    more: tuple[ResultTable, ...] = ()
    formats: Mapping[str, str] = dataclasses.field(default_factory=dict)

    @property
    def rows(self) -> list[tuple[Any, ...]]:
        names = list(self.columns)
        count = len(self.columns[names[0]]) if names else 0
        return [tuple(self.columns[n][r] for n in names) for r in range(count)]

    def __rich__(self) -> Any:
        from rich.console import Group
        from rich.markup import escape

        from ..report.tables import table
        from ..report.text import printable

        parts = [table(self.title, self.columns, digits=self.digits, formats=self.formats)]
        parts += [escape(printable(n, newlines=True)) for n in self.notes]
        return Group(*parts, *self.more) if len(parts) > 1 or self.more else parts[0]

    def __str__(self) -> str:
        """The table as plain text, as the CLI prints it (for ``print`` in a script)."""
        from rich.console import Console

        console = Console(width=120, color_system=None, force_terminal=False)
        with console.capture() as captured:
            console.print(self)
        return captured.get().rstrip()

    def _repr_html_(self, max_rows: int = 50) -> str:
        head = "".join(f"<th>{html.escape(str(n))}</th>" for n in self.columns)
        specs = [self.formats.get(n) for n in self.columns]
        body = "".join(
            "<tr>"
            + "".join(
                f"<td>{html.escape(_cell(v) if f is None else format(v, f))}</td>"
                for v, f in zip(row, specs, strict=True)
            )
            + "</tr>"
            for row in self.rows[:max_rows]
        )
        more = len(self.rows) - max_rows
        tail = f"<p>… {more} more rows</p>" if more > 0 else ""
        notes = "".join(f"<p>{html.escape(n)}</p>" for n in self.notes)
        return (
            f"<p><b>{html.escape(self.title)}</b></p><table><thead><tr>{head}</tr></thead>"
            f"<tbody>{body}</tbody></table>{tail}{notes}"
            + "".join(t._repr_html_(max_rows) for t in self.more)
        )


def _cell(value: Any) -> str:
    if isinstance(value, float | np.floating):
        return f"{float(value):.6g}"
    return str(value)


@dataclass(frozen=True)
class PlotHandle:
    """What :meth:`Results.plot` drew: the Figure, the Axes drawn into and the lines of each
    (one tuple per Axes), as python-control's plots return. ``savefig`` is the Figure's."""

    figure: Any
    axes: tuple[Any, ...]
    lines: tuple[tuple[Any, ...], ...]

    @classmethod
    def of(cls, figure: Any, ax: Any = None) -> PlotHandle:
        """The handle of ``figure``: the Axes ``ax`` (one or an array) if given, else all."""
        axes = tuple(figure.axes) if ax is None else tuple(np.ravel(np.asarray(ax, dtype=object)))
        return cls(figure, axes, tuple(tuple(a.lines) for a in axes))

    def savefig(self, *args: Any, **kwargs: Any) -> None:
        """``matplotlib.figure.Figure.savefig`` of :attr:`figure`."""
        self.figure.savefig(*args, **kwargs)


class Results:
    """Base of the frozen results dataclasses; subclasses set ``kind`` and the two views."""

    kind: ClassVar[str] = ""

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        if cls.kind:
            _REGISTRY[cls.kind] = cls

    # --- what a subclass declares -------------------------------------------------------------

    @property
    def title(self) -> str:
        """One line naming the model and the analysis."""
        return self.kind

    def columns(self) -> dict[str, Sequence[Any]]:
        """The tabular view: named columns of equal length, units in the names."""
        raise NotImplementedError

    def payload(self) -> dict[str, Any]:
        """The JSON payload (plain types once passed through ``to_jsonable``), SI units."""
        return {name: list(values) for name, values in self.columns().items()}

    def _figure(self) -> Any:
        """The matplotlib Figure :meth:`plot` returns the handle of."""
        raise ResultsError(f"{self.kind} results have no figure")

    def csv_tables(self) -> dict[str, Mapping[str, Sequence[Any]]]:
        """The CSV files the CLI writes, by file name: named columns, units in the names."""
        return {f"{self.kind}.csv": self.columns()}

    # --- views derived from those ---------------------------------------------------------------

    def table(self) -> ResultTable:
        """The rows the CLI prints, with their title."""
        return ResultTable(self.title, self.columns())

    def to_dict(self) -> dict[str, Any]:
        """The CLI's ``--json`` document."""
        from ..report.export import to_jsonable

        document = {"kind": self.kind, "schema_version": SCHEMA_VERSION, **self.payload()}
        return to_jsonable(document)  # type: ignore[return-value]

    def to_dataframe(self) -> Any:
        """The table as a pandas DataFrame (pandas is optional: ``pip install pandas``)."""
        try:
            import pandas as pd
        except ImportError:
            raise ResultsError(
                "to_dataframe() needs pandas, an optional dependency: pip install pandas "
                "(or pip install 'drivetrain-cli[pandas]')"
            ) from None
        return pd.DataFrame({k: list(v) for k, v in self.columns().items()})

    def plot(self) -> PlotHandle:
        """The CLI's figure of these results, never shown: its :class:`PlotHandle`."""
        return PlotHandle.of(self._figure())

    def to_csv(self, path: str | Path, table: str | None = None) -> Path:
        """Write one of :meth:`csv_tables` (by file name; default the first) to ``path``, as
        the CLI writes it (floats that read back exactly)."""
        from ..report.export import csv_bytes

        tables = self.csv_tables()
        name = table or next(iter(tables))
        if name not in tables:
            raise ResultsError(f"no table {name!r}; {self.kind} has {', '.join(tables)}")
        path = Path(path)
        path.write_bytes(csv_bytes(tables[name]))
        return path

    def save(self, path: str | Path) -> Path:
        """Write the whole object to ``path`` (``.json`` or ``.npz``); :func:`load` reads it."""
        path = Path(path)
        state: dict[str, Any] = {
            "kind": self.kind,
            "schema_version": SCHEMA_VERSION,
            "state": encode(self),
        }
        if path.suffix == ".json":
            path.write_text(json.dumps(state, allow_nan=False))
        elif path.suffix == ".npz":
            arrays: dict[str, np.ndarray] = {}
            state["state"] = _split_arrays(state["state"], arrays)
            np.savez_compressed(path, __state__=np.array(json.dumps(state)), **arrays)
        else:
            raise ResultsError(f"cannot save to {path.name!r}: use a .json or .npz file")
        return path

    def __repr__(self) -> str:
        columns = self.columns()
        rows = len(next(iter(columns.values()))) if columns else 0
        return f"<{type(self).__name__} {self.title!r}: {rows} rows × {len(columns)} columns>"

    def _repr_html_(self) -> str:
        return self.table()._repr_html_()


MAX_LOAD_BYTES = 1 << 30
"""The most bytes a results file may hold or declare (its arrays as loaded) [B]: 1 GiB."""

ARRAY_KINDS = "biufcU"
"""numpy dtype kinds a results file may hold: numbers, booleans and text (no object, void)."""


def load(path: str | Path) -> Results:
    """Read a results object written by :meth:`Results.save`.

    Anything else is a :class:`ResultsError` that names the file: a file that is not regular,
    larger than :data:`MAX_LOAD_BYTES` (or, in an .npz, arrays that declare more, checked from
    their headers before any is read), a dtype outside :data:`ARRAY_KINDS`, a shape that does
    not hold its data, fields the class does not take, or nesting too deep to decode.
    """
    path = Path(path)
    try:
        if path.suffix not in (".npz", ".json"):
            raise ResultsError(f"cannot load {path.name!r}: use a .json or .npz file")
        raw = _read_capped(path)
        if path.suffix == ".npz":
            _check_npz(raw, path)
            with np.load(io.BytesIO(raw), allow_pickle=False) as data:
                state = json.loads(str(data["__state__"]))
                _expect(state, dict, "the document")
                state["state"] = _join_arrays(state["state"], data)
        else:
            state = json.loads(raw.decode("utf-8"))
        _expect(state, dict, "the document")
        import importlib

        for module in RESULTS_MODULES:
            importlib.import_module(module)
        kind = state.get("kind")
        if not isinstance(kind, str) or kind not in _REGISTRY:
            raise ResultsError(
                f"{path}: unknown results kind {_short(kind)}; known: {sorted(_REGISTRY)}"
            )
        if state.get("schema_version") != SCHEMA_VERSION:
            raise ResultsError(
                f"{path}: schema_version {_short(state.get('schema_version'))}; this drivetrain "
                f"reads {SCHEMA_VERSION}"
            )
        result = decode(state.get("state"))
        _expect(result, _REGISTRY[kind], f"its state (a {kind} results object)")
        return result
    except ResultsError as exc:
        text = str(exc)
        raise ResultsError(text if text.startswith(str(path)) else f"{path}: {text}") from None
    except RecursionError:
        raise ResultsError(f"{path}: nested too deeply to be a drivetrain results file") from None
    except (OSError, EOFError, zipfile.BadZipFile) as exc:
        raise ResultsError(f"cannot read {path}: {exc}") from None
    except (DrivetrainError, ValueError, TypeError, KeyError, AttributeError, IndexError) as exc:
        raise ResultsError(
            f"{path}: not a drivetrain results file ({type(exc).__name__}: {_cut(str(exc))})"
        ) from None


def _short(value: object, limit: int = 200) -> str:
    """``value``'s repr cut to ``limit`` characters, for a message."""
    return _cut(repr(value), limit)


def _cut(text: str, limit: int = 200) -> str:
    return text if len(text) <= limit else text[:limit] + "…"


def _expect(value: object, kind: type, what: str) -> None:
    if not isinstance(value, kind):
        raise ResultsError(f"{what} is a {type(value).__name__}, not a {kind.__name__}")


def _read_capped(path: Path) -> bytes:
    """A regular file's bytes, at most :data:`MAX_LOAD_BYTES` (a FIFO is opened without
    blocking and refused, as is a device)."""
    fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    with os.fdopen(fd, "rb") as handle:
        if not stat.S_ISREG(os.fstat(handle.fileno()).st_mode):
            raise ResultsError("not a regular file")
        raw = handle.read(MAX_LOAD_BYTES + 1)
    if len(raw) > MAX_LOAD_BYTES:
        raise ResultsError(f"larger than {MAX_LOAD_BYTES} bytes, the most a results file may be")
    return raw


def _check_npz(raw: bytes, path: Path) -> None:
    """Every array of an .npz: a number or text dtype, and its declared size (shape × item
    size, read from the .npy header, NEP 1) what its member holds; all within the cap."""
    total = 0
    with zipfile.ZipFile(io.BytesIO(raw)) as archive:
        for info in archive.infolist():
            with archive.open(info) as member:
                version = np.lib.format.read_magic(member)
                read = (
                    np.lib.format.read_array_header_1_0
                    if version == (1, 0)
                    else np.lib.format.read_array_header_2_0
                )
                shape, _, dtype = read(member)
                start = member.tell()
            if dtype.hasobject or dtype.kind not in ARRAY_KINDS:
                raise ResultsError(f"array {info.filename!r} has dtype {dtype}, not a number")
            size = dtype.itemsize * math.prod(shape)
            total += size
            if total > MAX_LOAD_BYTES:
                raise ResultsError(
                    f"array {info.filename!r} declares shape {shape} of {dtype} ({size} bytes); "
                    f"a results file may hold at most {MAX_LOAD_BYTES} bytes"
                )
            if start + size != info.file_size:
                raise ResultsError(
                    f"array {info.filename!r} declares shape {shape} of {dtype} ({size} bytes) "
                    f"but holds {info.file_size - start}"
                )


def serializable(cls: type) -> type:
    """Class decorator: allow a helper dataclass (not a Results) inside saved results."""
    _EXTRA.append(cls)
    return cls


def _classes() -> dict[str, type]:
    """Dataclasses that may appear inside a results object, by qualified name."""
    from ..model import elements, network, spring, system

    found: dict[str, type] = {}
    for module in (elements, network, spring, system):
        for value in vars(module).values():
            if dataclasses.is_dataclass(value) and isinstance(value, type):
                found[f"{value.__module__}.{value.__qualname__}"] = value
    for cls in [*_REGISTRY.values(), *_EXTRA]:
        found[f"{cls.__module__}.{cls.__qualname__}"] = cls
    return found


def encode(value: Any) -> Any:
    """JSON-ready form: dataclasses as {"__class__", "fields"}, arrays as {"__array__"}."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        cls = type(value)
        fields = {
            f.name: encode(getattr(value, f.name)) for f in dataclasses.fields(value) if f.init
        }
        return {"__class__": f"{cls.__module__}.{cls.__qualname__}", "fields": fields}
    if isinstance(value, np.ndarray):
        if np.iscomplexobj(value):
            return {
                "__array__": "complex",
                "shape": list(value.shape),
                "re": value.real.ravel().tolist(),
                "im": value.imag.ravel().tolist(),
            }
        return {"__array__": str(value.dtype), "shape": list(value.shape), "data": value.tolist()}
    if isinstance(value, np.generic):
        return encode(value.item())
    if isinstance(value, tuple):
        return {"__tuple__": [encode(v) for v in value]}
    if isinstance(value, list):
        return [encode(v) for v in value]
    if isinstance(value, Mapping):
        return {"__dict__": [[encode(k), encode(v)] for k, v in value.items()]}
    if isinstance(value, float) and not np.isfinite(value):
        return {"__float__": repr(value)}
    if isinstance(value, complex):
        return {"__complex__": [encode(value.real), encode(value.imag)]}
    return value


def decode(value: Any, classes: dict[str, type] | None = None) -> Any:
    """Inverse of :func:`encode`."""
    classes = classes if classes is not None else _classes()
    if isinstance(value, list):
        return [decode(v, classes) for v in value]
    if not isinstance(value, dict):
        return value
    if "__class__" in value:
        name = value["__class__"]
        if name not in classes:
            raise ResultsError(f"cannot rebuild {name!r}: not a drivetrain results class")
        fields = {k: decode(v, classes) for k, v in value["fields"].items()}
        return classes[name](**fields)
    if "__array__" in value:
        shape = _shape(value["shape"])
        if value["__array__"] == "complex":
            re = np.asarray(value["re"], dtype=float)
            im = np.asarray(value["im"], dtype=float)
            return (re + 1j * im).reshape(shape)
        dtype = np.dtype(value["__array__"])
        if dtype.hasobject or dtype.kind not in ARRAY_KINDS or dtype.itemsize > 1 << 16:
            raise ResultsError(f"array dtype {_short(value['__array__'])} is not a number or text")
        return np.asarray(value["data"], dtype=dtype).reshape(shape)
    if "__tuple__" in value:
        return tuple(decode(v, classes) for v in value["__tuple__"])
    if "__dict__" in value:
        return {decode(k, classes): decode(v, classes) for k, v in value["__dict__"]}
    if "__float__" in value:
        return float(value["__float__"])
    if "__complex__" in value:
        re, im = (decode(v, classes) for v in value["__complex__"])
        return complex(re, im)
    raise ResultsError(f"cannot decode {sorted(value)}")


def _shape(value: object) -> tuple[int, ...]:
    """An array's shape from a results file: a list of at most 32 integers >= 0."""
    if not (isinstance(value, list) and len(value) <= 32):
        raise ResultsError(f"array shape {_short(value)} is not a list of sizes")
    if not all(type(n) is int and n >= 0 for n in value):
        raise ResultsError(f"array shape {_short(value)} is not a list of sizes")
    return tuple(value)


def _split_arrays(value: Any, arrays: dict[str, np.ndarray]) -> Any:
    """Move encoded arrays out of ``value`` into ``arrays`` (for .npz), leaving references."""
    if isinstance(value, list):
        return [_split_arrays(v, arrays) for v in value]
    if not isinstance(value, dict):
        return value
    if "__array__" in value:
        key = f"a{len(arrays)}"
        arrays[key] = decode(value, {})
        return {"__npz__": key}
    return {k: _split_arrays(v, arrays) for k, v in value.items()}


def _join_arrays(value: Any, data: Any) -> Any:
    """Inverse of :func:`_split_arrays`: references back to encoded arrays."""
    if isinstance(value, list):
        return [_join_arrays(v, data) for v in value]
    if not isinstance(value, dict):
        return value
    if "__npz__" in value:
        return encode(np.asarray(data[value["__npz__"]]))
    return {k: _join_arrays(v, data) for k, v in value.items()}
