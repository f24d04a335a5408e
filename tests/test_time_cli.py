"""`drivetrain simulate` end to end: the paper's SMF/DMF verdict, outputs and bad options."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from drivetrain_cli.cli import app

CONFIGS = Path(__file__).resolve().parents[1] / "configs"
ENGINE = str(CONFIGS / "paper_engine.yaml")
LOOSE = {"o1", "o2", "i4", "o5", "ri", "or"}  # the loose wheels of paper_engine.yaml in 3rd


def run(*args: str) -> tuple[int, str, str]:
    result = CliRunner().invoke(app, list(args))
    return result.exit_code, result.stdout, result.stderr


def run_json(*args: str) -> dict:
    code, out, err = run(*args, "--json")
    assert code == 0, err
    return json.loads(out)


@pytest.fixture(scope="module")
def verdict(tmp_path_factory: pytest.TempPathFactory) -> dict[str, dict]:
    out = tmp_path_factory.mktemp("simulate")
    common = ("simulate", ENGINE, "--rpm", "1800", "--duration", "0.35")
    return {
        "smf": run_json(*common, "--out", str(out / "smf")) | {"folder": str(out / "smf")},
        "dmf": run_json(*common, "--dmf", "--out", str(out / "dmf")),
    }


def test_smf_loose_wheels_rattle_every_firing_cycle(verdict) -> None:
    """Paper Sec 3.1-3.3: with the SMF the unloaded wheels rattle at 1800 rpm."""
    wheels = {w["dof"]: w for w in verdict["smf"]["wheels"]}
    assert set(wheels) >= LOOSE
    for dof in LOOSE:
        w = wheels[dof]
        assert w["impacts_per_cycle"] >= 1.0, dof
        assert w["free_fraction"] > 0.1 and w["impact_velocity_max"] > 0.0
        assert w["linear_inertia_drag_ratio"] > 1.0  # the linear criterion agrees
    loaded = [w for w in verdict["smf"]["wheels"] if w["dof"] not in LOOSE]
    assert loaded and all(
        w["contact_fraction"] == pytest.approx(1.0) for w in loaded
    )  # the engaged mesh


def test_dmf_cuts_the_impacts_tenfold(verdict) -> None:
    """Paper Sec 3.3: the DMF isolates the gearbox; ≥ 10x fewer impacts, or none."""

    def total(run: dict) -> float:
        return sum(w["impacts_per_s"] + w["coast_impacts_per_s"] for w in run["wheels"])

    assert total(verdict["dmf"]) <= 0.1 * total(verdict["smf"])
    for w in verdict["dmf"]["wheels"]:
        assert w["linear_inertia_drag_ratio"] is None or w["linear_inertia_drag_ratio"] < 1.0


def test_outputs_and_json_fields(verdict) -> None:
    smf = verdict["smf"]
    assert {"scenario", "integrator", "duration_s", "settle_s", "wheels", "rpm"} <= set(smf)
    assert smf["scenario"] == "wot" and smf["rpm"] == 1800.0
    assert "rtol" in smf["integrator"]
    keys = {"dof", "impacts_per_s", "coast_impacts_per_s", "impact_velocity_rms",
            "impact_velocity_max", "contact_fraction", "mesh_force_std"}  # fmt: skip
    assert all(keys <= set(w) for w in smf["wheels"])
    folder = Path(smf["folder"])
    for name in ("simulate.npz", "simulate.csv", "rattle.csv", "backlash.png", "phase.png",
                 "impacts.png", "spectrum.png"):  # fmt: skip
        assert (folder / name).is_file(), name
    data = np.load(folder / "simulate.npz")
    assert data["theta"].shape == (len(data["dofs"]), data["t"].size)
    assert data["t"][-1] == pytest.approx(0.35)
    rows = (folder / "simulate.csv").read_text().splitlines()
    assert 2 < len(rows) <= 2001


def test_a_driveline_that_is_not_the_paper(tmp_path: Path) -> None:
    """rwd_propshaft with a clearance on its loaded headset mesh: the mesh stays in contact
    under the mean torque (no rattle), and the run says which integrator it used."""
    text = (CONFIGS / "rwd_propshaft.yaml").read_text()
    text = text.replace(
        "      stiffness: 3.0e8 N/m               # linear mesh stiffness along the line of action"
        "\n",
        "      stiffness: 3.0e8 N/m\n      backlash: 0.1 mm\n",
    )
    anchor = "  operating_rpm: [1500, 3000]\n"
    assert anchor in text
    text = text.replace(anchor, anchor + "  harmonics:\n    - {order: 2, amplitude: 60 N*m}\n")
    text += (
        "simulate:\n  scenarios:\n    cruise: {kind: steady, rpm: 2000, mean_torque: 120 N*m}\n"
        "  duration: 0.25\n  settle: 0.1\n"
    )
    path = tmp_path / "rwd.yaml"
    path.write_text(text)
    payload = run_json("simulate", str(path), "--out", str(tmp_path / "o"))
    (wheel,) = payload["wheels"]
    assert wheel["mesh"] == "headset" and wheel["impacts_per_s"] == 0.0
    assert wheel["contact_fraction"] == pytest.approx(1.0) and wheel["mean_force"] > 0.0


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("--scenario", "nope"), "candidates: wot, idle"),
        (("--rpm", "fast"), "--rpm"),
        (("--rpm", "0"), "--rpm"),
        (("--duration", "0.1"), "settling time"),
    ],
)
def test_bad_options_exit_2_without_traceback(args, message, tmp_path: Path) -> None:
    code, _out, err = run("simulate", ENGINE, *args, "--out", str(tmp_path / "x"))
    assert code == 2 and message in err and "Traceback" not in err
    assert not (tmp_path / "x").exists()
