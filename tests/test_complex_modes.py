"""Complex (state-space) modes and the damped FRF as their modal sum (Ewins 2000, §2.7),
against closed forms and the direct solve of (K − ω²M + iωC)·θ = T (hypothesis)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from test_properties import Case, networks

from drivetrain_cli.analysis import frequency_response, solve_modes
from drivetrain_cli.analysis.complex_modes import damped_modes
from drivetrain_cli.analysis.damping import ModalDamping, RayleighDamping
from drivetrain_cli.analysis.frf import direct_response
from drivetrain_cli.config import load
from drivetrain_cli.errors import ModelError
from drivetrain_cli.model import GearMesh, Inertia, Network, Shaft, assemble

TWO_PI = 2.0 * np.pi


def test_two_disks_with_a_dashpot_have_the_closed_form_damped_mode() -> None:
    """Relative motion of two disks: J = J1·J2/(J1 + J2), ωn = √(k/J), ζ = c/(2√(k·J)),
    ωd = ωn·√(1 − ζ²) (Ewins Eq 2.83)."""
    J1, J2, k, c = 0.05, 0.02, 900.0, 0.8
    net = Network("two", (Inertia("a", J1), Inertia("b", J2)), (Shaft("k", "a", "b", k, c),))
    modes = damped_modes(solve_modes(assemble(net)))
    J = J1 * J2 / (J1 + J2)
    wn, zeta = np.sqrt(k / J), c / (2.0 * np.sqrt(k * J))
    assert modes.natural_hz == pytest.approx([wn / TWO_PI], rel=1e-12)
    assert modes.ratios == pytest.approx([zeta], rel=1e-12)
    assert modes.damped_hz == pytest.approx([wn * np.sqrt(1 - zeta**2) / TWO_PI], rel=1e-12)


def test_overdamped_mode_gives_two_real_roots() -> None:
    """ζ > 1: λ = ωn·(−ζ ± √(ζ² − 1)), two non-oscillating roots, ζ reported as 1, ωd = 0."""
    J1, J2, k = 0.05, 0.02, 900.0
    J = J1 * J2 / (J1 + J2)
    c = 3.0 * 2.0 * np.sqrt(k * J)
    net = Network("two", (Inertia("a", J1), Inertia("b", J2)), (Shaft("k", "a", "b", k, c),))
    modes = damped_modes(solve_modes(assemble(net)))
    wn = np.sqrt(k / J)
    roots = wn * (-3.0 + np.array([1.0, -1.0]) * np.sqrt(8.0))
    np.testing.assert_allclose(modes.eigenvalues.real, roots, rtol=1e-10)
    np.testing.assert_array_equal(modes.damped_hz, 0.0)
    np.testing.assert_array_equal(modes.ratios, 1.0)


def test_proportional_damping_gives_the_modal_ratios() -> None:
    """Without dampers, 5 % modal damping: every complex mode has ζ = 0.05 and ωn the undamped."""
    undamped = with_dampers(load("configs/rwd_propshaft.yaml").network(), [0.0])
    modal = solve_modes(assemble(undamped))
    assert not modal.system.has_dampers
    modes = damped_modes(modal, ModalDamping((0.05,)))
    np.testing.assert_allclose(modes.ratios, 0.05, rtol=1e-9)
    np.testing.assert_allclose(modes.natural_hz, modal.frequencies_hz[modal.n_rigid :], rtol=1e-9)


def with_dampers(network: Network, values: list[float]) -> Network:
    couplings = []
    for k, c in enumerate(network.couplings):
        if isinstance(c, Shaft | GearMesh) and getattr(c, "stiffness", None) is not None:
            scale = 1.0 if isinstance(c, Shaft) else 1e5  # N·s/m on a mesh
            c = replace(c, damping=values[k % len(values)] * scale)
        couplings.append(c)
    return replace(network, couplings=tuple(couplings))


@settings(max_examples=60, deadline=None)
@given(
    networks(),
    st.lists(st.floats(0.0, 20.0), min_size=1, max_size=4),
    st.sampled_from([ModalDamping((0.0,)), ModalDamping((0.05,)), RayleighDamping(0.0, 1e-5)]),
)
@example(  # stiff meshes on light wheels: the direct reference is 1e-7 off at 0.3 Hz
    Case(
        Network(
            "stiff",
            (Inertia("p0n0", 0.001), Inertia("p0n1", 0.001)),
            (
                GearMesh("t0.1", "p0n0", "p0n1", 0.03162277660168379, 0.023713737056616554, 1e7),
                GearMesh("x0.0", "p0n0", "p0n1", 0.05623413251903491, 0.04216965034285823, 1e9),
            ),
        ),
        1,
    ),
    [0.0],
    ModalDamping((0.0,)),
)
def test_complex_modal_sum_equals_the_direct_solve(case: Case, dampers, damping) -> None:
    net = with_dampers(case.network, dampers)
    s = assemble(net)
    modal = solve_modes(s)
    f = np.geomspace(0.3, 3000.0, 60)
    for excite in (s.dofs[0], s.dofs[-1]):
        try:
            expected = direct_response(modal, f, excite, damping)
        except ModelError:  # an undamped mode on the grid: both must refuse
            with pytest.raises(ModelError, match=r"unbounded|singular"):
                frequency_response(modal, f, excite, damping)
            continue
        H = frequency_response(modal, f, excite, damping).receptance
        # per frequency, relative to the largest response: the direct reference itself loses
        # ~ε·cond(K − ω²M) ≈ ε·λ_max/ω² near the rigid-body singularity at low frequency (the
        # backward-stable solve's forward error, Higham 2002, Accuracy and Stability of
        # Numerical Algorithms, §7.1; stiff meshes on light wheels: 1e-7 at 0.3 Hz), so that
        # much more, and no more, is allowed there
        scale = np.abs(expected).max(axis=0)
        w = 2.0 * np.pi * f
        conditioning = 10.0 * np.finfo(float).eps * modal.omega.max() ** 2 / w**2
        error = np.abs(H - expected).max(axis=0) / scale
        assert np.all(error <= 1e-7 + conditioning), (error, conditioning)


def test_damped_paper_variant_equals_the_direct_solve() -> None:
    """The rwd_propshaft driveline with a damper on every shaft: modal sum = direct solve."""
    net = with_dampers(load("configs/rwd_propshaft.yaml").network(), [0.5, 2.0, 0.0])
    modal = solve_modes(assemble(net))
    f = np.geomspace(0.5, 2000.0, 200)
    H = frequency_response(modal, f, modal.system.dofs[0])
    assert H.method == "complex modal superposition"
    expected = direct_response(modal, f, modal.system.dofs[0])
    np.testing.assert_allclose(H.receptance, expected, rtol=1e-9, atol=1e-13)


def test_each_damped_mode_names_the_undamped_mode_it_is_made_of() -> None:
    """Proportional damping leaves the modes real: damped mode k is undamped mode r + k, wholly
    (share 1); the rigid mode is not a damped mode (it carries no damping)."""
    undamped = with_dampers(load("configs/rwd_propshaft.yaml").network(), [0.0])
    modal = solve_modes(assemble(undamped))
    modes = damped_modes(modal, ModalDamping((0.05,)))
    r = modal.n_rigid
    np.testing.assert_array_equal(modes.undamped, np.arange(r, modal.system.size))
    np.testing.assert_allclose(modes.shares, 1.0, atol=1e-12)


def test_the_pairing_follows_the_shape_not_the_order() -> None:
    """A heavily damped low mode whose |λ| passes a lightly damped higher one: sorted by |λ|,
    each damped mode still names the undamped mode whose shape it has."""
    # a-b stiff with a heavy damper, c-d soft and undamped, joined by a soft link: the a-b mode
    # is overdamped, and its two real roots straddle the undamped modes below and above it
    J, k1, k2 = 0.01, 4.0e4, 1.0e4
    c1 = 1.9 * 2.0 * np.sqrt(k1 * J / 2.0)  # overdamped: two real roots, one below ω2
    net = Network(
        "split",
        tuple(Inertia(n, J) for n in "abcd"),
        (Shaft("k1", "a", "b", k1, c1), Shaft("link", "b", "c", 1.0), Shaft("k2", "c", "d", k2)),
    )
    modal = solve_modes(assemble(net))
    modes = damped_modes(modal)
    stiff = int(np.argmax(np.abs(modal.shapes[0, :] - modal.shapes[1, :])))  # a-b mode
    real = modes.damped_hz == 0.0
    assert real.sum() == 2  # the overdamped a-b mode's two roots
    np.testing.assert_array_equal(modes.undamped[real], stiff)
    assert modes.natural_hz[real].min() < modal.frequencies_hz[stiff] < modes.natural_hz[real].max()
