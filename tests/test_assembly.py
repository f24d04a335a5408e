"""Assembly of M and K: the paper's Eqs (2)-(19), typed in by hand from Tables 1-3.

The expected matrices below use only the table values and the equations, never the build or
assembly code, so that a wrong sign, a missing term or a misplaced DOF fails the test.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from drivetrain_cli.config import load
from drivetrain_cli.errors import ModelError
from drivetrain_cli.model import GearMesh, Inertia, Network, Shaft, Weld, assemble

PAPER = Path(__file__).resolve().parents[1] / "configs" / "paper.yaml"

# Table 1: stiffnesses [N·m/rad], mesh stiffnesses [N/m]
k_i, k_jl, k_jr, k_v1, k_v2, k_C = 10_000.0, 10_000.0, 10_000.0, 10_000.0, 10_000.0, 1838.0
k_g, k_d = 2.7e8, 2.7e8
# Table 2: inertias [kg·m²]
I_f, I_h, I_i, I_o = 1.38e-1, 5.76e-3, 3.10e-3, 5.33e-3
I_i3, I_i4, I_o1, I_o2 = 5.80e-4, 8.73e-4, 2.60e-3, 1.39e-3
I_o5, I_ri, I_or, I_d = 5.23e-4, 4.35e-4, 1.33e-3, 2.15e-2
I_jl, I_jr, I_t, I_v = 3.91e-3, 4.35e-3, 2.80e-1, 48.94
# Table 3: radii [m]
mm = 1e-3
R_i1, R_i2, R_i3, R_i4, R_i5 = 18.30 * mm, 29.51 * mm, 35.50 * mm, 41.95 * mm, 45.92 * mm
R_ir, R_ri, R_o1, R_o2 = 16.36 * mm, 40.14 * mm, 63.20 * mm, 51.99 * mm
R_o3, R_o4, R_o5, R_or = 46.01 * mm, 39.55 * mm, 35.58 * mm, 54.95 * mm
R_od, R_d = 26.63 * mm, 103.37 * mm

# Eq (2): the DOF order
EQ2_DOFS = ("f", "h", "i", "o", "o1", "o2", "o5", "ri", "or", "i4", "d", "jl", "jr", "v")


def paper_M() -> np.ndarray:
    """Eq (3)."""
    return np.diag(
        [I_f, I_h, I_i + I_i3, I_o, I_o1, I_o2, I_o5, I_ri, I_or, I_i4, I_d, I_jl, I_jr, I_v + I_t]
    )


def paper_K() -> np.ndarray:
    """Eqs (4)-(19), 1-based indices as printed."""
    K = np.zeros((15, 15))  # row/column 0 unused
    K[1, 1] = k_C  # (5a)
    K[2, 2] = k_C + k_i  # (5b)
    K[3, 3] = k_i + k_g * (R_i1**2 + R_i2**2 + R_i3**2 + R_i5**2 + R_ir**2)  # (6)
    K[4, 4] = k_g * (R_o3**2 + R_o4**2) + k_d * R_od**2  # (7)
    K[5, 5] = k_g * R_o1**2  # (8a)
    K[6, 6] = k_g * R_o2**2  # (8b)
    K[7, 7] = k_g * R_o5**2  # (9a)
    K[8, 8] = 2 * k_g * R_ri**2  # (9b)
    K[9, 9] = k_g * R_or**2  # (10a)
    K[10, 10] = k_g * R_i4**2  # (10b)
    K[11, 11] = k_d * R_d**2 + k_jl + k_jr  # (11a)
    K[12, 12] = k_jl + k_v1  # (11b)
    K[13, 13] = k_jr + k_v2  # (12a)
    K[14, 14] = k_v1 + k_v2  # (12b)
    off = {
        (1, 2): -k_C,  # (13a)
        (2, 3): -k_i,  # (13b)
        (3, 4): k_g * R_i3 * R_o3,  # (14a)
        (3, 5): k_g * R_i1 * R_o1,  # (14b)
        (3, 6): k_g * R_i2 * R_o2,  # (15a)
        (3, 7): k_g * R_i5 * R_o5,  # (15b)
        (3, 8): k_g * R_ir * R_ri,  # (16a)
        (4, 10): k_g * R_i4 * R_o4,  # (16b)
        (4, 11): k_d * R_od * R_d,  # (17a)
        (8, 9): k_g * R_ri * R_or,  # (17b)
        (11, 12): -k_jl,  # (18a)
        (11, 13): -k_jr,  # (18b)
        (12, 14): -k_v1,  # (19a)
        (13, 14): -k_v2,  # (19b)
    }
    for (r, c), value in off.items():
        K[r, c] = K[c, r] = value
    return K[1:, 1:]


@pytest.fixture(scope="module")
def paper_system():
    return assemble(load(PAPER).network())


def test_paper_dof_order_is_eq2(paper_system) -> None:
    assert paper_system.dofs == EQ2_DOFS


def test_paper_mass_matrix_is_eq3(paper_system) -> None:
    np.testing.assert_allclose(paper_system.M, paper_M(), rtol=1e-15, atol=0.0)


def test_paper_stiffness_matrix_is_eqs_4_to_19(paper_system) -> None:
    expected = paper_K()
    # machine precision relative to the largest entry (sums of k_g·R² differ in the last bit)
    scale = np.abs(expected).max()
    np.testing.assert_allclose(
        paper_system.K, expected, rtol=0.0, atol=4 * np.finfo(float).eps * scale
    )
    # the zero pattern must be exact: no spurious couplings at all
    np.testing.assert_array_equal(paper_system.K == 0.0, expected == 0.0)
    # entrywise relative agreement, too (the small axle terms are not hidden by the big ones)
    nz = expected != 0.0
    np.testing.assert_allclose(paper_system.K[nz], expected[nz], rtol=1e-14)


def test_paper_has_no_dampers(paper_system) -> None:
    assert not paper_system.has_dampers
    np.testing.assert_array_equal(paper_system.C, 0.0)


def test_paper_constraint_matrix_folds_fixed_wheels(paper_system) -> None:
    """Welded wheels and the tires fold into their DOF with ratio 1 (θ_node = T·θ_dof)."""
    s = paper_system
    for node, dof in [("i3", "i"), ("o3", "o"), ("i1", "i"), ("ir", "i"), ("od", "o"), ("t", "v")]:
        row = s.T[s.nodes.index(node)]
        assert row[s.dofs.index(dof)] == 1.0
        assert np.count_nonzero(row) == 1
        assert s.index(node) == s.dofs.index(dof)


def test_rigid_mesh_reflects_inertia_by_ratio_squared() -> None:
    """Friswell et al. (2010) §2.4: J_eq = J_a + (Ra/Rb)²·J_b, with θb = -(Ra/Rb)·θa."""
    Ja, Jb, Ra, Rb = 0.02, 0.5, 0.03, 0.09
    net = Network(
        "pair",
        (Inertia("a", Ja), Inertia("b", Jb)),
        (GearMesh("mesh", "a", "b", Ra, Rb, None),),
    )
    s = assemble(net)
    # b carries the group: in its coordinate J_a·(Rb/Ra)² = 0.18 < J_b = 0.5 kg·m²
    assert s.dofs == ("b",)
    np.testing.assert_allclose(s.M, [[Jb + (Rb / Ra) ** 2 * Ja]], rtol=1e-15)
    np.testing.assert_allclose(s.T, [[-Rb / Ra], [1.0]], rtol=1e-15)
    np.testing.assert_array_equal(s.K, [[0.0]])


@pytest.mark.parametrize("order", [(0, 1, 2), (2, 1, 0), (1, 2, 0)])
def test_rigid_group_is_named_by_its_carrier_in_any_order(order: tuple[int, ...]) -> None:
    """A loose wheel welded to its shaft never names the group, whichever is declared first: the
    member of largest reflected inertia J·r² carries it (here the shaft s, 5e-3 kg·m²)."""
    inertias = [Inertia("wheel", 1.2e-3), Inertia("s", 5e-3), Inertia("p", 2e-3)]
    net = Network(
        "synchro",
        tuple(inertias[i] for i in order),
        (Weld("synchro", "wheel", "s"), Shaft("k", "s", "p", 1e4)),
    )
    s = assemble(net)
    assert sorted(s.dofs) == ["p", "s"]
    assert s.M[s.dofs.index("s"), s.dofs.index("s")] == pytest.approx(6.2e-3, rel=1e-15)


def test_flexible_mesh_stiffness_terms() -> None:
    """kg·[Ra², Ra·Rb; Ra·Rb, Rb²] (paper Eqs 13-19 sign convention), N·m/rad."""
    kg, Ra, Rb = 3e8, 0.02, 0.05
    net = Network(
        "mesh",
        (Inertia("a", 1e-3), Inertia("b", 2e-3)),
        (GearMesh("m", "a", "b", Ra, Rb, kg, damping=10.0),),
    )
    s = assemble(net)
    np.testing.assert_allclose(s.K, kg * np.array([[Ra**2, Ra * Rb], [Ra * Rb, Rb**2]]), rtol=1e-15)
    np.testing.assert_allclose(s.C, 10.0 * np.array([[Ra**2, Ra * Rb], [Ra * Rb, Rb**2]]))


def test_shaft_and_weld_terms() -> None:
    net = Network(
        "chain",
        (Inertia("a", 1.0), Inertia("b", 2.0), Inertia("c", 3.0)),
        (Shaft("s", "a", "b", 500.0, 0.25), Weld("w", "b", "c")),
    )
    s = assemble(net)
    assert s.dofs == ("a", "c")  # c (3 kg·m²) carries the welded pair
    np.testing.assert_array_equal(s.M, np.diag([1.0, 5.0]))
    np.testing.assert_array_equal(s.K, 500.0 * np.array([[1.0, -1.0], [-1.0, 1.0]]))
    np.testing.assert_array_equal(s.C, 0.25 * np.array([[1.0, -1.0], [-1.0, 1.0]]))
    assert s.has_dampers


def test_inconsistent_rigid_loop_is_refused() -> None:
    """A weld across a rigid mesh asks θb = θa and θb = -(Ra/Rb)·θa at once."""
    net = Network(
        "locked",
        (Inertia("a", 1.0), Inertia("b", 1.0)),
        (GearMesh("m", "a", "b", 0.02, 0.04, None), Weld("w", "a", "b")),
    )
    with pytest.raises(ModelError, match="different speed ratios"):
        assemble(net)


def test_zero_inertia_dof_is_refused() -> None:
    net = Network("z", (Inertia("a", 1.0), Inertia("b", 0.0)), (Shaft("s", "a", "b", 1.0),))
    with pytest.raises(ModelError, match="zero inertia"):
        assemble(net)


def test_unknown_dof_name() -> None:
    s = assemble(load(PAPER).network())
    with pytest.raises(ModelError, match="no DOF named 'x'"):
        s.index("x")


def test_spring_across_a_rigid_path_carries_no_load() -> None:
    """A flexible mesh between two gears already tied at its own ratio by a rigid gear train
    deflects by round-off only; it must be exactly unloaded, keeping the rigid-body mode."""
    from drivetrain_cli.analysis import solve_modes

    Ra, Rb, Rc = 0.0507, 0.077, 0.0286  # (Rc·Rb/Ra)·(−Ra/Rb) + Rc = −3.5e-18 in floats
    net = Network(
        "parallel",
        (Inertia("a", 0.1), Inertia("b", 0.1), Inertia("c", 0.1)),
        (
            GearMesh("ab", "a", "b", Ra, Rb, None),  # θb = −(Ra/Rb)·θa
            Weld("ac", "a", "c"),
            GearMesh("bc", "b", "c", Rc * Rb / Ra, Rc, 1e7),  # θc = θa: consistent loop
        ),
    )
    s = assemble(net)
    assert s.size == 1
    np.testing.assert_array_equal(s.springs[0].deflection, 0.0)
    np.testing.assert_array_equal(s.K, 0.0)
    modal = solve_modes(s)
    assert modal.n_rigid == 1 and modal.omega[0] == 0.0


@pytest.mark.parametrize(
    "coupling, message",
    [
        (Shaft("s", "a", "b", 0.0), "stiffness .* must be finite and > 0"),
        (Shaft("s", "a", "b", -5.0), "stiffness .* must be finite and > 0"),
        (Shaft("s", "a", "b", float("nan")), "stiffness .* must be finite and > 0"),
        (Shaft("s", "a", "b", 5.0, -1.0), "damping must be finite and >= 0"),
        (GearMesh("g", "a", "b", 0.02, 0.0, None), "radius_b .* must be finite and > 0"),
        (GearMesh("g", "a", "b", -0.02, 0.05, 1e8), "radius_a .* must be finite and > 0"),
        (GearMesh("g", "a", "b", 0.02, 0.05, 0.0), "stiffness .* must be finite and > 0"),
    ],
)
def test_impossible_couplings_are_model_errors(coupling, message) -> None:
    """Before: a zero radius raised ZeroDivisionError, a negative spring a misleading precision
    warning and NaN frequencies, a NaN spring NaN frequencies without a word."""
    with pytest.raises(ModelError, match=message):
        Network("bad", (Inertia("a", 1.0), Inertia("b", 1.0)), (coupling,))


def test_an_empty_network_is_a_model_error() -> None:
    with pytest.raises(ModelError, match="has no inertia"):
        Network("empty", (), ())


def test_selector_reads_a_node_through_its_rigid_links() -> None:
    """θ_node = T[node]·θ: 1 for a DOF, −Ra/Rb for a gear rigidly meshed to it (paper's mesh
    convention Ra·θa + Rb·θb = 0)."""
    net = Network(
        "geared",
        (Inertia("a", 1.0), Inertia("g", 0.5), Inertia("b", 2.0)),
        (Shaft("s", "a", "g", 100.0), GearMesh("m", "g", "b", 0.02, 0.06, None)),
    )
    system = assemble(net)
    np.testing.assert_array_equal(system.selector("a"), [1.0, 0.0])
    np.testing.assert_allclose(system.selector("b"), [0.0, -1.0 / 3.0], rtol=1e-15)
    with pytest.raises(ModelError, match="no DOF named 'x'"):
        system.selector("x")
