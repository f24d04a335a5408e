"""Invariants of every judgment: another declaration order, other names and other units change no
number and no verdict of any command; scaling every inertia and stiffness by one factor keeps the
natural frequencies. Run on every bundled network config and the tests' own non-paper ones, through
the CLI's ``--json`` (the documents users' scripts read)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from invariance import (
    differences,
    in_other_units,
    mapped_back,
    normalised,
    permuted,
    renamed,
    scaled,
)
from typer.testing import CliRunner

from drivetrain_cli.cli import app

ROOT = Path(__file__).resolve().parents[1]
runner = CliRunner()


def _network_configs() -> list[Path]:
    paths = sorted((ROOT / "configs").glob("*.yaml")) + sorted(
        (ROOT / "tests" / "configs").glob("*.yaml")
    )
    return [p for p in paths if "network" in (yaml.safe_load(p.read_text()) or {})]


CONFIGS = _network_configs()
TEMPLATES = [
    p
    for p in sorted((ROOT / "configs").glob("*.yaml"))
    if "transmission" in (yaml.safe_load(p.read_text()) or {})
]


def _commands(data: dict[str, Any]) -> list[list[str]]:
    """The commands whose verdicts a config supports, with a short FRF grid."""
    out = [["modes"], ["frf", "--points", "60"]]
    if "engine" in data:
        out += [["orders", "--points", "60"], ["campbell"]]
    if data.get("checks"):
        out.append(["check"])
    if data.get("network", {}).get("gears") or "transmission" in data:
        out.append(["gears"])
    return out


def _run(data: dict[str, Any], command: list[str], tmp: Path) -> str | None:
    tmp.mkdir(parents=True, exist_ok=True)
    path = tmp / f"{data.get('name', 'config')}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False, allow_unicode=True))
    args = [command[0], str(path), "--json", *command[1:]]
    if command[0] != "check":
        args += ["--no-plots", "--out", str(tmp / "out")]
    result = runner.invoke(app, args, catch_exceptions=False)
    assert result.exit_code in (0, 1, 2), f"{' '.join(args)}: {result.stderr}"
    # a command the config cannot run (exit 2, e.g. orders without a gearbox DOF) must be
    # refused alike after the transformation: its document is then None
    return result.stdout if result.exit_code != 2 else None


def _assert_same(base: str | None, other: str | None, what: str, rel: float = 1e-8) -> None:
    if base is None or other is None:
        assert base is None and other is None, f"{what}: refused in only one of the two"
        return
    a, b = normalised(json.loads(base)), normalised(json.loads(other))
    found = differences(a, b, rel=rel, atol=1e-9)
    assert not found, f"{what}: {len(found)} differences, first: " + "; ".join(found[:6])


def _mapped(text: str | None, back: dict[str, str]) -> str | None:
    return None if text is None else mapped_back(text, back)


@pytest.fixture(scope="module")
def baselines(tmp_path_factory: pytest.TempPathFactory) -> dict[tuple[str, str], str]:
    """Each config's commands run as written, once."""
    tmp = tmp_path_factory.mktemp("base")
    out = {}
    for path in CONFIGS:
        data = yaml.safe_load(path.read_text())
        for command in _commands(data):
            out[path.name, command[0]] = _run(data, command, tmp)
    return out


@pytest.mark.parametrize("path", CONFIGS, ids=lambda p: p.stem)
@pytest.mark.parametrize("seed", [1, 2])
def test_declaration_order_changes_nothing(
    path: Path, seed: int, baselines: dict, tmp_path: Path
) -> None:
    data = yaml.safe_load(path.read_text())
    other = permuted(data, seed)
    for command in _commands(data):
        _assert_same(
            baselines[path.name, command[0]],
            _run(other, command, tmp_path),
            f"{path.name} {command[0]} permuted (seed {seed})",
        )


@pytest.mark.parametrize("path", CONFIGS, ids=lambda p: p.stem)
def test_names_change_nothing(path: Path, baselines: dict, tmp_path: Path) -> None:
    data = yaml.safe_load(path.read_text())
    other, back = renamed(data, seed=3)
    for command in _commands(data):
        _assert_same(
            baselines[path.name, command[0]],
            _mapped(_run(other, command, tmp_path), back),
            f"{path.name} {command[0]} renamed",
        )


@pytest.mark.parametrize("path", CONFIGS + TEMPLATES, ids=lambda p: p.stem)
def test_units_change_nothing(path: Path, baselines: dict, tmp_path: Path) -> None:
    """Every quantity in other units: networks and the gearbox templates alike."""
    data = yaml.safe_load(path.read_text())
    other = in_other_units(data)
    assert other != data, "the transformation must rewrite some quantity"
    for command in _commands(data):
        _assert_same(
            baselines[path.name, command[0]]
            if (path.name, command[0]) in baselines
            else _run(data, command, tmp_path / "base"),
            _run(other, command, tmp_path),
            f"{path.name} {command[0]} in other units",
        )


@pytest.mark.parametrize("path", CONFIGS, ids=lambda p: p.stem)
def test_scaling_keeps_frequencies(path: Path, baselines: dict, tmp_path: Path) -> None:
    """ω² = k/J: every inertia, stiffness and damper times 7.3 leaves every natural frequency,
    mode kind and spring share as it was (and the damping ratios with it)."""
    data = yaml.safe_load(path.read_text())
    base = json.loads(baselines[path.name, "modes"] or "null")
    scaled_run = _run(scaled(data, 7.3), ["modes"], tmp_path)
    if base is None:
        assert scaled_run is None
        return
    other = json.loads(scaled_run or "null")
    a = [m["frequency_hz"] for m in base["modes"]]
    b = [m["frequency_hz"] for m in other["modes"]]
    assert differences(a, b, rel=1e-8, atol=1e-6) == []
    assert [m["character"]["kind"] for m in base["modes"]] == [
        m["character"]["kind"] for m in other["modes"]
    ]


def test_transformations_really_transform() -> None:
    """The transformations are not identities on a config with names, units and order."""
    data = yaml.safe_load((ROOT / "configs" / "two_gear_network.yaml").read_text())
    other, back = renamed(data, seed=3)
    text = yaml.safe_dump(other)
    assert all(name not in text.split() for name in ("m3:", "os", "gi"))
    assert {"e", "os", "clutch", "synchro 3rd"} <= set(back.values())
    assert permuted(data, 1)["network"]["inertias"] != data["network"]["inertias"]
    units = yaml.safe_dump(in_other_units(data))
    assert "g*cm^2" in units and "N*mm/rad" in units and "N/mm" in units


@settings(
    max_examples=15, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(seed=st.integers(0, 10_000))
def test_any_order_of_a_geared_network(seed: int, tmp_path: Path) -> None:
    """Any declaration order and any names of the two-gear network: the same modes, orders and
    rattle verdicts (a loose wheel's drag torque, a welded group's name)."""
    path = ROOT / "configs" / "two_gear_network.yaml"
    data = yaml.safe_load(path.read_text())
    base = {c[0]: _run(data, c, tmp_path) for c in (["modes"], ["orders", "--points", "40"])}
    other, back = renamed(permuted(data, seed), seed)
    for command in (["modes"], ["orders", "--points", "40"]):
        _assert_same(
            base[command[0]],
            _mapped(_run(other, command, tmp_path), back),
            f"two_gear_network {command[0]}, seed {seed}",
        )
