"""Convergence: halving the tolerance changes the rattle metrics by less than stated amounts.

Impact counts are cycle statistics of a chaotic-looking motion, not exact numbers: over the 30
firing cycles of the steady part they are converged to 10 %, the impact speeds to 5 %, the mesh
force scatter to 3 % and the time fractions to 0.05 (measured spreads: 6.6 %, 3 %, 1.5 %, 0.03).
"""

from __future__ import annotations

import numpy as np
import pytest

from drivetrain_cli.analysis.time import kernel
from drivetrain_cli.analysis.time.integrate import COMPILED, Excitation, simulate
from drivetrain_cli.analysis.time.metrics import wheel_rattle
from drivetrain_cli.analysis.time.model import build_time_model
from drivetrain_cli.config import load

pytestmark = pytest.mark.skipif(not kernel.available(), reason="needs numba (scipy: minutes)")


def test_halving_the_tolerance_keeps_the_metrics():
    loaded = load("configs/paper_engine.yaml")
    drag = {k: (v, 0.0) for k, v in loaded.config.rattle.drag_torques.items()}
    model = build_time_model(loaded.network(), drag=drag)
    ex = Excitation("f", 1800.0, 150.0, np.array([2.0, 4.0]), np.array([180.0, 40.0]), "v")
    coarse, fine = (
        wheel_rattle(simulate(model, ex, 0.6, 0.1, method=COMPILED, rtol=rtol))
        for rtol in (1e-6, 5e-7)
    )
    for a, b in zip(coarse, fine, strict=True):
        rate_a = a.impacts_per_s + a.coast_impacts_per_s
        rate_b = b.impacts_per_s + b.coast_impacts_per_s
        assert rate_a == pytest.approx(rate_b, rel=0.10, abs=1.0), a.mesh
        assert a.impact_velocity_rms == pytest.approx(b.impact_velocity_rms, rel=0.05), a.mesh
        assert a.mesh_force_std == pytest.approx(b.mesh_force_std, rel=0.03), a.mesh
        assert a.contact_fraction == pytest.approx(b.contact_fraction, abs=0.05), a.mesh
        assert a.free_fraction == pytest.approx(b.free_fraction, abs=0.05), a.mesh
