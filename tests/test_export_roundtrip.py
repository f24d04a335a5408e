"""Every output reads back to the same floats, bit for bit: CSV, JSON (indented and compact
arrays) and npz, from the writers and from the CLI end to end; the vectorised CSV writer gives
the bytes of the per-cell one."""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path

import numpy as np
import orjson
from hypothesis import given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from drivetrain_cli.cli import app
from drivetrain_cli.report.export import (
    JSON_INLINE,
    csv_bytes,
    float_texts,
    fmt,
    json_text,
    npz_bytes,
)

runner = CliRunner()
ROOT = Path(__file__).resolve().parents[1]
RWD = ROOT / "configs" / "rwd_propshaft.yaml"

floats = st.floats(allow_nan=True, allow_infinity=True, width=64)


def same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return a.shape == b.shape and bool(np.all(a.view(np.int64) == b.view(np.int64)))


def per_cell_csv(columns: dict) -> bytes:
    """One call per cell: a finite float as orjson writes that one number, else ``fmt``."""
    names = list(columns)
    data = [list(columns[n]) for n in names]

    def cell(v: object) -> str:
        if isinstance(v, str):
            return f'"{v}"' if "," in v else v
        if isinstance(v, int | np.integer) and not isinstance(v, bool):
            return str(int(v))
        if isinstance(v, float) and math.isfinite(v):
            return orjson.dumps(float(v)).decode()
        return fmt(float(v))

    lines = [",".join(names)] + [",".join(cell(d[r]) for d in data) for r in range(len(data[0]))]
    return ("\n".join(lines) + "\n").encode()


@settings(max_examples=200, deadline=None)
@given(st.lists(floats, min_size=1, max_size=40))
def test_csv_round_trips_every_float(values: list[float]) -> None:
    x = np.array(values)
    text = csv_bytes({"x": x, "n": list(range(x.size)), "s": ["a,b"] * x.size})
    rows = list(csv.reader(io.StringIO(text.decode())))
    back = np.array([float(r[0]) for r in rows[1:]])
    finite = np.isfinite(x)
    assert same_bits(back[finite], x[finite])
    assert np.array_equal(np.isnan(back), np.isnan(x))
    assert np.array_equal(np.isinf(back), np.isinf(x))
    assert np.array_equal(back[np.isinf(back)], x[np.isinf(x)])
    assert [r[2] for r in rows[1:]] == ["a,b"] * x.size


@settings(max_examples=100, deadline=None)
@given(st.lists(floats, min_size=1, max_size=10_000 // 100))
def test_csv_bytes_equal_the_per_cell_writer(values: list[float]) -> None:
    x = np.array(values)
    columns = {
        "f": x,
        "i": np.arange(x.size),
        "l": [float(v) for v in values],
        "b": [True] * x.size,
    }
    assert csv_bytes(columns) == per_cell_csv(columns)


@settings(max_examples=100, deadline=None)
@given(st.lists(st.floats(allow_nan=False, allow_infinity=False), min_size=0, max_size=200))
def test_json_round_trips_short_and_long_arrays(values: list[float]) -> None:
    x = np.array(values, dtype=float)
    text = json_text({"x": x, "nested": {"y": x[:3], "m": [x, "label"]}, "k": 3})
    back = json.loads(text)
    assert same_bits(np.array(back["x"], dtype=float), x)
    assert same_bits(np.array(back["nested"]["m"][0], dtype=float), x)
    assert back["nested"]["m"][1] == "label" and back["k"] == 3
    long_inline = x.size > JSON_INLINE
    on_one_line = '"x": [' + ", ".join(float_texts(x)) + "]"
    assert (on_one_line in text) == long_inline or x.size == 0


def test_json_writes_nonfinite_as_null_in_long_arrays() -> None:
    x = np.linspace(0.0, 1.0, 100)
    x[[3, 50]] = [np.nan, np.inf]
    back = json.loads(json_text({"x": x}))["x"]
    assert back[3] is None and back[50] is None
    assert same_bits(
        np.array([v for k, v in enumerate(back) if k not in (3, 50)]), np.delete(x, [3, 50])
    )


def test_npz_round_trips_and_repeats() -> None:
    arrays = {"frequency_hz": np.geomspace(0.1, 1e4, 1000), "Y_ab [rad/s/(N*m)]": np.arange(5.0)}
    blob = npz_bytes(arrays)
    assert blob == npz_bytes(arrays)  # no timestamps
    with np.load(io.BytesIO(blob)) as loaded:
        for name, array in arrays.items():
            assert same_bits(loaded[name], array)


def test_frf_outputs_agree_bit_for_bit(tmp_path: Path) -> None:
    """frf.csv, frf.npz and the --json payload carry the same floats."""
    args = ["frf", str(RWD), "--no-plots", "--points", "400", "--log", "--fmin", "0.5"]
    a = runner.invoke(app, [*args, "--json", "--out", str(tmp_path / "csv")])
    assert a.exit_code == 0, a.output
    b = runner.invoke(app, [*args, "--format", "npz", "--out", str(tmp_path / "npz")])
    assert b.exit_code == 0, b.output
    payload = json.loads(a.stdout)
    rows = list(csv.reader(io.StringIO((tmp_path / "csv" / "frf.csv").read_text())))
    table = {name: np.array([float(r[k]) for r in rows[1:]]) for k, name in enumerate(rows[0])}
    with np.load(tmp_path / "npz" / "frf.npz") as archive:
        npz = dict(archive)
    assert list(npz) == rows[0]
    for name in rows[0]:
        assert same_bits(npz[name], table[name]), name
    assert same_bits(np.array(payload["frequency_hz"]), table["frequency_hz"])
    exc = payload["excitation"]
    for r, values in payload["mobility"].items():
        assert same_bits(np.array(values["abs"]), table[f"Y_{r}{exc}_abs [rad/s/(N*m)]"])
        assert same_bits(np.array(values["deg"]), table[f"Y_{r}{exc}_deg [deg]"])


def test_modes_csv_round_trips(tmp_path: Path) -> None:
    from drivetrain_cli.analysis import solve_modes
    from drivetrain_cli.config import load
    from drivetrain_cli.model import assemble

    result = runner.invoke(app, ["modes", str(RWD), "--no-plots", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    modal = solve_modes(assemble(load(RWD).network()))
    rows = list(csv.reader(io.StringIO((tmp_path / "modes.csv").read_text())))
    back = np.array([float(r[1]) for r in rows[1:]])
    assert same_bits(back, modal.frequencies_hz)
    assert not any(math.isnan(v) for v in back)


def test_json_inlines_long_lists_of_floats() -> None:
    """A long list of Python floats (a mode shape's .tolist()) goes on one line, exactly."""
    values = [float(v) for v in np.geomspace(1e-300, 1e300, 200)] + [0.1, -0.0]
    text = json_text({"shape": values, "short": [0.5, 1.5]})
    assert "[" + ", ".join(orjson.dumps(v).decode() for v in values) + "]" in text
    assert same_bits(np.array(json.loads(text)["shape"]), np.array(values))
    assert '"short": [\n    0.5,\n    1.5\n  ]' in text
