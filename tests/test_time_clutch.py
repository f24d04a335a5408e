"""The staged clutch in time against the describing-function fixed point (issue 13, item 5).

`clutch-sweep --amplitude` solves A = |δ_FRF(k_eq(A))| with the mean angle held at
δ_m = T⁻¹(T_mean) (analysis/clutch.py). Where the swing stays in one stage, or crosses stages
symmetrically, the simulation must agree to 5 %. Near a stage edge the cycle mean of T(δ) is no
longer T(δ_m): the mean angle drifts (the bias of the bias-plus-sinusoid describing function,
Gelb & Vander Velde 1968, ch. 5) and the fixed point at δ_m misses; evaluated at the simulated
mean angle it agrees again. Both are asserted, so the test fails if either explanation is wrong.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from drivetrain_cli.analysis import ModalDamping
from drivetrain_cli.analysis.clutch import self_consistent_amplitude
from drivetrain_cli.analysis.time import kernel
from drivetrain_cli.analysis.time.integrate import COMPILED, Excitation, simulate
from drivetrain_cli.analysis.time.metrics import harmonic_fit
from drivetrain_cli.analysis.time.model import build_time_model
from drivetrain_cli.config import load
from drivetrain_cli.model import GearMesh, assemble
from drivetrain_cli.model.clutch import ClutchCurve
from drivetrain_cli.model.variants import with_stiffness

GROUP, TORQUE, RPM = "clutch spring", 180.0, 1800.0  # the firing harmonic at 1800 rpm: 60 Hz
FAST = COMPILED if kernel.available() else "RK45"


@pytest.fixture(scope="module")
def setup():
    loaded = load("configs/paper_engine.yaml")
    net = loaded.network()
    net = replace(
        net,
        couplings=tuple(
            replace(c, backlash=0.0) if isinstance(c, GearMesh) else c for c in net.couplings
        ),
    )
    st = loaded.config.transmission.clutch.stages
    curve = ClutchCurve(
        np.array([s.stiffness for s in st]),
        np.array([s.end_angle for s in st[:-1]]),
        tuple(s.label for s in st),
    )
    return net, curve


def fixed_point(net, curve, mean_torque: float) -> float:
    points = self_consistent_amplitude(
        curve, mean_torque, TORQUE, 2 * RPM / 60, lambda k: assemble(with_stiffness(net, GROUP, k)),
        ("f", "h"), "f", ModalDamping((0.05,)),
    )  # fmt: skip
    (df,) = [p for p in points if p.method == "describing function" and p.stable]
    return df.amplitude


def simulated(net, curve, mean_torque: float) -> tuple[float, float]:
    """First-harmonic amplitude [rad] and mean [rad] of the clutch angle, steady part."""
    model = build_time_model(
        net, clutch=net.roles["clutch"], clutch_curve=curve,
        mean_clutch_angle=float(curve.angle(mean_torque)),
    )  # fmt: skip
    ex = Excitation("f", RPM, mean_torque, np.array([2.0]), np.array([TORQUE]), "v")
    h = simulate(model, ex, 1.5, 0.5, method=FAST, rtol=1e-7)
    d = model.D_s[0] @ h.theta[:, h.steady]
    fit = harmonic_fit(h.t[h.steady], d[None], np.array([2.0 * ex.speed]))
    return float(abs(fit[0, 0])), float(d.mean())


@pytest.mark.parametrize("mean_torque", [150.0, 10.0])
def test_fixed_point_matches_the_simulation(setup, mean_torque):
    net, curve = setup
    amplitude, _ = simulated(net, curve, mean_torque)
    assert amplitude == pytest.approx(fixed_point(net, curve, mean_torque), rel=0.05)


def test_near_a_stage_edge_the_mean_drifts_and_explains_the_miss(setup):
    net, curve = setup
    mean_torque = 40.0  # δ_m = 6.05°, just past the 6° edge of stage 3
    amplitude, mean = simulated(net, curve, mean_torque)
    at_dm = fixed_point(net, curve, mean_torque)
    assert abs(amplitude / at_dm - 1.0) > 0.15  # the fixed point at δ_m misses
    assert mean < float(curve.angle(mean_torque)) - np.radians(0.2)  # the mean drifted
    at_mean = fixed_point(net, curve, float(curve.torque(mean)))
    assert amplitude == pytest.approx(at_mean, rel=0.05)
