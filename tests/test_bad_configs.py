"""The bad-input corpus: every malformed config exits 2 with file:line: field and writes nothing.

The committed cases live in tests/bad_configs/ with their messages in expected.txt; the ones too
big or too odd to commit (20,000 levels of nesting, a 100 MB file, raw bytes, a folder) are made
here in tmp_path.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from drivetrain_cli.cli import app

HERE = Path(__file__).parent / "bad_configs"
EXPECTED: dict[str, dict[str, str]] = yaml.safe_load((HERE / "expected.txt").read_text())
runner = CliRunner()


def run_bad(path: Path, out: Path, command: str = "modes") -> str:
    """Run ``command`` on ``path``; assert a clean exit 2 and nothing written; return the text."""
    args = [command, str(path)]
    if command in ("modes", "frf"):
        args += ["--out", str(out)]
    result = runner.invoke(app, args)
    text = result.output  # stdout and stderr, interleaved
    assert result.exit_code == 2, text
    assert "Traceback" not in text
    assert result.exception is None or isinstance(result.exception, SystemExit), text
    assert not out.exists(), "a bad config must not write anything"
    assert text.startswith("error: ")
    return text


def test_corpus_is_complete() -> None:
    files = {p.stem for p in HERE.glob("*.yaml")}
    assert len(files) >= 40
    assert files == set(EXPECTED), files ^ set(EXPECTED)


@pytest.mark.parametrize("case", sorted(EXPECTED))
def test_committed_case(case: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(HERE)
    text = run_bad(Path(f"{case}.yaml"), tmp_path / "out")
    expected = EXPECTED[case]
    assert expected["where"] in text
    assert expected["says"] in text


@pytest.mark.parametrize("case", ["duplicate_dof", "unknown_dof_in_coupling", "tabs", "nan"])
@pytest.mark.parametrize("command", ["validate", "check", "frf"])
def test_other_commands_refuse_too(
    case: str, command: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(HERE)
    text = run_bad(Path(f"{case}.yaml"), tmp_path / "out", command)
    assert EXPECTED[case]["where"] in text


def write(path: Path, content: bytes | str) -> Path:
    path.write_bytes(content.encode() if isinstance(content, str) else content)
    return path


GENERATED = {
    "deep_flow": ("a: " + "[" * 20_000 + "]" * 20_000 + "\n", ":1: nesting is deeper than"),
    "deep_block": (
        "".join(" " * i + f"k{i}:\n" for i in range(2_000)),
        ":65: nesting is deeper than",
    ),
    "laughs_big": (
        "a: &a ["
        + ", ".join(["lol"] * 50)
        + "]\n"
        + "".join(
            f"l{i}: &l{i} [" + ", ".join([f"*{'a' if i == 0 else f'l{i - 1}'}"] * 50) + "]\n"
            for i in range(12)
        ),
        "expands to more than",
    ),
    "nul_bytes": (b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR", "binary file"),
    "utf16": ("name: x\n".encode("utf-16"), "binary file"),
    "latin1": ("name: caf\xe9\n".encode("latin-1"), ":1: not UTF-8 text (byte 0xe9)"),
    "lone_surrogate_escape": ('name: "\\ud800"\n', ":1: YAML syntax error: found invalid Unicode"),
}


@pytest.mark.parametrize("case", sorted(GENERATED))
def test_generated_case(case: str, tmp_path: Path) -> None:
    content, says = GENERATED[case]
    path = write(tmp_path / f"{case}.yaml", content)
    text = run_bad(path, tmp_path / "out")
    assert f"{case}.yaml" in text
    assert says in text


def test_hundred_megabytes(tmp_path: Path) -> None:
    path = tmp_path / "big.yaml"
    with path.open("wb") as handle:  # sparse: costs no disk
        handle.seek(100 * 1024 * 1024 - 1)
        handle.write(b"\n")
    assert "big.yaml: file is 104857600 bytes" in run_bad(path, tmp_path / "out")


def test_directory(tmp_path: Path) -> None:
    folder = tmp_path / "configs.yaml"
    folder.mkdir()
    assert "configs.yaml: is a directory" in run_bad(folder, tmp_path / "out")


def test_missing_file(tmp_path: Path) -> None:
    assert "nope.yaml: no such file" in run_bad(tmp_path / "nope.yaml", tmp_path / "out")


NET = """network:
  inertias:
    - {name: a, inertia: 1.0}
    - {name: b, inertia: 2.0}
  couplings:
    - {type: shaft, between: [a, b], stiffness: 1000}
"""
NEW_USER = {
    "numbered_list_top": "- 1\n- 2\n",
    "inertia_percent": NET.replace("inertia: 2.0", "inertia: 20 %"),
    "unit_only": NET.replace("inertia: 2.0", "inertia: kg*m^2"),
    "unit_exponent_huge": NET.replace("inertia: 2.0", "inertia: 2 kg*m^99999"),
    "number_with_comma": NET.replace("inertia: 2.0", "inertia: '2,5 kg*m^2'"),
    "between_three": NET.replace("between: [a, b]", "between: [a, b, a]"),
    "between_string": NET.replace("between: [a, b]", "between: a-b"),
    "inertias_mapping": NET.replace(
        "    - {name: a, inertia: 1.0}\n    - {name: b, inertia: 2.0}\n",
        "    a: 1.0\n    b: 2.0\n",
    ),
    "couplings_null": NET.replace(
        "  couplings:\n    - {type: shaft, between: [a, b], stiffness: 1000}\n",
        "  couplings:\n",
    ),
    "int_key": NET + "7: seven\n",
    "bool_key": NET + "yes: no\n",
    "name_number": "name: 42\n" + NET,
    "name_dots": "name: ..\n" + NET,
    "checks_mapping": NET + "checks: {type: mode-frequency}\n",
    "check_mode_negative": NET + "checks:\n  - {type: mode-frequency, mode: -1, below: 3 Hz}\n",
    "check_percent_text": NET
    + "checks:\n  - {type: order-clearance, order: 2, rpm: [1, 2], margin_percent: lots}\n",
    "dmf_for_network_without_clutch": NET + "dmf: {stiffness: 1}\n",
    "document_stream": NET + "---\n" + NET,
    "anchor_undefined": NET.replace("inertia: 2.0", "inertia: *x"),
    "control_chars": NET.replace("name: b", "name: b\x07"),
}


@pytest.mark.parametrize("case", sorted(NEW_USER))
def test_new_user_mistakes(case: str, tmp_path: Path) -> None:
    path = write(tmp_path / f"{case}.yaml", NEW_USER[case])
    text = run_bad(path, tmp_path / "out")
    assert re.search(rf"{case}\.yaml:\d+: ", text), text
