"""Inputs that crashed or hung: each is now a clean refusal, exit 2, outputs left as they were.

- a stiffness that overflows (1e308) or leaves the lowest mode in round-off (1e30): an error
  at the coupling's stiffness (file:line: field), before anything is written;
- a config that is not a regular file (/dev/zero, /dev/urandom, a FIFO with no writer);
- malformed results files for ``load``: a :class:`ResultsError`, never a raw exception, and
  an .npz whose arrays declare more than the cap is refused from their headers;
- batch's own names: a hidden ``--junit`` file, a config named ``summary.json``.
"""

from __future__ import annotations

import copy
import io
import json
import os
import stat
import struct
import zipfile
import zlib
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner

from drivetrain_cli import load as load_config
from drivetrain_cli.analysis.results import ResultsError, load
from drivetrain_cli.cli import app

HERE = Path(__file__).parent / "hostile"
RIG = Path(__file__).parents[1] / "configs" / "test_rig.yaml"
runner = CliRunner()


def refused(args: list[object], says: str) -> str:
    """Run; assert exit 2, one clean message holding ``says``, no traceback."""
    result = runner.invoke(app, [str(a) for a in args])
    text = result.output
    assert result.exit_code == 2, text
    assert "Traceback" not in text
    assert result.exception is None or isinstance(result.exception, SystemExit), text
    assert text.startswith("error: ") and says in text, text
    return text


def snapshot(folder: Path) -> dict[str, tuple[bytes, int]]:
    return {p.name: (p.read_bytes(), p.stat().st_mtime_ns) for p in sorted(folder.iterdir())}


# --- stiffness overflow and ill-conditioning ---------------------------------------------


@pytest.mark.parametrize(
    ("case", "says"),
    [
        ("stiffness_overflow", "its stiffness 1e+308 overflows double precision"),
        ("stiffness_ill_conditioned", "is within round-off of zero and cannot be resolved"),
    ],
)
@pytest.mark.parametrize("command", ["modes", "frf", "campbell"])
def test_too_stiff_is_refused_at_its_field(
    case: str, says: str, command: str, tmp_path: Path
) -> None:
    """Written over the results of a good config: those files stay as they were."""
    out = tmp_path / "out"
    good = runner.invoke(app, [command, str(RIG), "--out", str(out), "--no-plots"])
    assert good.exit_code == 0, good.output
    before = snapshot(out)
    args: list[object] = [command, HERE / f"{case}.yaml", "--out", out, "--no-plots"]
    text = refused(args, says)
    assert "coupling 'output shaft'" in text
    assert f"{case}.yaml:28: network.couplings.2.stiffness:" in text
    assert snapshot(out) == before


def test_api_names_the_field_too() -> None:
    from drivetrain_cli.errors import ConfigError

    for case in ("stiffness_overflow", "stiffness_ill_conditioned"):
        with pytest.raises(ConfigError) as caught:
            load_config(HERE / f"{case}.yaml").modes()
        assert caught.value.line == 28 and caught.value.field == "network.couplings.2.stiffness"


def test_a_stiff_but_resolvable_model_still_solves() -> None:
    """1e12 N·m/rad on the same rig: frequencies span 1e4, within double precision."""
    text = RIG.read_text().replace("stiffness: 40 kN*m/rad", "stiffness: 1e12")
    from drivetrain_cli.api import Driveline

    stiff = Driveline.from_dict(__import__("yaml").safe_load(text)).modes()
    base = load_config(RIG).modes()
    assert stiff.frequencies_hz[1] == pytest.approx(102.29, abs=0.01)
    assert base.frequencies_hz[1] < stiff.frequencies_hz[1]


# --- configs that are not regular files --------------------------------------------------


@pytest.mark.parametrize("device", ["/dev/zero", "/dev/urandom"])
@pytest.mark.parametrize("command", ["validate", "modes"])
def test_a_device_is_refused(device: str, command: str, tmp_path: Path) -> None:
    if not os.path.exists(device):
        pytest.skip(f"{device} does not exist here")
    args: list[object] = [command, device]
    if command == "modes":
        args += ["--out", tmp_path / "out"]
    refused(args, "is a character device, not a regular file")
    assert not (tmp_path / "out").exists()


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs on this system")
def test_a_fifo_without_writer_is_refused_at_once(tmp_path: Path) -> None:
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    refused(["validate", fifo], "is a FIFO (named pipe), not a regular file")
    assert stat.S_ISFIFO(fifo.stat().st_mode)


def test_a_link_to_a_regular_file_is_read(tmp_path: Path) -> None:
    link = tmp_path / "rig.yaml"
    link.symlink_to(RIG.resolve())
    assert runner.invoke(app, ["validate", str(link)]).exit_code == 0


# --- malformed results files -------------------------------------------------------------


@pytest.fixture(scope="module")
def saved(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    """A modes result of the rig saved as .json and .npz, and its JSON document."""
    folder = tmp_path_factory.mktemp("results")
    modes = load_config(RIG).modes()
    paths = {"json": modes.save(folder / "modes.json"), "npz": modes.save(folder / "modes.npz")}
    return {"doc": json.loads(paths["json"].read_text()), **paths}


def _first_array(value: Any) -> dict:
    if isinstance(value, dict):
        if value.get("__array__") not in (None, "complex"):
            return value
        children = list(value.values())
    else:
        children = list(value) if isinstance(value, list) else []
    for child in children:
        found = _first_array(child)
        if found:
            return found
    return {}


MUTATIONS: dict[str, Callable[[dict], object]] = {
    "unknown field": lambda d: d["state"]["fields"].update(bogus=1),
    "fields not a mapping": lambda d: d["state"].update(fields=[1, 2]),
    "dtype object": lambda d: _first_array(d).update(__array__="object"),
    "dtype huge void": lambda d: _first_array(d).update(__array__="V4000000000"),
    "dtype void": lambda d: _first_array(d).update(__array__="V16"),
    "dtype nonsense": lambda d: _first_array(d).update(__array__="no such type"),
    "shape mismatch": lambda d: _first_array(d).update(shape=[7, 3]),
    "shape negative": lambda d: _first_array(d).update(shape=[-1]),
    "shape text": lambda d: _first_array(d).update(shape="ab"),
    "data text": lambda d: _first_array(d).update(data=["x", "y"]),
    "data ragged": lambda d: _first_array(d).update(data=[[1.0], [1.0, 2.0]]),
    "class unknown": lambda d: d["state"].update(__class__="os.system"),
    "class of another kind": lambda d: d.update(kind="frf"),
    "kind a list": lambda d: d.update(kind=[1]),
    "state a number": lambda d: d.update(state=3),
    "state missing": lambda d: d.pop("state"),
    "float text": lambda d: d["state"]["fields"].update(x={"__float__": "abc"}),
}


@pytest.mark.parametrize("case", sorted(MUTATIONS))
def test_malformed_json_results_raise_results_error(case: str, saved: dict, tmp_path: Path) -> None:
    doc = copy.deepcopy(saved["doc"])
    MUTATIONS[case](doc)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(ResultsError, match=str(path)):
        load(path)


@pytest.mark.parametrize(
    ("case", "text"),
    [
        ("top-level list", "[1, 2, 3]"),
        ("top-level number", "3"),
        ("200k-deep array", "[" * 200_000 + "]" * 200_000),
        ("not JSON", "{"),
        ("not UTF-8", "\udcff"),
    ],
)
def test_malformed_json_documents(case: str, text: str, tmp_path: Path) -> None:
    path = tmp_path / "bad.json"
    path.write_bytes(text.encode("utf-8", "surrogateescape"))
    with pytest.raises(ResultsError, match=str(path)):
        load(path)


def test_results_from_a_fifo_or_a_folder(tmp_path: Path) -> None:
    fifo = tmp_path / "pipe.json"
    os.mkfifo(fifo)
    with pytest.raises(ResultsError, match="not a regular file"):
        load(fifo)
    (tmp_path / "dir.npz").mkdir()
    with pytest.raises(ResultsError):
        load(tmp_path / "dir.npz")


def _npz(members: dict[str, bytes]) -> bytes:
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as archive:
        for name, data in members.items():
            archive.writestr(name, data)
    return buffer.getvalue()


def _npy_header(shape: tuple[int, ...], descr: str = "<f8") -> bytes:
    header = io.BytesIO()
    np.lib.format.write_array_header_1_0(
        header, {"descr": descr, "fortran_order": False, "shape": shape}
    )
    return header.getvalue()


def _state(saved: dict) -> bytes:
    with np.load(saved["npz"]) as data:
        state = data["__state__"]
    out = io.BytesIO()
    np.save(out, state)
    return out.getvalue()


def test_npz_round_trip_still_loads(saved: dict) -> None:
    assert load(saved["npz"]).omega.size == 4


def test_npz_declaring_4_gb_is_refused_from_its_header(saved: dict, tmp_path: Path) -> None:
    """The member holds 16 bytes but declares 500 million doubles: refused unread."""
    path = tmp_path / "huge.npz"
    declared = (500_000_000,)
    path.write_bytes(_npz({"__state__.npy": _state(saved), "a0.npy": _npy_header(declared)}))
    with pytest.raises(ResultsError, match=r"declares shape \(500000000,\) of float64"):
        load(path)


@pytest.mark.parametrize(
    ("case", "member", "says"),
    [
        ("object dtype", _npy_header((2,), "|O"), "dtype object"),
        ("void dtype", _npy_header((2,), "|V8"), "dtype |V8"),
        ("short data", _npy_header((4,)) + bytes(8), "holds 8"),
        ("not npy", b"PK garbage", "not a drivetrain results file"),
    ],
)
def test_npz_members_are_checked(
    case: str, member: bytes, says: str, saved: dict, tmp_path: Path
) -> None:
    path = tmp_path / "bad.npz"
    path.write_bytes(_npz({"__state__.npy": _state(saved), "a0.npy": member}))
    with pytest.raises(ResultsError, match=says.replace("|", "\\|")):
        load(path)


def test_npz_not_a_zip(tmp_path: Path) -> None:
    path = tmp_path / "bad.npz"
    path.write_bytes(b"not a zip")
    with pytest.raises(ResultsError, match="cannot read"):
        load(path)


def _deflated(header: bytes, zeros: int) -> tuple[bytes, int]:
    """(raw deflate stream, CRC-32) of ``header`` then ``zeros`` zero bytes, built from three
    16 MiB chunks: after a full flush, the stream of a further zero chunk repeats exactly."""
    chunk = 1 << 24
    assert zeros % chunk == 0
    squeeze = zlib.compressobj(9, zlib.DEFLATED, -15)
    parts = [squeeze.compress(header) + squeeze.flush(zlib.Z_FULL_FLUSH)]
    if zeros:
        first = squeeze.compress(bytes(chunk)) + squeeze.flush(zlib.Z_FULL_FLUSH)
        repeat = squeeze.compress(bytes(chunk)) + squeeze.flush(zlib.Z_FULL_FLUSH)
        parts += [first, repeat * (zeros // chunk - 1)]
    crc, block = zlib.crc32(header), bytes(chunk)
    for _ in range(zeros // chunk):
        crc = zlib.crc32(block, crc)
    return b"".join(parts) + squeeze.flush(), crc


def _zip(members: list[tuple[str, bytes, int]]) -> bytes:
    """A zip file (PKWARE APPNOTE 6.3, sections 4.3.7, 4.3.12, 4.3.16) of deflated members,
    each (name, header, zero bytes after it), written by hand: sizes under 4 GiB, no zip64."""
    entries, central = b"", b""
    for name, header, zeros in members:
        stream, crc = _deflated(header, zeros)
        size, raw = len(header) + zeros, name.encode()
        fields = (20, 0, 8, 0, 0x21, crc, len(stream), size, len(raw), 0)
        local = struct.pack("<4sHHHHHIIIHH", b"PK\x03\x04", *fields)
        central += struct.pack(
            "<4sH" + "HHHHHIIIHH" + "HHHII", b"PK\x01\x02", 20, *fields, 0, 0, 0, 0, len(entries)
        )
        central += raw
        entries += local + raw + stream
    count = len(members)
    end = struct.pack(
        "<4sHHHHIIH", b"PK\x05\x06", 0, 0, count, count, len(central), len(entries), 0
    )
    return entries + central + end


@pytest.mark.slow
def test_npz_of_4_gb_of_zeros_is_refused_unread(saved: dict, tmp_path: Path) -> None:
    """A consistent 4 MB .npz whose array a0 inflates to 4.0 GB: refused from its header,
    unread (the old code inflated it, 3.8 GB, when its state asked for a0)."""
    doubles = 238 * (1 << 24) // 8  # 3.99e9 bytes, a whole number of 16 MiB chunks
    path = tmp_path / "zeros.npz"
    members = [
        ("__state__.npy", _state(saved), 0),
        ("a0.npy", _npy_header((doubles,)), doubles * 8),
    ]
    path.write_bytes(_zip(members))
    assert path.stat().st_size < 8_000_000
    with zipfile.ZipFile(path) as archive:
        assert archive.getinfo("a0.npy").file_size > 2**31
        assert archive.read("__state__.npy") == _state(saved)
    with pytest.raises(ResultsError, match="declares shape"):
        load(path)


# --- batch's own names -------------------------------------------------------------------


def test_hidden_junit_name_is_refused_before_anything_is_written(tmp_path: Path) -> None:
    out = tmp_path / "b"
    refused(["batch", RIG, "--out", out, "--junit", tmp_path / ".junit.xml"], "hidden file")
    assert not out.exists()


def test_a_config_named_like_batch_outputs_gets_another_folder(tmp_path: Path) -> None:
    configs = tmp_path / "configs"
    configs.mkdir()
    text = RIG.read_text()
    (configs / "a.yaml").write_text(text.replace("name: test_rig", "name: summary.json"))
    (configs / "b.yaml").write_text(text.replace("name: test_rig", "name: junit.xml"))
    out = tmp_path / "out"
    result = runner.invoke(
        app, ["batch", str(configs), "--out", str(out), "--junit", str(out / "junit.xml")]
    )
    assert result.exit_code == 0, result.output
    assert (out / "summary.json").is_file() and (out / "junit.xml").is_file()
    assert (out / "summary.json-2").is_dir() and (out / "junit.xml-2").is_dir()


@pytest.mark.parametrize("command", ["modes", "batch"])
def test_empty_out_is_refused(
    command: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """``--out ""`` read as '.' would replace ./modes.csv: refused, the file kept."""
    monkeypatch.chdir(tmp_path)
    Path("modes.csv").write_text("mine\n")
    result = runner.invoke(app, [command, str(RIG.resolve()), "--out", "", "--no-plots"])
    assert result.exit_code == 2, result.output
    assert "an empty name is not a folder" in result.output
    assert Path("modes.csv").read_text() == "mine\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["modes.csv"]
