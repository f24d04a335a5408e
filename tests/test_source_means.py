"""`simulate` applies each motor source's mean torque at the motor's own DOF, with the road load
that balances them all (tests/configs/e_axle_two_motors.yaml: two motors on an e-axle whose
backlash sits in the power path). Before, only the scenario's mean torque at the engine role
was applied (0 here): both meshes flew free and every half-shaft carried no mean torque."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import drivetrain_cli as dt
from drivetrain_cli.analysis.time import kernel
from drivetrain_cli.analysis.time.integrate import COMPILED, mean_forces, simulate
from drivetrain_cli.analysis.time.metrics import harmonic_fit, wheel_rattle
from drivetrain_cli.config.simulate import Scenario
from drivetrain_cli.errors import ConfigError
from drivetrain_cli.studies.simulate import excitation, time_model

CONFIG = Path(__file__).parent / "configs" / "e_axle_two_motors.yaml"
RPM = 1681.0
FAST = COMPILED if kernel.available() else "DOP853"
#: statics of the gear train: the intermediate shaft carries the rotor's 150 N·m times 41/17
#: plus the second machine's 50 N·m; the half-shafts together that times 69/23
INTERMEDIATE = 150.0 * 41.0 / 17.0 + 50.0
HALF_SHAFTS = INTERMEDIATE * 69.0 / 23.0


def test_each_motor_mean_acts_at_its_dof_and_the_gear_train_carries_it() -> None:
    d = dt.load(CONFIG)
    names = ["intermediate shaft", "left half-shaft", "right half-shaft"]
    run = d.simulate(rpm=RPM, duration=0.2, response_coupling=names).to_dict()
    mean = {t["coupling"]: t["mean"] for t in run["coupling_torque"]}
    assert abs(mean["intermediate shaft"]) == pytest.approx(INTERMEDIATE, rel=1e-4)
    assert mean["left half-shaft"] + mean["right half-shaft"] == pytest.approx(HALF_SHAFTS, 1e-4)
    for wheel in run["wheels"]:  # both meshes stay on their drive flanks: the linear limit
        assert wheel["contact_fraction"] == pytest.approx(1.0, abs=1e-12)
        assert wheel["impacts_per_s"] + wheel["coast_impacts_per_s"] == 0.0


def test_the_mean_force_is_each_source_at_its_dof_plus_the_road_load() -> None:
    """F = 150·s_rotor − 50·s_g1 (g1 counter-rotates: a driving torque acts along its rotation)
    + the road load at v, which takes the power of both: φᵀF = 0 on the rigid-body mode."""
    d = dt.load(CONFIG)
    model, _ = time_model(d.loaded, Scenario())
    ex = excitation(d.loaded, model, Scenario(), RPM)
    assert dict(ex.means) == {"rotor": 150.0, "g1": -50.0}
    F = mean_forces(model, ex)
    dofs = model.system.dofs
    assert F[dofs.index("rotor")] == 150.0 and F[dofs.index("g1")] == -50.0
    ratio = model.ratio  # the rigid-body speed ratios to the rotor
    assert F @ ratio == pytest.approx(0.0, abs=1e-9 * 150.0)
    assert F[dofs.index("v")] == pytest.approx(-(150.0 - 50.0 * ratio[dofs.index("g1")])
                                               / ratio[dofs.index("v")], rel=1e-12)  # fmt: skip


@pytest.mark.parametrize("order", [24.0, 12.0 * 17.0 / 41.0])
def test_linear_limit_with_the_means_applied_equals_orders(order: float) -> None:
    """Under both mean torques no mesh separates, and the steady response to every source's
    ripple equals `orders`' superposition at every DOF (the linear steady state about the
    static state of the means)."""
    d = dt.load(CONFIG)
    model, _ = time_model(d.loaded, Scenario())
    ex = excitation(d.loaded, model, Scenario(), RPM)
    period = 41 * 60.0 / RPM  # orders 24 and 12·17/41 of the rotor repeat every 41 turns
    h = simulate(model, ex, 3 * period, period, method=FAST, rtol=1e-9)
    for w in wheel_rattle(h):
        assert w.contact_fraction == 1.0
    keep = h.steady
    omegas = np.unique(np.round(ex.orders, 12)) * ex.speed
    fit = harmonic_fit(h.t[keep], h.theta[:, keep], omegas)
    j = int(np.argmin(np.abs(omegas - order * ex.speed)))
    simulated = np.abs(fit[:, j]) * (order * ex.speed) ** 2
    result = d.orders(order, (RPM, RPM + 100.0), points=2).variants[0]
    expected = np.array([result.magnitude[dof][0] for dof in model.system.dofs])
    np.testing.assert_allclose(simulated, expected, rtol=2e-3, atol=1e-4 * expected.max())


def test_a_mean_given_twice_at_the_engine_role_is_refused() -> None:
    d = dt.load(CONFIG)
    scenario = Scenario(mean_torque=150.0)
    model, _ = time_model(d.loaded, scenario)
    with pytest.raises(ConfigError, match=r"given twice.*'main machine'"):
        excitation(d.loaded, model, scenario, RPM)


def test_the_means_follow_the_topology_not_names_or_order(tmp_path: Path) -> None:
    """Every DOF renamed and the inertias declared in reverse: the same signed means at the
    renamed DOFs (the sign is g1's rigid-body rotation against the rotor's, from the meshes)."""
    import yaml

    data = yaml.safe_load(CONFIG.read_text())
    net = data["network"]
    new = {i["name"]: "X" + i["name"] for i in net["inertias"]}
    for i in net["inertias"]:
        i["name"] = new[i["name"]]
    net["inertias"].reverse()
    for c in net["couplings"]:
        c["between"] = [new[n] for n in c["between"]]
    net["roles"] = {k: new[v] for k, v in net["roles"].items()}
    for source in data["sources"]:
        source["dof"] = new[source["dof"]]
    path = tmp_path / "renamed.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False, allow_unicode=True))
    d = dt.load(path)
    model, _ = time_model(d.loaded, Scenario())
    ex = excitation(d.loaded, model, Scenario(), RPM)
    assert dict(ex.means) == {"Xrotor": 150.0, "Xg1": -50.0}
    names = ["left half-shaft", "right half-shaft"]
    run = d.simulate(rpm=RPM, duration=0.2, response_coupling=names).to_dict()
    base = dt.load(CONFIG).simulate(rpm=RPM, duration=0.2, response_coupling=names).to_dict()
    for a, b in zip(run["coupling_torque"], base["coupling_torque"], strict=True):
        assert a["mean"] == pytest.approx(b["mean"], rel=1e-6)
