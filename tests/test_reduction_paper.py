"""The reducer against the paper's 6-DOF model (Eqs 20-28), typed in by hand from Tables 1-3,
and a rigidized coupling whose stiffness tends to infinity."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from drivetrain_cli.analysis import solve_modes
from drivetrain_cli.analysis.reduction import reduce_network
from drivetrain_cli.config import load
from drivetrain_cli.model import GearMesh, Inertia, Network, Shaft, assemble

PAPER = "configs/paper.yaml"

# Table 2 [kg·m²]
I_f, I_h, I_i, I_o, I_i3, I_i4 = 1.38e-1, 5.76e-3, 3.10e-3, 5.33e-3, 5.80e-4, 8.73e-4
I_o1, I_o2, I_o5, I_ri, I_or = 2.60e-3, 1.39e-3, 5.23e-4, 4.35e-4, 1.33e-3
I_d, I_jl, I_jr, I_t, I_v = 2.15e-2, 3.91e-3, 4.35e-3, 2.80e-1, 48.94
# Table 3 [m]
R_i1, R_i2, R_i3, R_i5, R_ir = 18.30e-3, 29.51e-3, 35.50e-3, 45.92e-3, 16.36e-3
R_ri, R_o1, R_o2, R_o3, R_o4 = 40.14e-3, 63.20e-3, 51.99e-3, 46.01e-3, 39.55e-3
R_i4, R_o5, R_or, R_od, R_d = 41.95e-3, 35.58e-3, 54.95e-3, 26.63e-3, 103.37e-3
# Table 1
k_i = k_jl = k_jr = k_v1 = k_v2 = 10_000.0  # N·m/rad
k_C = 1838.0  # N·m/rad
k_g = 2.7e8  # N/m


def paper_6dof() -> tuple[np.ndarray, np.ndarray]:
    """Eqs 21-28: M = diag[I_f, I_h, I_ie, I_ou, I_OG, I_VE2] and K of Eq 22 (DOFs f,h,i,o5,o,v)."""
    I_ie = (
        I_i
        + I_i3
        + (R_i1 / R_o1) ** 2 * I_o1
        + (R_i2 / R_o2) ** 2 * I_o2
        + (R_ir / R_ri) ** 2 * (I_ri + (R_ri / R_or) ** 2 * I_or)
    )  # Eq 23
    I_oe = I_o + (R_o4 / R_i4) ** 2 * I_i4  # Eq 24
    I_de = I_d + (I_jl + I_jr) / 2  # Eq 25
    I_ve = I_t + I_v + (I_jl + I_jr) / 2  # Eq 26
    n2 = (R_od / R_d) ** 2
    I_OG, I_VE2 = I_oe + n2 * I_de, n2 * I_ve  # Eq 27
    k_eq = k_jl * k_v1 / (k_jl + k_v1) + k_jr * k_v2 / (k_jr + k_v2)  # Eq 28a
    k_VE2 = n2 * k_eq  # Eq 28b
    M = np.diag([I_f, I_h, I_ie, I_o5, I_OG, I_VE2])
    K = np.array(
        [
            [k_C, -k_C, 0, 0, 0, 0],
            [-k_C, k_C + k_i, -k_i, 0, 0, 0],
            [0, -k_i, k_i + k_g * (R_i5**2 + R_i3**2), k_g * R_i5 * R_o5, k_g * R_i3 * R_o3, 0],
            [0, 0, k_g * R_i5 * R_o5, k_g * R_o5**2, 0, 0],
            [0, 0, k_g * R_i3 * R_o3, 0, k_g * R_o3**2 + k_VE2, -k_VE2],
            [0, 0, 0, 0, -k_VE2, k_VE2],
        ]
    )
    return M, K


@pytest.fixture(scope="module")
def reduction():
    return reduce_network(load(PAPER).network())


def test_reduced_matrices_equal_eqs_20_to_28(reduction) -> None:
    M, K = paper_6dof()
    assert reduction.reduced.dofs == ("f", "h", "i", "o5", "o", "v")
    np.testing.assert_allclose(reduction.reduced.M, M, rtol=1e-13, atol=0)
    np.testing.assert_allclose(reduction.reduced.K, K, rtol=1e-13, atol=1e-9)


def test_vehicle_is_referred_to_the_output_shaft(reduction) -> None:
    expected = [1, 1, 1, 1, 1, -R_od / R_d]  # θ_v = -(R_od/R_d)·θ'_v (Eqs 27b, 28b)
    np.testing.assert_allclose(reduction.scale, expected, rtol=1e-14)


def test_table4_six_dof_column(reduction) -> None:
    f = solve_modes(reduction.reduced).frequencies_hz
    assert f[0] == 0.0
    # Table 4 prints 7.6, 60.6, 273; the eigen-solution gives 7.6093, 60.6026, 272.806
    np.testing.assert_allclose(f[1:4], [7.60930, 60.60265, 272.80604], rtol=2e-6)
    assert [f"{f[1]:.1f}", f"{f[2]:.1f}", f"{f[3]:.0f}"] == ["7.6", "60.6", "273"]


def _chain(mesh_stiffness: float | None) -> Network:
    """a -k1- b =mesh= c -k2- d: the mesh is the coupling the reducer makes rigid."""
    return Network(
        "chain",
        (Inertia("a", 0.2), Inertia("b", 0.01), Inertia("c", 0.03), Inertia("d", 1.5)),
        (
            Shaft("k1", "a", "b", 2000.0),
            GearMesh("mesh", "b", "c", 0.03, 0.06, mesh_stiffness),
            Shaft("k2", "c", "d", 5000.0),
        ),
        {"engine": "a"},
    )


def test_rigidized_mesh_tends_to_the_reduced_model() -> None:
    reduced = reduce_network(_chain(1e8), keep=["a", "b", "d"]).reduced
    target = solve_modes(reduced).frequencies_hz[1:]
    rigid = solve_modes(assemble(_chain(None))).frequencies_hz[1:]
    np.testing.assert_allclose(target, rigid, rtol=1e-12)
    errors = []
    for kg in (1e6, 1e8, 1e10, 1e12):
        full = solve_modes(assemble(_chain(kg))).frequencies_hz[1:3]
        errors.append(np.max(np.abs(full - target) / target))
    assert all(b < a for a, b in itertools.pairwise(errors))
    assert errors[-1] < 1e-6
