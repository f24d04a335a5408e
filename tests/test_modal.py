"""Modes: the paper's Table 4, every engaged gear, closed forms, descriptions and referral."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from drivetrain_cli.analysis import kinematic_ratios, solve_modes
from drivetrain_cli.config import load
from drivetrain_cli.model import GearMesh, Inertia, Network, Shaft, assemble

PAPER = Path(__file__).resolve().parents[1] / "configs" / "paper.yaml"
TWO_PI = 2.0 * np.pi


@pytest.fixture(scope="module")
def paper():
    return load(PAPER)


@pytest.fixture(scope="module")
def paper_modes(paper):
    return solve_modes(assemble(paper.network()))


def chain(inertias: list[float], stiffnesses: list[float]) -> Network:
    names = [f"d{k}" for k in range(len(inertias))]
    return Network(
        "chain",
        tuple(Inertia(n, j) for n, j in zip(names, inertias, strict=True)),
        tuple(Shaft(f"k{k}", names[k], names[k + 1], s) for k, s in enumerate(stiffnesses)),
    )


def hand_frequencies(M: np.ndarray, K: np.ndarray) -> np.ndarray:
    """Natural frequencies [Hz] of hand-built matrices, by a general eigen-solver."""
    lam = np.linalg.eigvals(np.linalg.solve(M, K)).real
    return np.sort(np.sqrt(np.clip(lam, 0.0, None))) / TWO_PI


# --- the paper --------------------------------------------------------------------------------


def test_table4_14dof_column(paper_modes) -> None:
    """Table 4, 14-DOF: 7.6, 60.8, 272 Hz; the computation gives 7.600, 60.747, 272.465."""
    f = paper_modes.frequencies_hz
    assert paper_modes.system.size == 14
    assert paper_modes.n_rigid == 1
    assert f[0] == 0.0 and paper_modes.omega[0] == 0.0
    np.testing.assert_allclose(f[1:4], [7.600, 60.747, 272.465], rtol=0.0, atol=5e-4)
    # the paper rounds to 7.6, 60.8 (our 60.747 rounds to 60.7, see preamble), 272
    assert round(f[1], 1) == 7.6 and round(f[3]) == 272


def test_paper_modes_are_mass_normalised(paper_modes) -> None:
    s, phi, w = paper_modes.system, paper_modes.shapes, paper_modes.omega
    np.testing.assert_allclose(phi.T @ s.M @ phi, np.eye(s.size), atol=1e-10)
    scale = np.abs(s.K).max() * np.abs(phi).max() ** 2
    np.testing.assert_allclose(phi.T @ s.K @ phi, np.diag(w**2), atol=1e-10 * scale)
    assert np.all(np.diff(w) > 0.0)


def test_paper_frequencies_match_a_general_eigensolver(paper_modes) -> None:
    s = paper_modes.system
    expected = hand_frequencies(s.M, s.K)
    np.testing.assert_allclose(paper_modes.frequencies_hz[1:], expected[1:], rtol=1e-9)


def test_n_modes_keeps_the_lowest(paper) -> None:
    modal = solve_modes(assemble(paper.network()), n_modes=3)
    assert modal.shapes.shape == (14, 3)
    np.testing.assert_allclose(modal.frequencies_hz, [0.0, 7.600, 60.747], atol=5e-4)
    assert len(modal.descriptions) == 3


@pytest.mark.parametrize("gear", ["1", "2", "3", "4", "5", "R", "N"])
def test_every_gear_builds_and_solves(paper, gear: str) -> None:
    system = assemble(paper.network(engaged=gear))
    modal = solve_modes(system)
    neutral = gear == "N"
    assert system.size == (15 if neutral else 14)
    assert modal.n_rigid == (2 if neutral else 1)
    assert len(system.components()) == modal.n_rigid
    np.testing.assert_array_equal(modal.omega[: modal.n_rigid], 0.0)
    assert modal.omega[modal.n_rigid] > TWO_PI * 1.0
    # numerically, not just the count the code reports: exactly n_rigid near-zero eigenvalues
    lam = np.sort(np.linalg.eigvals(np.linalg.solve(system.M, system.K)).real)
    assert np.sum(np.abs(lam) < 1e-12 * lam[-1]) == modal.n_rigid
    phi = modal.shapes
    np.testing.assert_allclose(phi.T @ system.M @ phi, np.eye(system.size), atol=1e-10)
    assert modal.descriptions[: modal.n_rigid] == ("rigid body",) * modal.n_rigid


def test_engaged_gear_welds_its_loose_wheel(paper) -> None:
    dofs = {g: assemble(paper.network(engaged=g)).dofs for g in ["1", "3", "4", "R", "N"]}
    assert "o1" not in dofs["1"] and "i3" in dofs["1"]
    assert "i3" not in dofs["3"] and "o1" in dofs["3"]
    assert "i4" not in dofs["4"]
    assert "or" not in dofs["R"] and "ri" in dofs["R"]
    assert {"o1", "o2", "o5", "or", "i3", "i4", "ri"} <= set(dofs["N"])


def test_lower_gear_lowers_surging(paper) -> None:
    """Surging scales with the overall ratio: 1st < 2nd < 3rd < 4th < 5th."""
    surging = [solve_modes(assemble(paper.network(engaged=g))).frequencies_hz[1] for g in "12345"]
    assert np.all(np.diff(surging) > 0.0)


# --- closed forms -----------------------------------------------------------------------------


def test_two_inertias_on_a_spring() -> None:
    """f = √(k·(J1+J2)/(J1·J2)) / 2π; shape θ2/θ1 = -J1/J2 (Rao, Mechanical Vibrations §5.2)."""
    J1, J2, k = 0.138, 5.76e-3, 1838.0
    modal = solve_modes(assemble(chain([J1, J2], [k])))
    np.testing.assert_allclose(
        modal.frequencies_hz, [0.0, np.sqrt(k * (J1 + J2) / (J1 * J2)) / TWO_PI], rtol=1e-13
    )
    phi = modal.shapes[:, 1]
    assert phi[1] / phi[0] == pytest.approx(-J1 / J2, rel=1e-12)
    rigid = modal.shapes[:, 0]
    np.testing.assert_allclose(rigid, 1.0 / np.sqrt(J1 + J2), rtol=1e-14)


def test_gear_pair_reflected_by_ratio_squared() -> None:
    """motor J1 -k1- gear a =rigid mesh= gear b -k2- load J2 is, referred to the motor side with
    n = Rb/Ra, the chain J1 -k1- (Ja + Jb/n²) -k2/n²- J2/n² (Friswell et al. 2010 §2.4)."""
    J1, Ja, Jb, J2 = 0.05, 2e-3, 9e-3, 1.2
    k1, k2, Ra, Rb = 4000.0, 25_000.0, 0.025, 0.085
    geared = Network(
        "geared",
        (Inertia("motor", J1), Inertia("a", Ja), Inertia("b", Jb), Inertia("load", J2)),
        (
            Shaft("k1", "motor", "a", k1),
            GearMesh("mesh", "a", "b", Ra, Rb, None),
            Shaft("k2", "b", "load", k2),
        ),
    )
    modal = solve_modes(assemble(geared))
    n2 = (Rb / Ra) ** 2
    M = np.diag([J1, Ja + Jb / n2, J2 / n2])
    K = np.array([[k1, -k1, 0.0], [-k1, k1 + k2 / n2, -k2 / n2], [0.0, -k2 / n2, k2 / n2]])
    expected = hand_frequencies(M, K)
    assert modal.system.size == 3
    np.testing.assert_allclose(modal.frequencies_hz[1:], expected[1:], rtol=1e-11)
    assert modal.frequencies_hz[0] == 0.0
    # and the same as the shaft-only chain that the reflection describes
    reflected = solve_modes(assemble(chain([J1, Ja + Jb / n2, J2 / n2], [k1, k2 / n2])))
    np.testing.assert_allclose(modal.frequencies_hz, reflected.frequencies_hz, rtol=1e-12)


def test_flexible_mesh_between_two_disks() -> None:
    """ω² = kg·(Ra²/Ja + Rb²/Jb): the mesh is a linear spring along the line of action."""
    Ja, Jb, Ra, Rb, kg = 5.8e-4, 5.33e-3, 35.5e-3, 46.01e-3, 2.7e8
    net = Network(
        "mesh",
        (Inertia("a", Ja), Inertia("b", Jb)),
        (GearMesh("m", "a", "b", Ra, Rb, kg),),
    )
    modal = solve_modes(assemble(net))
    omega = np.sqrt(kg * (Ra**2 / Ja + Rb**2 / Jb))
    np.testing.assert_allclose(modal.omega, [0.0, omega], rtol=1e-12)
    # the rigid mode counter-rotates the gears: θb/θa = -Ra/Rb
    rigid = modal.shapes[:, 0]
    assert rigid[1] / rigid[0] == pytest.approx(-Ra / Rb, rel=1e-12)


def test_friswell_five_disk_chain() -> None:
    """Friswell et al., Dynamics of Rotating Machines (2010), Ex. 9.7.1."""
    modal = solve_modes(
        assemble(chain([3.5e-3, 3.5e-3, 3.5e-3, 0.15, 0.05], [12e3, 12e3, 14e3, 10e3]))
    )
    np.testing.assert_allclose(
        modal.frequencies_hz, [0.0, 81.21, 141.21, 378.95, 536.36], rtol=0.0, atol=0.01
    )
    assert modal.n_rigid == 1


# --- descriptions and referral ----------------------------------------------------------------


def test_paper_mode_descriptions(paper_modes) -> None:
    d = paper_modes.descriptions
    assert d[0] == "rigid body"
    assert d[1].startswith("driveline surging")
    assert "axles / vehicle" in d[1]
    assert d[2] == "clutch spring"
    assert d[3] == "input shaft"


def test_energy_fractions_sum_to_one(paper_modes) -> None:
    fractions = paper_modes.energy_fractions
    assert fractions.shape == (len(paper_modes.system.springs), 14)
    np.testing.assert_array_equal(fractions[:, 0], 0.0)
    np.testing.assert_allclose(fractions[:, 1:].sum(axis=0), 1.0, rtol=1e-12)
    clutch = [k for k, s in enumerate(paper_modes.system.springs) if s.group == "clutch spring"]
    assert fractions[clutch, 2].sum() > 0.5


def test_scaled_shapes_peak_at_one(paper_modes) -> None:
    shapes = paper_modes.scaled_shapes()
    np.testing.assert_allclose(np.abs(shapes).max(axis=0), 1.0, rtol=1e-15)
    assert np.all(shapes.max(axis=0) == 1.0)  # largest entry positive


@pytest.mark.parametrize("reference", ["i", "o", "v", "f"])
def test_referral_makes_the_rigid_mode_flat(paper_modes, reference: str) -> None:
    raw = paper_modes.scaled_shapes()[:, 0]
    assert np.ptp(raw) > 0.1  # not flat before: the gears change speed and sign
    referred = paper_modes.scaled_shapes(refer_to=reference)
    np.testing.assert_allclose(referred[:, 0], 1.0, rtol=1e-12)


def test_kinematic_ratios_are_gear_ratios(paper_modes) -> None:
    """θ/θ_i in rigid motion: o turns at -R_i3/R_o3, the differential at (R_i3/R_o3)(R_od/R_d)."""
    s = paper_modes.system
    r = kinematic_ratios(s, "i")
    g3, fd = 35.50 / 46.01, 26.63 / 103.37
    expected = {"f": 1.0, "h": 1.0, "i": 1.0, "o": -g3, "d": g3 * fd, "v": g3 * fd}
    expected |= {"o1": -18.30 / 63.20, "o5": -45.92 / 35.58, "ri": -16.36 / 40.14}
    expected |= {"or": 16.36 / 54.95, "i4": g3 * 39.55 / 41.95}
    for dof, value in expected.items():
        assert r[s.dofs.index(dof)] == pytest.approx(value, rel=1e-12), dof


def test_neutral_referral_leaves_the_other_part_alone(paper) -> None:
    system = assemble(paper.network(engaged="N"))
    r = kinematic_ratios(system, "f")
    # engine side (f, h, i) at 1; the output side is not kinematically tied to f
    for dof in ("f", "h", "i", "v", "d"):
        assert r[system.dofs.index(dof)] == pytest.approx(1.0)
    assert r[system.dofs.index("o1")] == pytest.approx(-18.30 / 63.20)
