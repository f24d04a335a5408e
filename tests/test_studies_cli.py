"""`drivetrain sweep` and `drivetrain gears` end to end."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from drivetrain_cli.analysis import solve_modes
from drivetrain_cli.analysis.sweep import clutch_mode
from drivetrain_cli.cli import app
from drivetrain_cli.config import load
from drivetrain_cli.model import assemble
from drivetrain_cli.model.variants import with_stiffness

PAPER = "configs/paper.yaml"
RWD = "configs/rwd_propshaft.yaml"


def run(*args: str) -> tuple[int, str, str]:
    result = CliRunner().invoke(app, list(args))
    return result.exit_code, result.stdout, result.stderr


def run_json(*args: str) -> dict:
    code, out, err = run(*args, "--json")
    assert code == 0, err
    return json.loads(out)


def test_sweep_reproduces_table6_clutch_mode(tmp_path: Path) -> None:
    """Table 6: the clutch mode of the reduced model at k_c3 and k_c4 (config stages 3 and 4)."""
    stages = {s.label: s.stiffness for s in load(PAPER).config.transmission.clutch.stages}
    span = f"{stages['3']}:{stages['4']}:2"
    payload = run_json(
        "sweep", PAPER, "--reduced", "--set", f"transmission.clutch.stiffness={span}",
        "--out", str(tmp_path),
    )  # fmt: skip
    assert payload["parameters"] == [
        {"path": "transmission.clutch.stiffness", "values": [stages["3"], stages["4"]]}
    ]
    clutch = payload["modes"][payload["clutch_mode"]]["frequency_hz"]
    assert [round(f, 2) for f in clutch] == [40.57, 60.60]
    assert payload["effects"] == {"transmission.clutch.stiffness": "spring"}
    assert (tmp_path / "sweep.csv").is_file() and (tmp_path / "sweep.png").is_file()


def test_sweep_units_and_log_spacing_match_single_solves(tmp_path: Path) -> None:
    payload = run_json(
        "sweep", PAPER, "--set", "transmission.clutch.stiffness=0.3 kN*m/rad:30000:9", "--log",
        "--no-plots", "--out", str(tmp_path),
    )  # fmt: skip
    values = payload["parameters"][0]["values"]
    np.testing.assert_allclose(values, np.geomspace(300.0, 3e4, 9), rtol=1e-15)
    network = load(PAPER).network()
    freqs = np.array([m["frequency_hz"] for m in payload["modes"]])  # (m, 9), tracked
    for i, value in enumerate(values):
        modal = solve_modes(assemble(with_stiffness(network, "clutch spring", value)))
        np.testing.assert_allclose(np.sort(freqs[:, i]), modal.frequencies_hz[1:], rtol=1e-9)
        if i == 0:  # modes are labelled at the first grid point
            assert payload["clutch_mode"] == clutch_mode(modal) - modal.n_rigid


def test_sweep_2d_grid_shape_and_values(tmp_path: Path) -> None:
    payload = run_json(
        "sweep", RWD, "--set", "network.couplings.clutch.stiffness=500:3000:4",
        "--set", "network.inertias.f.inertia=0.08:0.2:3", "--out", str(tmp_path),
    )  # fmt: skip
    assert [len(p["values"]) for p in payload["parameters"]] == [4, 3]
    for mode in payload["modes"]:
        assert np.shape(mode["frequency_hz"]) == (4, 3)
        assert np.shape(mode["firing_order_rpm"]) == (4, 3)
    assert (tmp_path / "sweep.png").is_file()
    # each grid point agrees, as a set of frequencies, with a direct solution
    loaded = load(RWD)
    freqs = np.array([m["frequency_hz"] for m in payload["modes"]])  # (m, 4, 3)
    for i, kc in enumerate(payload["parameters"][0]["values"]):
        for j, jf in enumerate(payload["parameters"][1]["values"]):
            net = with_stiffness(loaded.network(), "clutch spring", kc)
            inertias = tuple(replace(x, inertia=jf) if x.name == "f" else x for x in net.inertias)
            ref = solve_modes(assemble(replace(net, inertias=inertias))).frequencies_hz[1:]
            np.testing.assert_allclose(np.sort(freqs[:, i, j]), ref, rtol=1e-9)


@pytest.mark.parametrize(
    ("setting", "needle"),
    [
        ("transmission.clutch.stifness=1:2:3", "transmission.clutch.stiffness"),
        ("transmission.clutch=1:2:3", "transmission.clutch.stiffness"),
        ("transmission.clutch.stiffness=1 kg:2:3", "not a torsional stiffness"),
        ("transmission.clutch.stiffness=-5:2:3", "must be > 0"),
        ("transmission.clutch.stiffness=5:2:3", "LO < HI"),
        ("transmission.clutch.stiffness=1:2", "PATH=LO:HI:N"),
        ("transmission.clutch.stiffness=1:2:1", "N must be from 2"),
        ("dmf.stiffness=100:200:3", "does not change"),
        ("engine.idle_rpm=100:200:3", "nearby"),
    ],
)
def test_sweep_bad_settings_exit_2_without_outputs(
    tmp_path: Path, setting: str, needle: str
) -> None:
    code, _, err = run("sweep", PAPER, "--set", setting, "--out", str(tmp_path / "o"))
    assert code == 2
    assert needle in err and "Traceback" not in err
    assert not (tmp_path / "o").exists()


def test_gears_surging_mode_per_gear(tmp_path: Path) -> None:
    payload = run_json("gears", PAPER, "--out", str(tmp_path))
    by_gear = {g["gear"]: g for g in payload["gears"]}
    assert list(by_gear) == ["1", "2", "3", "4", "5", "R", "N"]
    expected = {"1": 3.75, "2": 6.04, "3": 7.60, "4": 9.47, "5": 10.67, "R": 3.82}
    assert {g: round(by_gear[g]["surging_hz"], 2) for g in expected} == expected
    assert by_gear["N"]["n_rigid"] == 2 and by_gear["N"]["surging_hz"] is None
    assert all(by_gear[g]["n_rigid"] == 1 for g in expected)
    assert round(by_gear["3"]["clutch_hz"], 2) == 60.75  # the full model's Table 5 value
    for name in ("gears.csv", "gears.png", "campbell_gears.png"):
        assert (tmp_path / name).is_file()
    code, out, _ = run("gears", PAPER, "--no-plots", "--out", str(tmp_path / "t"))
    assert code == 0 and "surging" in out


def test_gears_refuses_a_network_config(tmp_path: Path) -> None:
    code, _, err = run("gears", RWD, "--out", str(tmp_path))
    assert code == 2 and "transmission" in err
