"""nlfrf against simulate on configs/paper_engine.yaml (14 DOFs, a backlash on all seven
loose-wheel meshes, drag torques; issue 22, item 7): with the dual-mass flywheel, at quiet
speeds, every DOF's firing-order amplitude of the HB branch equals the settled time run's; with
the single-mass flywheel the meshes' grazing speeds bracket where simulate's impacts end."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import drivetrain_cli as dt

ENGINE = Path(__file__).resolve().parents[1] / "configs" / "paper_engine.yaml"


def firing_amplitudes(sim, speed: float) -> np.ndarray:
    """(n,) order-2 amplitude [rad, 0-peak] of every DOF over the steady whole cycles."""
    h = sim.histories[0].history
    w = 2.0 * speed * 2.0 * np.pi / 60.0
    T = 2.0 * np.pi / w
    cycles = int((h.t[-1] - h.settle) / T)
    grid = h.t[-1] - cycles * T + np.arange(cycles * 256) * T / 256
    q = np.array([np.interp(grid, h.t, row) for row in h.theta])
    return 2.0 * np.abs(np.mean(q * np.exp(-1j * w * grid), axis=1))


def test_dmf_quiet_speeds_agree_with_simulate() -> None:
    d = dt.load(ENGINE).variant(dmf=True)
    r = d.nlfrf(rpm=(1400.0, 3000.0), harmonics=4)
    b = r.branches[0]
    assert b.end.startswith("reached") and not r.grazing_hz  # no rattle from 1400 rpm
    for speed in (1800.0, 2400.0):
        hb = np.array([np.interp(speed, r.rpm(b.omega), a) for a in b.amplitude.T])
        sim = d.simulate(rpm=speed)
        assert sum(w.impacts_per_s for w in sim.runs[0].wheels) == 0.0
        np.testing.assert_allclose(hb, firing_amplitudes(sim, speed), rtol=1e-2)


def test_smf_grazing_brackets_the_end_of_the_impacts() -> None:
    """Up from 3200 rpm the HB regains contact on the last meshes by 3400 rpm; simulate
    shows impacts at 3200 rpm and none at 3400 rpm."""
    d = dt.load(ENGINE)
    r = d.nlfrf(rpm=(3200.0, 3600.0), harmonics=4)
    speeds = [float(r.rpm(e["omega_rad_s"])) for e in r.marks() if e["event"].startswith("contact")]
    assert speeds and all(3200.0 < s < 3400.0 for s in speeds)
    impacts = {
        s: sum(w.impacts_per_s + w.coast_impacts_per_s for w in d.simulate(rpm=s).runs[0].wheels)
        for s in (3200.0, 3400.0)
    }
    assert impacts[3200.0] > 0.0 and impacts[3400.0] == pytest.approx(0.0)


def test_smf_rattle_reports_no_periodic_solution() -> None:
    """At 1800 rpm the single-mass flywheel's loose wheels rattle (simulate: 4-10 impacts per
    firing period on six meshes). Newton from the linear start does not converge there, and
    the forcing homotopy stops where a mesh first loses contact: the result says that no
    periodic solution was found, with no branch, instead of drawing one."""
    d = dt.load(ENGINE)
    r = d.nlfrf(rpm=(1790.0, 1810.0), harmonics=4)
    assert not r.branches
    found = [n for n in r.notes if n.startswith("no periodic solution found")]
    assert len(found) == 2 and all("× the forcing" in n for n in found)
    assert "no periodic solution" in r.table().notes[-1]


def test_dmf_grazing_is_where_simulate_first_shows_impacts() -> None:
    """With the dual-mass flywheel the HB branch from 1240 rpm up regains contact on a single
    mesh; simulate shows impacts on that mesh alone at 1240 rpm and none at 1260 rpm, and the
    grazing speed lies between (1246.7 rpm measured)."""
    d = dt.load(ENGINE).variant(dmf=True)
    r = d.nlfrf(rpm=(1240.0, 1300.0), harmonics=4)
    grazing = [e for e in r.marks() if e["event"].startswith("contact")]
    assert len(grazing) == 1 and grazing[0]["event"] == "contact regained"
    mesh, speed = grazing[0]["element"], grazing[0]["rpm"]
    assert 1240.0 < speed < 1260.0
    impacts = {
        s: {
            w.mesh: w.impacts_per_s + w.coast_impacts_per_s
            for w in d.simulate(rpm=s).runs[0].wheels
        }
        for s in (1240.0, 1260.0)
    }
    assert impacts[1240.0][mesh] > 0.0
    assert all(v == 0.0 for m, v in impacts[1240.0].items() if m != mesh)
    assert all(v == 0.0 for v in impacts[1260.0].values())
