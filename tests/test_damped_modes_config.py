"""The damped-modes table carries the config's modal damping, as the FRF does (issue 18, item 7).

Before: with ``damping: modal: 0.03`` and a damper on the clutch, modes the damper barely
reaches showed ζ ~ 1e-7 while the FRF used 3 %. The damped modes are now the roots of
M·θ̈ + C·θ̇ + K·θ = 0 with C = the dampers' C + M·Φ·diag(2ζω)·Φᵀ·M (the FRF's total damping;
Clough & Penzien 1993, ch. 12), checked against a direct eigen-solution of that quadratic
problem in first-order form (Tisseur & Meerbergen 2001, §3.4) on a driveline not the paper's.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.linalg import eig

import drivetrain_cli as dt
from drivetrain_cli.analysis.damping import damping_ratios, modal_damping_matrix

CONFIG = Path(__file__).parent / "configs" / "staged_first_gear.yaml"
ZETA = 0.03  # the config's damping: modal


@pytest.fixture(scope="module")
def modal():
    return dt.load(CONFIG).modes()


def test_the_config_has_dampers_and_modal_damping(modal) -> None:
    assert modal.system.has_dampers
    assert dt.load(CONFIG).damping.ratios == (ZETA,)


def test_damped_modes_are_the_roots_with_the_frfs_total_damping(modal) -> None:
    system = modal.system
    C = system.C + modal_damping_matrix(modal, damping_ratios(modal, modal.damping))
    n = system.size
    Minv = np.linalg.inv(system.M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ system.K, -Minv @ C]])
    lam = eig(A, right=False)
    lam = lam[lam.imag > 1e-6 * np.abs(lam).max()]
    lam = lam[np.argsort(np.abs(lam))]
    table = modal.damped
    natural = np.asarray(table["natural frequency [Hz]"])
    ratios = np.asarray(table["damping ratio [-]"])
    np.testing.assert_allclose(natural, np.abs(lam) / (2 * np.pi), rtol=1e-8)
    np.testing.assert_allclose(ratios, -lam.real / np.abs(lam), rtol=1e-6, atol=1e-9)


def test_modes_the_damper_misses_carry_the_modal_ratio(modal) -> None:
    """A mode with (almost) no relative motion across the clutch damper has ζ = 3 % (it was
    ~1e-7); every elastic mode has at least the modal ratio, the damper only adds."""
    table = modal.damped
    ratios = np.asarray(table["damping ratio [-]"])
    undamped = np.asarray(table["undamped mode"])
    clutch = modal.system.springs[[s.name for s in modal.system.springs].index("clutch")]
    across = np.abs(clutch.deflection @ modal.shapes) * modal.omega  # damper power per mode
    missed = across[undamped] < 1e-3 * across.max()
    assert missed.sum() >= 2
    np.testing.assert_allclose(ratios[missed], ZETA, rtol=1e-3)
    assert np.all(ratios >= ZETA * (1 - 1e-9))
    assert ratios.max() > 1.5 * ZETA  # and the damper is still in it


def test_the_table_title_names_the_modal_damping(modal) -> None:
    more = modal.table().more
    assert more and "3 % modal damping" in more[0].title
