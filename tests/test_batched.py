"""Batched variant solver (analysis/batched.py) against one modal solution per variant."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from drivetrain_cli.analysis.batched import (
    _compose,
    grid_values,
    linearise,
    loop_variants,
    solve_variants,
)
from drivetrain_cli.config import load
from drivetrain_cli.config.paths import numeric_fields, with_values
from drivetrain_cli.errors import ModelError
from drivetrain_cli.model import Inertia, Network, Shaft, assemble
from drivetrain_cli.studies.variant import solver

PAPER = "configs/paper.yaml"
RWD = "configs/rwd_propshaft.yaml"


def builder(path: str, reduced: bool = False, dmf: bool = False):
    loaded = load(path)
    solve = solver(loaded, reduced)

    def build(values):
        config = with_values(loaded.config, values)
        return solve(dataclasses.replace(loaded, config=config).network(dmf=dmf))

    return loaded, build, build({})


CASES = [
    (PAPER, True, "transmission.clutch.stiffness", "spring"),
    (PAPER, True, "transmission.vehicle.inertia", "inertia"),
    (PAPER, True, "transmission.axles.left.shaft_stiffness", "rebuild"),  # series in reduction
    (PAPER, False, "transmission.axles.left.shaft_stiffness", "spring"),
    (PAPER, False, "transmission.gears.3.input_inertia", "inertia"),  # welded: through T
    (PAPER, False, "transmission.gears.3.input_radius", "rebuild"),  # changes d and T
    (PAPER, False, "transmission.mesh_stiffness", "spring"),  # several meshes at once
    (RWD, False, "network.couplings.clutch.stiffness", "spring"),
    (RWD, False, "network.inertias.m3.inertia", "inertia"),  # behind a rigid mesh
    (RWD, False, "network.couplings.headset.radii.0", "rebuild"),
]


@pytest.mark.parametrize(("config", "reduced", "path", "how"), CASES)
def test_batched_matches_loop(config: str, reduced: bool, path: str, how: str) -> None:
    loaded, build, base = builder(config, reduced)
    p0 = numeric_fields(loaded.config)[path]
    param = linearise(build, base, path, p0, (0.4 * p0, 2.5 * p0))
    assert param.how == how
    values = np.linspace(0.4 * p0, 2.5 * p0, 23)[:, None]
    batched = solve_variants(base, [param], values, track=False, build=build)
    reference = loop_variants(build, [path], values)
    np.testing.assert_allclose(batched.frequencies_hz, reference, rtol=1e-9, atol=0.0)
    assert batched.rebuilt == ((path,) if how == "rebuild" else ())


def test_two_parameters_one_changing_mass() -> None:
    loaded, build, base = builder(RWD)
    fields = numeric_fields(loaded.config)
    names = ["network.couplings.clutch.stiffness", "network.inertias.f.inertia"]
    params = [
        linearise(build, base, n, fields[n], (0.5 * fields[n], 2.0 * fields[n])) for n in names
    ]
    values, _ = grid_values([np.linspace(300, 4000, 6), np.linspace(0.05, 0.3, 5)])
    batched = solve_variants(base, params, values, track=False)
    np.testing.assert_allclose(
        batched.frequencies_hz, loop_variants(build, names, values), rtol=1e-9, atol=0.0
    )


def crossing_network(k_a: float) -> Network:
    """Two light disks on a heavy hub: their modes ≈ √(k/J) barely couple and cross."""
    return Network(
        "crossing",
        (Inertia("hub", 1e3), Inertia("a", 1.0), Inertia("b", 1.0)),
        (Shaft("spring a", "hub", "a", k_a), Shaft("spring b", "hub", "b", 1e4)),
    )


@pytest.mark.parametrize("chunk", [None, 1, 7])
def test_tracking_follows_crossing_modes(chunk: int | None) -> None:
    """Also across chunk boundaries: chunk=1 leaves all the tracking to the stitching."""

    def build(values):
        return assemble(crossing_network(values.get("k_a", 4e3)))

    base = build({})
    param = linearise(build, base, "k_a", 4e3, (2e3, 3e4))
    k = np.linspace(4e3, 2.5e4, 200)
    tracked = solve_variants(base, [param], k[:, None], track=True, chunk=chunk).frequencies_hz
    ordered = solve_variants(base, [param], k[:, None], track=False).frequencies_hz
    mode_a = tracked[:, 1]  # lowest elastic mode at the first variant: disk a
    np.testing.assert_allclose(mode_a, np.sqrt(k * (1 + 1e-3)) / (2 * np.pi), rtol=1e-3)
    assert np.all(np.diff(mode_a) > 0.0)
    assert np.ptp(tracked[:, 2]) < 1e-3 * tracked[0, 2]  # disk b stays where it was
    assert not np.allclose(ordered[:, 1], mode_a)  # sorting alone would swap branches
    np.testing.assert_allclose(np.sort(tracked, axis=1), ordered, rtol=1e-12)


def test_chunks_do_not_change_results() -> None:
    _, build, base = builder(PAPER, reduced=True)
    path = "transmission.clutch.stiffness"
    param = linearise(build, base, path, 1838.0, (100.0, 1e5))
    values = np.geomspace(100.0, 1e5, 101)[:, None]
    whole = solve_variants(base, [param], values, track=True)
    parts = solve_variants(base, [param], values, track=True, chunk=7)
    np.testing.assert_allclose(parts.frequencies_hz, whole.frequencies_hz, rtol=1e-13)


def test_parameter_without_effect_is_refused() -> None:
    _, build, base = builder(PAPER)  # no --dmf: the DMF spring is not in the model
    with pytest.raises(ModelError, match="does not change"):
        linearise(build, base, "dmf.stiffness", 562.1, (300.0, 900.0))


def test_grid_order_restores_the_grid() -> None:
    x, y = np.arange(4.0), 10.0 * np.arange(5.0)
    values, order = grid_values([x, y])
    steps = np.abs(np.diff(values, axis=0))
    assert np.all((steps[:, 0] == 0) ^ (steps[:, 1] == 0))  # snake: one axis moves at a time
    X, Y = np.meshgrid(x, y, indexing="ij")
    np.testing.assert_array_equal(values[order, 0].reshape(4, 5), X)
    np.testing.assert_array_equal(values[order, 1].reshape(4, 5), Y)


@settings(max_examples=40, deadline=None)
@given(st.integers(1, 40), st.integers(1, 6), st.integers(0, 10_000))
def test_prefix_composition_matches_loop(c: int, m: int, seed: int) -> None:
    rng = np.random.default_rng(seed)
    assign = np.array([rng.permutation(m) for _ in range(c)])
    first = rng.permutation(m)
    expected, idx = [], first
    for k in range(c):
        idx = assign[k][idx]
        expected.append(idx)
    np.testing.assert_array_equal(_compose(first, assign), np.array(expected))


def full_mac_tracking(base, param, values: np.ndarray) -> np.ndarray:
    """The reference: eigh of every variant and a MAC with its predecessor at every step."""
    from drivetrain_cli.analysis.mac import pair_modes

    Linv = np.linalg.inv(np.linalg.cholesky(base.M))
    r = len(base.components())
    out, prev, order = [], None, None
    for v in values[:, 0]:
        A = Linv @ (base.K + (v - param.base) * param.dK) @ Linv.T
        lam, Y = np.linalg.eigh(0.5 * (A + A.T))
        Y = Y[:, r:]
        if prev is None:
            order = np.arange(Y.shape[1])
        else:
            mac = (prev.T @ Y) ** 2
            step = np.array([c for _, c in pair_modes(mac)])
            order = step[order]
        prev = Y
        f = np.sqrt(np.clip(lam[r:][order], 0.0, None)) / (2 * np.pi)
        out.append(np.concatenate([np.zeros(r), f]))
    return np.array(out)


@pytest.mark.parametrize("case", ["crossing", "paper reduced", "coarse crossing"])
def test_mac_only_where_modes_can_swap_equals_mac_at_every_step(case: str) -> None:
    """The batched tracking takes shapes only across steps where two branches can meet (Weyl's
    bound); it must pair every mode as a MAC at every step does, crossings included."""
    if case == "paper reduced":
        _, build, base = builder(PAPER, reduced=True)
        param = linearise(build, base, "transmission.clutch.stiffness", 1838.0, (500.0, 2e3))
        values = np.linspace(500.0, 2000.0, 300)[:, None]
    else:

        def build(values):
            return assemble(crossing_network(values.get("k_a", 4e3)))

        base = build({})
        param = linearise(build, base, "k_a", 4e3, (2e3, 3e4))
        values = np.linspace(4e3, 2.5e4, 200 if case == "crossing" else 9)[:, None]
    tracked = solve_variants(base, [param], values, track=True).frequencies_hz
    np.testing.assert_allclose(tracked, full_mac_tracking(base, param, values), rtol=1e-10)
