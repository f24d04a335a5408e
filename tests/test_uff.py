"""UFF dataset 58 / 58b export: round trips through pyuff, a reader that follows the format's
byte counts (checked on a hand-made reference file), node and direction fields, and the CLI."""

from __future__ import annotations

import sys
import warnings
from functools import cache
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from drivetrain_cli.analysis import ModalDamping, frequency_response, solve_modes
from drivetrain_cli.cli import app
from drivetrain_cli.config import load
from drivetrain_cli.model import assemble
from drivetrain_cli.report.uff import MissingExtraError, node_number, uff_bytes

pyuff = pytest.importorskip("pyuff")

ROOT = Path(__file__).resolve().parents[1]
RWD = ROOT / "configs" / "rwd_propshaft.yaml"
PAPER = ROOT / "configs" / "paper.yaml"
runner = CliRunner()
RESPONSES = ["e", "h", "os", "v"]  # os is a node folded into cs by the rigid 3rd-gear mesh


@cache
def rwd_frf():
    system = assemble(load(RWD).network())
    f = np.linspace(0.5, 200.0, 333)  # a step of 0.5993... Hz: not 6 significant digits
    return frequency_response(solve_modes(system), f, "e", ModalDamping((0.05,)))


def read(path: Path) -> list[dict]:
    sets = pyuff.UFF(str(path)).read_sets()
    return sets if isinstance(sets, list) else [sets]


def spec_read(content: bytes) -> list[dict]:
    """Datasets 58b as the format defines them: the ID line's byte count says how much binary
    data follows the 11 ASCII lines, and the closing '    -1' must come right after it."""
    out, at = [], 0
    while at < len(content):
        end = content.index(b"\n", at)
        assert content[at:end].rstrip() == b"    -1"
        at = end + 1
        end = content.index(b"\n", at)
        idline = content[at:end].decode()
        assert idline[:7] == "    58b"
        order, fp, lines, count = (
            int(idline[a:b]) for a, b in ((7, 13), (13, 19), (19, 31), (31, 43))
        )
        assert (fp, lines) == (2, 11)
        at = end + 1
        header = []
        for _ in range(lines):
            end = content.index(b"\n", at)
            header.append(content[at:end].decode())
            at = end + 1
        data = np.frombuffer(content[at : at + count], dtype="<f8" if order == 1 else ">f8")
        at += count
        assert content[at : at + 7] == b"    -1\n", "the byte count does not end at '    -1'"
        at += 7
        r6, r7 = header[5], header[6]
        out.append(
            {
                "func_type": int(r6[0:5]),
                "rsp_name": r6[31:41].strip(),
                "rsp_node": int(r6[41:51]),
                "rsp_dir": int(r6[51:55]),
                "ref_name": r6[56:66].strip(),
                "ref_node": int(r6[66:76]),
                "ref_dir": int(r6[76:80]),
                "ord_data_type": int(r7[0:10]),
                "points": int(r7[10:20]),
                "even": int(r7[20:30]),
                "data": data,
                "records": header,
            }
        )
    return out


def hand_made_58b() -> tuple[bytes, np.ndarray, np.ndarray]:
    """A two-point complex, uneven-abscissa 58b dataset written from the format description."""
    x = np.array([1.25, 2.5])
    y = np.array([1.0 - 2.0j, -3.5 + 0.25j])
    values = np.column_stack([x, y.real, y.imag]).ravel()
    records = [
        "NONE", "NONE", "NONE", "NONE", "NONE",
        f"{4:5d}{0:10d}{0:5d}{0:10d} {'a':<10s}{3:10d}{6:4d} {'b':<10s}{7:10d}{-6:4d}",
        f"{6:10d}{2:10d}{0:10d}{0.0:13.5E}{0.0:13.5E}{0.0:13.5E}",
        f"{18:10d}{0:5d}{0:5d}{0:5d} {'Frequency':<20s} {'Hz':<20s}",
        f"{11:10d}{0:5d}{0:5d}{0:5d} {'Angular velocity':<20s} {'rad/s':<20s}",
        f"{13:10d}{1:5d}{1:5d}{0:5d} {'Torque':<20s} {'N*m':<20s}",
        f"{0:10d}{0:5d}{0:5d}{0:5d} {'NONE':<20s} {'NONE':<20s}",
    ]  # fmt: skip
    idline = f"{58:6d}b{1:6d}{2:6d}{11:12d}{values.size * 8:12d}{0:6d}{0:6d}{0:12d}{0:12d}"
    text = "".join(f"{r:<80s}\n" for r in ["    -1", idline, *records])
    return text.encode() + values.astype("<f8").tobytes() + b"    -1\n", x, y


def test_spec_reader_and_pyuff_agree_on_a_hand_made_reference(tmp_path: Path) -> None:
    content, x, y = hand_made_58b()
    (parsed,) = spec_read(content)
    np.testing.assert_array_equal(parsed["data"].reshape(-1, 3)[:, 0], x)
    assert (parsed["rsp_node"], parsed["rsp_dir"], parsed["ref_node"], parsed["ref_dir"]) == (
        3, 6, 7, -6,
    )  # fmt: skip
    path = tmp_path / "reference.uff"
    path.write_bytes(content)
    (back,) = read(path)
    np.testing.assert_array_equal(back["x"], x)
    np.testing.assert_array_equal(back["data"], y)
    assert (back["rsp_node"], back["rsp_dir"], back["ref_node"], back["ref_dir"]) == (3, 6, 7, -6)


def test_pyuff_alone_understates_the_58b_byte_count(tmp_path: Path) -> None:
    """Why uff_bytes patches field 6: pyuff 2.5.8 writes points x 8 for 24 bytes a point."""
    path = tmp_path / "raw.uff"
    dataset = pyuff.prepare_58(
        binary=1, func_type=4, rsp_node=1, rsp_dir=6, ref_node=1, ref_dir=6,
        x=np.array([1.0, 2.0, 3.0]), data=np.array([1j, 2.0, 3.0 + 1j]), abscissa_spacing=0,
        orddenom_spec_data_type=13, z_axis_spec_data_type=0,
    )  # fmt: skip
    with warnings.catch_warnings():  # pyuff leaves a handle to the garbage collector
        warnings.simplefilter("ignore", ResourceWarning)
        pyuff.UFF(str(path)).write_sets(dataset, mode="add")
    content = path.read_bytes()
    assert int(content.split(b"\n")[1][31:43]) == 3 * 8  # the data hold 3 x 24 bytes
    with pytest.raises((AssertionError, ValueError)):
        spec_read(content)


@pytest.mark.parametrize("binary", [False, True], ids=["58", "58b"])
def test_round_trip_through_pyuff(tmp_path: Path, binary: bool) -> None:
    frf = rwd_frf()
    path = tmp_path / "frf.uff"
    frf.to_uff(str(path), binary=binary, responses=RESPONSES)
    sets = read(path)
    assert len(sets) == len(RESPONSES)
    f = frf.frequencies_hz
    for name, dset in zip(RESPONSES, sets, strict=True):
        expected = frf.response(frf.mobility, name)
        if binary:  # IEEE doubles: bit for bit
            np.testing.assert_array_equal(dset["x"], f)
            np.testing.assert_array_equal(dset["data"], expected)
        else:  # E13.5 frequencies (6 digits), E20.12 values (12 digits): half a last unit
            assert np.all(np.abs(dset["x"] - f) <= 5e-6 * f)
            for part in (np.real, np.imag):
                assert np.all(
                    np.abs(part(dset["data"]) - part(expected)) <= 5e-12 * np.abs(part(expected))
                )
        assert dset["func_type"] == 4
        assert (dset["rsp_node"], dset["rsp_dir"]) == (node_number(frf, name), 6)
        assert (dset["ref_node"], dset["ref_dir"]) == (1, 6)  # e is DOF 0
        assert (dset["rsp_ent_name"], dset["ref_ent_name"]) == (name, "e")
        assert dset["ord_data_type"] == 6 and dset["abscissa_spacing"] == 0
        assert (dset["abscissa_spec_data_type"], dset["ordinate_spec_data_type"]) == (18, 11)
        assert dset["orddenom_spec_data_type"] == 13
        assert (dset["orddenom_len_unit_exp"], dset["orddenom_force_unit_exp"]) == (1, 1)
        assert dset["ordinate_axis_units_lab"] == "rad/s"
        assert dset["orddenom_axis_units_lab"] == "N*m"
        assert dset["id1"].startswith(f"Y_{name}e mobility")


def test_58b_follows_the_format_byte_counts() -> None:
    frf = rwd_frf()
    content = uff_bytes(frf, RESPONSES, "receptance", binary=True)
    parsed = spec_read(content)
    assert len(parsed) == len(RESPONSES)
    for name, dset in zip(RESPONSES, parsed, strict=True):
        table = dset["data"].reshape(-1, 3)
        np.testing.assert_array_equal(table[:, 0], frf.frequencies_hz)
        expected = frf.response(frf.receptance, name)
        np.testing.assert_array_equal(table[:, 1] + 1j * table[:, 2], expected)
        assert dset["points"] == frf.frequencies_hz.size and dset["even"] == 0
        assert (dset["func_type"], dset["rsp_dir"], dset["ref_dir"]) == (4, 6, 6)
        assert dset["rsp_node"] == node_number(frf, name)
        assert dset["records"][8][:10].strip() == "8"  # receptance: displacement (an angle)


def test_node_numbers_are_dof_index_plus_one_then_folded_nodes() -> None:
    frf = rwd_frf()
    system = frf.system
    assert node_number(frf, "e") == 1
    assert node_number(frf, system.dofs[-1]) == system.size
    # the countershaft cs is carried by the main shaft os's DOF (rigid meshes in 3rd): folded
    assert "cs" not in system.dofs
    assert node_number(frf, "cs") == system.size + 1 + system.nodes.index("cs")


def test_missing_pyuff_names_the_extra(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.setitem(sys.modules, "pyuff", None)  # import pyuff raises ImportError
    with pytest.raises(MissingExtraError, match=r"drivetrain-cli\[uff\]"):
        rwd_frf().to_uff(str(tmp_path / "x.uff"))
    out = tmp_path / "out"
    result = runner.invoke(
        app, ["frf", str(RWD), "--export", "uff58", "--no-plots", "--out", str(out)]
    )
    assert result.exit_code == 2
    assert "pip install 'drivetrain-cli[uff]'" in result.stderr
    assert not out.exists()


def test_frf_command_exports_uff58_uff58b_and_mat(tmp_path: Path) -> None:
    from scipy.io import loadmat

    out = tmp_path / "out"
    args = ["frf", str(RWD), "--no-plots", "--out", str(out), "--fmin", "1", "--fmax", "100"]
    args += ["--points", "50", "--export", "uff58", "--export", "uff58b", "--export", "mat"]
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    responses = ["e", "f", "h", "os", "d"]  # the config's frf.responses
    system = assemble(load(RWD).network())
    frf = frequency_response(
        solve_modes(system), np.linspace(1, 100, 50), "e", ModalDamping((0.05,))
    )
    ascii_sets, binary_sets = read(out / "frf.uff"), read(out / "frf_58b.uff")
    assert [d["rsp_ent_name"] for d in binary_sets] == responses
    for name, a, b in zip(responses, ascii_sets, binary_sets, strict=True):
        expected = frf.response(frf.mobility, name)
        np.testing.assert_allclose(b["data"], expected, rtol=1e-12)
        np.testing.assert_allclose(a["data"], expected, rtol=1e-11)
    assert len(spec_read((out / "frf_58b.uff").read_bytes())) == len(responses)
    mat = loadmat(out / "frf.mat")
    assert [c[0] for c in mat["dofs"][:, 0]] == responses
    assert str(mat["excitation"][0]) == "e"
    np.testing.assert_allclose(
        mat["mobility"], [frf.response(frf.mobility, r) for r in responses], rtol=1e-12
    )


def test_unknown_export_is_refused(tmp_path: Path) -> None:
    out = tmp_path / "out"
    result = runner.invoke(app, ["frf", str(PAPER), "--export", "unv", "--out", str(out)])
    assert result.exit_code == 2
    assert "--export 'unv' is not known; allowed: uff58, uff58b, mat" in result.stderr
    assert not out.exists()
