"""``simulate --dmf`` uses the DMF variant throughout (issue 18 item 5): the SMF's staged clutch
is not kept in series with the DMF, whose clutch is the linear ``dmf.clutch_stiffness``.

On a network with a staged clutch and a ``dmf:`` section (two_gear_network.yaml with a DMF and
a backlash on the idling 4th wheel), changing the SMF clutch's stages changed the DMF run's
mesh forces (the issue: 38.07 → 49.03 N); now the DMF run is the same number for number.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from drivetrain_cli.analysis.time.integrate import simulate
from drivetrain_cli.analysis.time.metrics import wheel_rattle
from drivetrain_cli.config import load
from drivetrain_cli.config.simulate import Scenario
from drivetrain_cli.studies.simulate import excitation, time_model
from drivetrain_cli.studies.variant import Variant

DMF = """
dmf:
  replaces: f
  clutch: clutch
  primary_fraction: 0.6
  secondary_fraction: 0.4
  stiffness: 350 N*m/rad
  clutch_stiffness: 10000 N*m/rad
rattle:
  drag_torques: {m4: 0.3 N*m}
"""


def config(tmp_path: Path, drive_stiffness: str) -> str:
    text = Path("configs/two_gear_network.yaml").read_text()
    text = text.replace("stiffness: 1500 N*m/rad, end_angle: 8 deg", drive_stiffness)
    text = text.replace(
        "radii: [36 mm, 44 mm]\n", "radii: [36 mm, 44 mm]\n      backlash: 0.1 mm\n"
    )
    path = tmp_path / f"dmf_{abs(hash(drive_stiffness))}.yaml"
    path.write_text(text + DMF)
    return str(path)


def run(path: str, dmf: bool):
    loaded = load(path)
    scenario = Scenario(mean_torque=100.0)
    model, _ = time_model(loaded, scenario, Variant(dmf=dmf))
    ex = excitation(loaded, model, scenario, 1500.0)
    return model, simulate(model, ex, 0.12, 0.04, method="DOP853", rtol=1e-7)


@pytest.fixture
def pair(tmp_path):
    soft = config(tmp_path, "stiffness: 1500 N*m/rad, end_angle: 8 deg")
    stiff = config(tmp_path, "stiffness: 4500 N*m/rad, end_angle: 3 deg")
    return soft, stiff


def test_smf_clutch_stages_do_not_change_a_dmf_run(pair):
    (m_soft, h_soft), (m_stiff, h_stiff) = (run(p, dmf=True) for p in pair)
    assert m_soft.D_s.shape[0] == 0 and m_soft.names_b == ("4th gear",)
    np.testing.assert_array_equal(m_soft.K, m_stiff.K)
    np.testing.assert_array_equal(h_soft.theta, h_stiff.theta)
    f_soft, f_stiff = (wheel_rattle(h)[0].mesh_force_std for h in (h_soft, h_stiff))
    assert f_soft == f_stiff


def test_the_smf_run_does_see_its_clutch_stages(pair):
    """The control: without --dmf the staged clutch is simulated, and its stages matter."""
    (m_soft, h_soft), (_, h_stiff) = (run(p, dmf=False) for p in pair)
    assert m_soft.D_s.shape[0] == 1
    assert wheel_rattle(h_soft)[0].mesh_force_std != pytest.approx(
        wheel_rattle(h_stiff)[0].mesh_force_std, rel=1e-3
    )


def test_dmf_run_clutch_is_the_linear_clutch_stiffness(pair):
    """The DMF's clutch in the time model is dmf.clutch_stiffness, as the linear --dmf model."""
    loaded = load(pair[0])
    model, _ = time_model(loaded, Scenario(mean_torque=100.0), Variant(dmf=True))
    np.testing.assert_allclose(model.K_tangent, model.system.K)
    clutch = next(s for s in model.system.springs if s.name == "clutch")
    assert clutch.stiffness == pytest.approx(10000.0)


def test_dmf_network_has_its_own_linear_clutch(pair):
    """At the source (model.variants.split_flywheel): the DMF network's clutch is the linear
    dmf.clutch_stiffness with no staged curve, whatever the SMF clutch's stages; before, the
    SMF's curve rode along on the DMF's clutch."""
    for path in pair:
        network = load(path).network(dmf=True)
        clutch = next(c for c in network.couplings if c.name == "clutch")
        assert clutch.stiffness == 10000.0 and clutch.curve is None
        smf = next(c for c in load(path).network().couplings if c.name == "clutch")
        assert smf.curve is not None  # the SMF keeps its staged curve


def test_linear_dmf_clutch_studies_do_not_see_the_smf_stages(pair):
    """clutch-sweep and clutch-amplitude of the DMF variant: before, they swept the SMF's
    stages on the DMF driveline (clutch mode 58.86 Hz with a 1500 N·m/rad drive stage, 84.42 Hz
    with 4500); the DMF's clutch has no stages, so both refuse and name the staged springs."""
    from drivetrain_cli import load as load_driveline
    from drivetrain_cli.errors import DrivetrainError

    for path in pair:
        dmf = load_driveline(path).variant(dmf=True)
        with pytest.raises(DrivetrainError, match="not a staged spring; staged springs: none"):
            dmf.clutch_sweep()
        with pytest.raises(DrivetrainError, match="not a staged spring; staged springs: none"):
            dmf.clutch_amplitude((1e-3, 1e-1, 5), clutch="clutch")
