"""Frequency response (paper Eqs 29-32): closed forms, reciprocity, modal sum = direct solve."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from drivetrain_cli.analysis import (
    ModalDamping,
    RayleighDamping,
    damping_ratios,
    frequency_grid,
    frequency_response,
    solve_modes,
)
from drivetrain_cli.analysis.peaks import resonance_peaks
from drivetrain_cli.config import load
from drivetrain_cli.errors import ModelError
from drivetrain_cli.model import GearMesh, Inertia, Network, Shaft, assemble

PAPER = Path(__file__).resolve().parents[1] / "configs" / "paper.yaml"
TWO_PI = 2.0 * np.pi


@pytest.fixture(scope="module")
def paper_modal():
    return solve_modes(assemble(load(PAPER).network()))


def direct_solve(M, K, C, force, frequencies_hz) -> np.ndarray:
    """(n, f) receptance by one dense solve of (K − ω²M + iωC)·θ = T per frequency."""
    columns = []
    for f in frequencies_hz:
        w = TWO_PI * f
        columns.append(np.linalg.solve(K - w**2 * M + 1j * w * C, force))
    return np.array(columns).T


def two_disks(J1: float, J2: float, k: float, c: float = 0.0) -> Network:
    return Network("two", (Inertia("a", J1), Inertia("b", J2)), (Shaft("k", "a", "b", k, c),))


# --- closed forms -----------------------------------------------------------------------------


def test_two_disk_undamped_closed_form() -> None:
    """H_aa = (k − ω²J2)/(ω⁴J1J2 − ω²k(J1+J2)), H_ba = k/(…) (inverse of the 2×2 dynamic
    stiffness)."""
    J1, J2, k = 0.138, 5.76e-3, 1838.0
    modal = solve_modes(assemble(two_disks(J1, J2, k)))
    f = np.array([0.7, 3.0, 20.0, 55.0, 150.0, 480.0])
    w = TWO_PI * f
    det = w**4 * J1 * J2 - w**2 * k * (J1 + J2)
    H = frequency_response(modal, f, "a", ModalDamping((0.0,))).receptance
    np.testing.assert_allclose(H[0], (k - w**2 * J2) / det, rtol=1e-10)
    np.testing.assert_allclose(H[1], k / det, rtol=1e-10)


def test_two_disk_modal_damping_closed_form() -> None:
    """H_aa = −1/((J1+J2)ω²) + (J2/(J1(J1+J2)))/(ωn² − ω² + 2iζωnω) (Ewins 2000, Eq 2.68),
    with the mass-normalised modes of two disks on a spring written out by hand."""
    J1, J2, k, zeta = 0.05, 0.02, 900.0, 0.05
    modal = solve_modes(assemble(two_disks(J1, J2, k)))
    wn = np.sqrt(k * (J1 + J2) / (J1 * J2))
    f = np.linspace(1.0, 100.0, 397)
    w = TWO_PI * f
    expected = -1.0 / ((J1 + J2) * w**2) + (J2 / (J1 * (J1 + J2))) / (
        wn**2 - w**2 + 2j * zeta * wn * w
    )
    H = frequency_response(modal, f, "a", ModalDamping((zeta,)))
    assert H.method == "modal superposition"
    np.testing.assert_allclose(H.receptance[0], expected, rtol=1e-10)
    # at resonance the elastic term is −i·φ²/(2ζωn²), 90° behind the torque
    at = frequency_response(modal, np.array([wn / TWO_PI]), "a", ModalDamping((zeta,)))
    elastic = at.receptance[0, 0] + 1.0 / ((J1 + J2) * wn**2)
    assert elastic.real == pytest.approx(0.0, abs=1e-12 * abs(elastic))
    assert elastic.imag == pytest.approx(-J2 / (J1 * (J1 + J2)) / (2 * zeta * wn**2), rel=1e-12)
    # and interpolation between grid points lands close to it
    interpolated = H.at(H.receptance, "a", wn / TWO_PI) + 1.0 / ((J1 + J2) * wn**2)
    assert interpolated.imag == pytest.approx(elastic.imag, rel=1e-2)


def test_viscous_damper_matches_closed_form() -> None:
    """A dashpot c on the shaft: (k + iωc) replaces k in the 2×2 inverse."""
    J1, J2, k, c = 0.05, 0.02, 900.0, 0.8
    modal = solve_modes(assemble(two_disks(J1, J2, k, c)))
    f = np.geomspace(0.5, 500.0, 301)
    w = TWO_PI * f
    kc = k + 1j * w * c
    det = (kc - w**2 * J1) * (kc - w**2 * J2) - kc**2
    H = frequency_response(modal, f, "a", ModalDamping((0.0,)))
    assert H.method == "complex modal superposition"
    np.testing.assert_allclose(H.receptance[0], (kc - w**2 * J2) / det, rtol=1e-10)
    np.testing.assert_allclose(H.receptance[1], kc / det, rtol=1e-10)


def test_damped_network_matches_independent_direct_solve() -> None:
    """Dampers on couplings plus 5 % modal damping: C = C_dampers + M·Φ·diag(2ζω)·Φᵀ·M."""
    net = Network(
        "damped",
        (
            Inertia("e", 0.15),
            Inertia("c", 6e-3),
            Inertia("g1", 2e-3),
            Inertia("g2", 4e-3),
            Inertia("w", 2.0),
        ),
        (
            Shaft("clutch", "e", "c", 1500.0, 0.4),
            Shaft("input", "c", "g1", 8000.0),
            GearMesh("mesh", "g1", "g2", 0.03, 0.05, 2e8, damping=500.0),
            Shaft("axle", "g2", "w", 9000.0, 2.0),
        ),
    )
    s = assemble(net)
    modal = solve_modes(s)
    f = np.linspace(0.5, 800.0, 160)
    zeta = 0.05 * (modal.omega > 0)
    phi = modal.shapes
    C = s.C + s.M @ phi @ np.diag(2 * zeta * modal.omega) @ phi.T @ s.M
    force = np.eye(s.size)[0]
    result = frequency_response(modal, f, "e")
    assert result.method == "complex modal superposition"
    expected = direct_solve(s.M, s.K, C, force, f)
    np.testing.assert_allclose(
        result.receptance, expected, rtol=1e-9, atol=1e-12 * np.abs(expected).max()
    )


# --- the paper model --------------------------------------------------------------------------


def test_modal_superposition_equals_direct_solve(paper_modal) -> None:
    s, phi, w = paper_modal.system, paper_modal.shapes, paper_modal.omega
    zeta = np.where(w > 0, 0.05, 0.0)
    C = s.M @ phi @ np.diag(2 * zeta * w) @ phi.T @ s.M
    f = np.geomspace(0.5, 5000.0, 120)
    for excite in ("f", "o5", "v"):
        force = np.zeros(s.size)
        force[s.dofs.index(excite)] = 1.0
        expected = direct_solve(s.M, s.K, C, force, f)
        H = frequency_response(paper_modal, f, excite).receptance
        scale = np.abs(expected).max(axis=0)  # per frequency
        np.testing.assert_allclose(H, expected, rtol=0.0, atol=1e-9 * scale.max())
        np.testing.assert_allclose(np.abs(H - expected).max(axis=0) / scale, 0.0, atol=1e-7)


def test_reciprocity(paper_modal) -> None:
    """H_ij = H_ji (Maxwell-Betti): excite i respond j equals excite j respond i."""
    f = np.linspace(0.5, 500.0, 250)
    dofs = paper_modal.dofs
    responses = {d: frequency_response(paper_modal, f, d) for d in ("f", "h", "i", "o5", "d", "v")}
    for a in responses:
        for b in responses:
            Hab = responses[b].receptance[dofs.index(a)]
            Hba = responses[a].receptance[dofs.index(b)]
            np.testing.assert_allclose(Hab, Hba, rtol=1e-9, atol=1e-14 * np.abs(Hab).max())


def test_reciprocity_with_dampers() -> None:
    net = Network(
        "d3",
        (Inertia("a", 0.1), Inertia("b", 0.01), Inertia("c", 0.5)),
        (Shaft("s1", "a", "b", 2000.0, 0.3), Shaft("s2", "b", "c", 5000.0, 1.1)),
    )
    modal = solve_modes(assemble(net))
    f = np.linspace(1.0, 200.0, 50)
    Ha = frequency_response(modal, f, "a").receptance
    Hc = frequency_response(modal, f, "c").receptance
    np.testing.assert_allclose(Ha[2], Hc[0], rtol=1e-10)


def test_quantities(paper_modal) -> None:
    f = np.linspace(0.5, 500.0, 100)
    r = frequency_response(paper_modal, f, "f")
    w = TWO_PI * f
    np.testing.assert_allclose(r.mobility, 1j * w * r.receptance, rtol=1e-15)
    np.testing.assert_allclose(r.accelerance, -(w**2) * r.receptance, rtol=1e-15)
    TR = r.transmissibility()
    np.testing.assert_array_equal(TR[r.row("f")], 1.0)
    np.testing.assert_allclose(TR, r.mobility / r.mobility[r.row("f")], rtol=1e-13)
    TRh = r.transmissibility("h")
    np.testing.assert_array_equal(TRh[r.row("h")], 1.0)
    assert r.receptance.shape == (14, 100)
    assert r.excitation == "f"


def test_paper_mobility_peaks(paper_modal) -> None:
    """Fig 5 text: |Y_ff|, |Y_hf| resonate at 7 and 60 Hz; |Y_if| at 7, 60 and 273 Hz.

    With 5 % damping the driving-point peak of the clutch mode sits at 62.6 Hz (the flywheel
    is near the mode's node and an anti-resonance pulls the peak up), hence 2.5 Hz of slack."""
    f = frequency_grid(0.5, 500.0, 4000)
    Y = np.abs(frequency_response(paper_modal, f, "f").mobility)
    dofs = paper_modal.dofs
    peaks = {d: resonance_peaks(f, Y[dofs.index(d)], top=3) for d in ("f", "h", "i")}
    for d in ("f", "h"):
        near = [p for p in peaks[d] if p < 100.0]
        assert len(near) == 2
        np.testing.assert_allclose(near[0], 7.6, atol=0.05)
        np.testing.assert_allclose(near[1], 60.7, atol=2.5)
    np.testing.assert_allclose(peaks["i"], [7.6, 60.7, 272.5], rtol=0.015)


def test_excitation_at_a_welded_node_is_its_dof(paper_modal) -> None:
    f = np.array([10.0, 100.0])
    at_t = frequency_response(paper_modal, f, "t")  # tires welded to the vehicle
    at_v = frequency_response(paper_modal, f, "v")
    assert at_t.excitation == "t"  # the name asked for; it acts on DOF v
    np.testing.assert_array_equal(at_t.receptance, at_v.receptance)
    np.testing.assert_array_equal(at_t.transmissibility(), at_v.transmissibility())


def test_torque_on_a_rigidly_geared_node_is_scaled_by_the_ratio() -> None:
    """A unit torque on gear b, rigidly meshed to DOF a (θb = −(Ra/Rb)·θa), does virtual work
    −(Ra/Rb)·δθa: the generalised force on a is −Ra/Rb."""
    Ra, Rb = 0.025, 0.085
    net = Network(
        "geared",
        (Inertia("m", 0.05), Inertia("a", 2e-3), Inertia("b", 9e-3), Inertia("l", 1.2)),
        (
            Shaft("k1", "m", "a", 4000.0),
            GearMesh("g", "a", "b", Ra, Rb, None),
            Shaft("k2", "b", "l", 25_000.0),
        ),
    )
    modal = solve_modes(assemble(net))
    f = np.array([3.0, 30.0, 300.0])
    on_b = frequency_response(modal, f, "b").receptance
    on_a = frequency_response(modal, f, "a").receptance
    np.testing.assert_allclose(on_b, -(Ra / Rb) * on_a, rtol=1e-12)


# --- damping ----------------------------------------------------------------------------------


def test_rayleigh_damping_ratios(paper_modal) -> None:
    """ζr = α/(2ωr) + β·ωr/2 (Clough & Penzien, Dynamics of Structures, §12.4); 0 if rigid."""
    alpha, beta = 3.0, 2e-5
    zeta = damping_ratios(paper_modal, RayleighDamping(alpha, beta))
    w = paper_modal.omega
    assert zeta[0] == 0.0
    np.testing.assert_allclose(zeta[1:], alpha / (2 * w[1:]) + beta * w[1:] / 2, rtol=1e-15)


def test_stiffness_proportional_damping_equals_direct_solve(paper_modal) -> None:
    """C = β·K leaves the rigid mode undamped, so the modal sum is exact for it."""
    beta = 1e-4
    s = paper_modal.system
    f = np.geomspace(0.5, 500.0, 80)
    H = frequency_response(paper_modal, f, "f", RayleighDamping(0.0, beta)).receptance
    expected = direct_solve(s.M, s.K, beta * s.K, np.eye(s.size)[0], f)
    np.testing.assert_allclose(H, expected, rtol=0.0, atol=1e-9 * np.abs(expected).max())
    np.testing.assert_allclose(H[0], expected[0], rtol=1e-7)


def test_modal_damping_ratios() -> None:
    modal = solve_modes(assemble(two_disks(1.0, 2.0, 100.0)))
    np.testing.assert_array_equal(damping_ratios(modal, ModalDamping()), [0.0, 0.05])
    np.testing.assert_array_equal(damping_ratios(modal, ModalDamping((0.02,))), [0.0, 0.02])


def test_per_mode_ratios(paper_modal) -> None:
    ratios = tuple(0.01 * k for k in range(1, 14))
    zeta = damping_ratios(paper_modal, ModalDamping(ratios))
    np.testing.assert_allclose(zeta, (0.0, *ratios))
    with pytest.raises(ModelError, match="13 elastic modes"):
        damping_ratios(paper_modal, ModalDamping((0.05, 0.02)))


def test_frf_needs_every_mode() -> None:
    modal = solve_modes(assemble(two_disks(1.0, 2.0, 100.0)), n_modes=1)
    with pytest.raises(ModelError, match="every mode"):
        frequency_response(modal, np.array([1.0]), "a")


# --- grid -------------------------------------------------------------------------------------


def test_frequency_grid() -> None:
    lin = frequency_grid(0.5, 500.0, 2000)
    assert lin[0] == 0.5 and lin[-1] == 500.0 and lin.size == 2000
    np.testing.assert_allclose(np.diff(lin), (500.0 - 0.5) / 1999)
    log = frequency_grid(1.0, 1000.0, 4, log=True)
    np.testing.assert_allclose(log, [1.0, 10.0, 100.0, 1000.0], rtol=1e-14)


@pytest.mark.parametrize(("fmin", "fmax", "points"), [(0.0, 10.0, 5), (10.0, 1.0, 5), (1, 2, 1)])
def test_frequency_grid_rejects(fmin: float, fmax: float, points: int) -> None:
    with pytest.raises(ModelError, match="fmin < fmax"):
        frequency_grid(fmin, fmax, points)


# --- review: unbounded receptance, undefined transmissibility, nodes --------------------------


def test_undamped_frf_at_a_natural_frequency_is_an_error_not_noise() -> None:
    """Without damping H → ∞ at ω = ωn; the modal sum used to return round-off noise (~1e13)."""
    modal = solve_modes(assemble(two_disks(1.0, 1.0, 0.5 * TWO_PI**2)))  # f_n = 1 Hz
    fn = float(modal.frequencies_hz[1])
    with pytest.raises(ModelError, match=r"unbounded at 1 Hz.*undamped natural frequency"):
        frequency_response(modal, np.array([0.5, fn]), "a", ModalDamping((0.0,)))
    damped = frequency_response(modal, np.array([fn]), "a", ModalDamping((0.05,)))
    assert np.all(np.isfinite(damped.receptance))


def test_frf_at_0_hz_of_a_free_driveline_is_an_error() -> None:
    """The rigid-body mode is never damped, so H(0) of a free driveline is unbounded, with or
    without dampers on the couplings (they act on relative motion only)."""
    for c in (0.0, 3.0):
        modal = solve_modes(assemble(two_disks(1.0, 2.0, 100.0, c)))
        with pytest.raises(ModelError, match=r"unbounded at 0 Hz.*free driveline"):
            frequency_response(modal, np.array([0.0, 1.0]), "a")


@pytest.mark.parametrize("bad", [[np.nan], [-1.0], [[1.0, 2.0]]])
def test_frf_frequencies_must_be_finite_and_non_negative(bad) -> None:
    modal = solve_modes(assemble(two_disks(1.0, 2.0, 100.0)))
    with pytest.raises(ModelError, match="finite values >= 0"):
        frequency_response(modal, np.array(bad), "a")


def test_transmissibility_to_a_dof_the_torque_does_not_reach_is_an_error() -> None:
    """Two separate parts (neutral gear): θ̇ of the other part is exactly 0, so TR against it
    is undefined; the DOFs of the other part still read exactly 0 against the excitation."""
    net = Network(
        "neutral",
        tuple(Inertia(n, 1.0) for n in "abcd"),
        (Shaft("s", "a", "b", 1.0), Shaft("t", "c", "d", 1.0)),
    )
    response = frequency_response(solve_modes(assemble(net)), np.array([0.5, 2.0]), "a")
    np.testing.assert_array_equal(response.transmissibility()[2:], 0.0)
    with pytest.raises(ModelError, match="relative to 'c' is undefined"):
        response.transmissibility("c")


def test_response_and_transmissibility_at_a_rigidly_geared_node() -> None:
    """θ_b = −(Ra/Rb)·θ_a for gear b folded into DOF a; TR relative to the excited node b is 1
    at b, and the other DOFs move against b, not against a (paper Eq 32)."""
    Ra, Rb = 0.025, 0.085
    net = Network(
        "geared",
        (Inertia("m", 0.05), Inertia("a", 2e-3), Inertia("b", 9e-3), Inertia("l", 1.2)),
        (
            Shaft("k1", "m", "a", 4000.0),
            GearMesh("g", "a", "b", Ra, Rb, None),
            Shaft("k2", "b", "l", 25_000.0),
        ),
    )
    system = assemble(net)
    assert "b" not in system.dofs
    response = frequency_response(solve_modes(system), np.array([3.0, 30.0, 300.0]), "b")
    H = response.receptance
    np.testing.assert_allclose(response.response(H, "b"), -(Ra / Rb) * H[system.index("a")])
    tr = response.transmissibility()
    np.testing.assert_allclose(response.response(tr, "b"), 1.0, rtol=1e-12)
    m = system.index("m")
    np.testing.assert_allclose(tr[m], H[m] / (-(Ra / Rb) * H[system.index("a")]), rtol=1e-12)


def test_interpolation_outside_the_grid_is_an_error(paper_modal) -> None:
    """np.interp would hold the end value; a value outside the grid is not known."""
    H = frequency_response(paper_modal, np.array([10.0, 20.0]), "f")
    assert H.at(H.receptance, "f", 15.0) == pytest.approx(H.receptance[0].mean())
    with pytest.raises(ModelError, match="cannot interpolate to 25 Hz"):
        H.at(H.receptance, "f", 25.0)


def test_peaks_of_a_curve_the_torque_does_not_reach() -> None:
    """|Y| = 0 everywhere (a DOF cut off by neutral) has no peak and raises no warning."""
    assert resonance_peaks(np.linspace(1.0, 10.0, 10), np.zeros(10)) == []
    # a zero next to a peak: log|Y| = −inf there, so the peak is left on its sample
    assert resonance_peaks(np.arange(5.0), np.array([1.0, 0.0, 3.0, 1.0, 0.5])) == [2.0]


@pytest.mark.parametrize(
    "damping",
    [ModalDamping((-0.05,)), ModalDamping((float("nan"),)), ModalDamping(()),
     RayleighDamping(-1.0, 0.0), RayleighDamping(0.0, float("inf"))],
)  # fmt: skip
def test_impossible_damping_is_a_model_error(paper_modal, damping) -> None:
    """A negative ratio made an unstable "damped" FRF and NaN spread through every result."""
    with pytest.raises(ModelError, match="must be finite and >= 0"):
        damping_ratios(paper_modal, damping)
