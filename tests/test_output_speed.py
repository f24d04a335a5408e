"""The fast output paths (issue 11 item 4) give the floats and bytes of the plain ones: a float
formatted once for the CSV and the JSON, the streamed JSON, the FRF in frequency blocks and per
shown curve, the vectorised mode characters, and the JSON of long lists. Speed itself is
measured in benchmarks/bench_scale.py (sections 7 and 9), not asserted here."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from drivetrain_cli.analysis import frequency_grid, frequency_response, solve_modes
from drivetrain_cli.analysis import frf as frf_module
from drivetrain_cli.analysis.damping import ModalDamping
from drivetrain_cli.analysis.describe import JSON_SPRINGS, characterise
from drivetrain_cli.cli import app
from drivetrain_cli.config import load
from drivetrain_cli.errors import ModelError
from drivetrain_cli.model import Inertia, Network, Shaft, assemble
from drivetrain_cli.report.export import (
    JSON_INLINE,
    csv_bytes,
    json_text,
    shared_floats,
    to_jsonable,
    write_json,
)

runner = CliRunner()
ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "configs" / "paper.yaml"
RWD = ROOT / "configs" / "rwd_propshaft.yaml"

floats = st.floats(allow_nan=True, allow_infinity=True, width=64)


def same_bits(a: object, b: object) -> bool:
    a, b = np.ascontiguousarray(a), np.ascontiguousarray(b)
    if a.shape != b.shape or a.dtype != b.dtype:
        return False
    return bool(np.all(a.view(np.uint8) == b.view(np.uint8)))


def chain(n: int, groups: int | None = None) -> Network:
    """n inertias on n - 1 shafts of unequal stiffness; ``groups``: shafts share that many
    groups (round robin), else each is its own."""
    inertias = tuple(Inertia(f"n{k}", 0.01 + 0.001 * k) for k in range(n))
    shafts = tuple(
        Shaft(
            f"s{k}",
            f"n{k}",
            f"n{k + 1}",
            1e4 * (1 + 0.3 * np.cos(k)),
            group=f"g{k % groups}" if groups else "",
        )
        for k in range(n - 1)
    )
    return Network("chain", inertias, shafts)


# --- a float formatted once: shared_floats -------------------------------------------------------


@settings(max_examples=60, deadline=None)
@given(
    st.lists(floats, min_size=1, max_size=3 * JSON_INLINE),
    st.integers(min_value=1, max_value=7),
)
def test_shared_texts_give_the_bytes_of_the_plain_writers(values: list[float], chunk: int) -> None:
    """CSV and JSON inside shared_floats equal those outside it, byte for byte, whatever the
    chunking of the CSV rows, for finite, non-finite, short and long columns."""
    import drivetrain_cli.report.export as export

    x = np.array(values)
    columns = {"x": x, "y": -x[::-1], "i": np.arange(x.size), "s": ["a,b"] * x.size}
    document = {"x": x, "y": list(-x[::-1]), "nested": {"z": x[:3], "again": x}, "k": 3}
    plain_csv, plain_json = csv_bytes(columns), json_text(to_jsonable(document))
    saved = export.CSV_CHUNK
    try:
        export.CSV_CHUNK = chunk
        with shared_floats():
            shared_csv = csv_bytes(columns)
            shared_json = json_text(to_jsonable(document))
            stream = io.StringIO()
            write_json(to_jsonable(document), stream)
    finally:
        export.CSV_CHUNK = saved
    assert shared_csv == plain_csv
    assert shared_json == plain_json == stream.getvalue()


def test_shared_texts_are_used_and_dropped() -> None:
    """Inside the block a long finite column the CSV wrote stays an array in to_jsonable (its
    text is kept); a column with NaN, or any array outside the block, becomes a list."""
    x = np.linspace(0.0, 1.0, 2 * JSON_INLINE + 1)
    y = x.copy()
    y[3] = np.nan
    with shared_floats():
        csv_bytes({"x": x, "y": y})
        assert isinstance(to_jsonable(x.copy()), np.ndarray)  # the same floats, another array
        assert isinstance(to_jsonable(y), list) and to_jsonable(y)[3] is None
        assert isinstance(to_jsonable(x + 1.0), list)  # other floats: nothing kept
        as_row = json.loads(json_text(to_jsonable(x[None, :])))  # the same bits, 2-D
        assert np.array(as_row).shape == (1, x.size)
    assert isinstance(to_jsonable(x), list)
    with shared_floats(enabled=False):
        csv_bytes({"x": x})
        assert isinstance(to_jsonable(x), list)


def test_frf_cli_json_is_the_plain_json_of_its_results(tmp_path: Path) -> None:
    """The `frf --json` stdout (texts shared with frf.csv, streamed) is json_text of the
    results' to_dict(), byte for byte; and its floats are the CSV's, bit for bit."""
    from drivetrain_cli.api import Driveline
    from drivetrain_cli.cli.core import frf_run

    args = ["frf", str(RWD), "--no-plots", "--points", "3000", "--log", "--fmin", "0.5"]
    result = runner.invoke(app, [*args, "--json", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    d = Driveline.from_yaml(RWD)
    plain = frf_run(d, points=3000, log=True, fmin=0.5, plots=False)
    assert isinstance(plain.payload["frequency_hz"], list)  # outside shared_floats: lists
    assert result.stdout == json_text(plain.payload)
    assert (tmp_path / "frf.csv").read_bytes() == plain.outputs.files["frf.csv"]
    rows = list(csv.reader(io.StringIO((tmp_path / "frf.csv").read_text())))
    table = {name: np.array([float(r[k]) for r in rows[1:]]) for k, name in enumerate(rows[0])}
    payload = json.loads(result.stdout)
    exc = payload["excitation"]
    for r, values in payload["transmissibility"].items():
        assert same_bits(np.array(values["abs"]), table[f"TR_{r}{exc}_abs [-]"])
        assert same_bits(np.array(values["deg"]), table[f"TR_{r}{exc}_deg [deg]"])


def test_modes_cli_shapes_read_back_bit_for_bit(tmp_path: Path) -> None:
    """A 60-DOF chain: the JSON shapes (taken from mode_shapes.csv's texts) and the CSV read
    back to the same floats, and the JSON is the plain json_text of to_dict()."""
    path = tmp_path / "chain.yaml"
    lines = ["name: chain60", "network:", "  inertias:"]
    lines += [f"    - {{name: n{k}, inertia: {0.01 + 0.001 * k!r}}}" for k in range(60)]
    lines.append("  couplings:")
    lines += [
        f"    - {{type: shaft, between: [n{k}, n{k + 1}], stiffness: {1e4 * (1 + 0.01 * k)!r}}}"
        for k in range(59)
    ]
    path.write_text("\n".join(lines) + "\n")
    result = runner.invoke(
        app, ["modes", str(path), "--modes", "8", "--json", "--no-plots", "--out", str(tmp_path)]
    )
    assert result.exit_code == 0, result.output
    from drivetrain_cli.api import Driveline

    modal = Driveline.from_yaml(path).modes(8)
    assert result.stdout == json_text(modal.to_dict())
    payload = json.loads(result.stdout)
    rows = list(csv.reader(io.StringIO((tmp_path / "mode_shapes.csv").read_text())))
    for k, mode in enumerate(payload["modes"]):
        column = np.array([float(r[k + 1]) for r in rows[1:]])
        assert same_bits(np.array(mode["shape"]), column)
        assert same_bits(column, modal.scaled_shapes()[:, k])


# --- JSON layout ---------------------------------------------------------------------------


def test_long_lists_of_names_go_on_one_line_short_ones_stay_indented() -> None:
    names = [f"n{k}" for k in range(JSON_INLINE + 1)]
    text = json_text({"dofs": names, "short": ["a", "b"], "mixed": [*names, {"a": 1}]})
    assert json.dumps(names) in text
    assert '"short": [\n    "a",\n    "b"\n  ]' in text
    assert json.loads(text)["mixed"][-1] == {"a": 1}  # a list holding a dict stays indented
    assert '"mixed": [\n' in text


# --- the FRF: blocks of frequencies, and only the shown curves -----------------------------


def test_frf_in_blocks_equals_one_block_bit_for_bit(monkeypatch: pytest.MonkeyPatch) -> None:
    system = assemble(load(RWD).network())
    modal = solve_modes(system)
    grid = frequency_grid(0.5, 400.0, 1001)
    whole = frequency_response(modal, grid, system.dofs[0], ModalDamping(0.03))
    monkeypatch.setattr(frf_module, "FRF_BLOCK", 7)
    blocks = frequency_response(modal, grid, system.dofs[0], ModalDamping(0.03))
    assert same_bits(blocks.receptance, whole.receptance)


def test_an_unbounded_frequency_in_a_later_block_is_named(monkeypatch: pytest.MonkeyPatch) -> None:
    """An undamped natural frequency on the grid is reported as the whole-grid check did:
    the first mode (then the first frequency) at which the modal denominator vanishes."""
    system = assemble(chain(6))
    modal = solve_modes(system)
    f2 = float(modal.frequencies_hz[2])
    grid = np.concatenate([np.linspace(0.5, 0.9 * f2, 30), [f2], np.linspace(1.1 * f2, 500, 30)])
    monkeypatch.setattr(frf_module, "FRF_BLOCK", 4)
    with pytest.raises(
        ModelError, match=rf"unbounded at {f2:g} Hz \(an undamped natural .*mode 2\)"
    ):
        frequency_response(modal, grid, "n0", ModalDamping(0.0))


@pytest.mark.parametrize("config", [PAPER, RWD])
def test_shown_curves_are_the_rows_of_the_whole_arrays(config: Path) -> None:
    """Y and TR of every DOF and node (geared nodes included), computed from their own rows,
    equal the rows of the full (n, f) mobility and transmissibility, bit for bit; also with the
    torque at a node."""
    system = assemble(load(config).network())
    modal = solve_modes(system)
    grid = frequency_grid(0.5, 300.0, 500)
    for excite in (system.dofs[0], system.nodes[-1]):
        names = list(system.nodes)
        result = frequency_response(modal, grid, excite, responses=names)
        Y, TR = result.curves
        mobility, transmissibility = result.mobility, result.transmissibility()
        for name in names:
            assert same_bits(Y[name], result.response(mobility, name)), name
            assert same_bits(TR[name], result.response(transmissibility, name)), name
        polar = result.polar["mobility"][names[1]]
        assert same_bits(polar["abs"], np.abs(Y[names[1]]))
        assert not polar["abs"].flags.writeable


# --- mode characters ------------------------------------------------------------------------------


def _reference_characters(system, fractions, omega):
    """The pre-vectorised ranking: np.add.at over groups, a Python filter per spring."""
    springs = system.springs
    groups = sorted({s.group for s in springs})
    position = {g: i for i, g in enumerate(groups)}
    by_group = np.zeros((len(groups), omega.size))
    np.add.at(by_group, [position[s.group] for s in springs], fractions)
    out = []
    for mode in range(omega.size):
        col = fractions[:, mode]
        order = np.argsort(-col, kind="stable")
        shares = [(springs[i].name, springs[i].group, float(col[i])) for i in order if col[i] > 0]
        totals = by_group[:, mode]
        ranked = [
            (groups[g], float(totals[g])) for g in np.argsort(-totals, kind="stable") if totals[g]
        ]
        out.append((shares, ranked))
    return out


@pytest.mark.parametrize("groups", [None, 3])
def test_characters_equal_the_reference_ranking(groups: int | None) -> None:
    system = assemble(chain(40, groups))
    modal = solve_modes(system)
    fractions = modal.energy_fractions
    got = characterise(system, fractions, modal.omega)
    reference = _reference_characters(system, fractions, modal.omega)
    for c, (shares, ranked) in zip(got[modal.n_rigid :], reference[modal.n_rigid :], strict=True):
        assert [(s.name, s.group, s.fraction) for s in c.springs] == shares
        assert list(c.groups) == ranked


def test_the_json_of_many_groups_names_the_largest_and_sums_the_rest() -> None:
    """A 61-inertia chain, each shaft its own group: each mode's JSON lists 20 groups, largest
    first, and the omitted ones' count and total, which add up to the whole strain energy."""
    n = 61
    modal = solve_modes(assemble(chain(n)))
    for k in range(modal.n_rigid, modal.n_rigid + 3):
        doc = modal.characters[k].to_dict()
        shares = [g["fraction"] for g in doc["groups"]]
        assert len(shares) == JSON_SPRINGS and shares == sorted(shares, reverse=True)
        assert doc["groups_omitted"] == n - 1 - JSON_SPRINGS
        assert sum(shares) + doc["groups_omitted_fraction"] == pytest.approx(1.0, rel=1e-12)
        assert doc["dominant_group"] == doc["groups"][0]["group"]


def test_few_groups_are_all_listed() -> None:
    modal = solve_modes(assemble(load(RWD).network()))
    for c in modal.characters[modal.n_rigid :]:
        doc = c.to_dict()
        assert doc["groups_omitted"] == 0 and doc["groups_omitted_fraction"] == 0.0
        assert [(g["group"], g["fraction"]) for g in doc["groups"]] == list(c.groups)
