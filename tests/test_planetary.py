"""Gear sets with three shafts (issue 20): the five acceptance configs against an independent
computation. Each test writes M and K by hand from the kinetic and strain energies (the mesh
deflections from the contact-point velocities, Willis' relation, the differential's
ω_L + ω_R = 2·ω_case) and solves them with scipy.linalg.eigh; the program's frequencies must
agree to 1e-9 relative."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import scipy.linalg as sl

from drivetrain_cli.analysis import solve_modes
from drivetrain_cli.config import load
from drivetrain_cli.model import assemble

# the data: module 2 mm, Z_s = 30, Z_r = 90
ZS, ZR = 30, 90
RS, RR = 0.002 * ZS / 2, 0.002 * ZR / 2  # 30 mm, 90 mm
RP, RC = (RR - RS) / 2, (RS + RR) / 2  # 30 mm, 60 mm
N, MP, JP = 3, 0.5, 3e-4
J_IN, J_SUN, J_CARRIER, J_OUT, J_RING, J_LOAD = 0.05, 0.002, 0.02, 0.5, 0.03, 0.2
K_IN, K_OUT, K_RING = 5000.0, 20000.0, 8000.0
J_ORBIT = J_CARRIER + N * MP * RC**2  # the planets' orbit on the carrier


def hand_frequencies(M: np.ndarray, K: np.ndarray) -> np.ndarray:
    """Natural frequencies [Hz] of K·x = ω²·M·x, the rigid-body ones set to exactly 0."""
    lam = sl.eigh(K, M, eigvals_only=True)
    lam[np.abs(lam) <= 1e-9 * lam.max()] = 0.0
    return np.sqrt(lam) / (2 * np.pi)


def energy_matrix(rows: list[tuple[float, np.ndarray]]) -> np.ndarray:
    """Σ w·t·tᵀ: M from (inertia, speed row) pairs, or K from (stiffness, deflection row)."""
    return sum(w * np.outer(t, t) for w, t in rows)


def program_frequencies(path: str) -> np.ndarray:
    return solve_modes(assemble(load(path).network())).frequencies_hz


def assert_same(program: np.ndarray, hand: np.ndarray, rigid: int) -> None:
    assert program.shape == hand.shape
    assert np.count_nonzero(hand == 0.0) == rigid
    assert np.all(np.abs(program[:rigid]) < 1e-6)
    np.testing.assert_allclose(program[rigid:], hand[rigid:], rtol=1e-9, atol=0.0)


def test_planetary_braked() -> None:
    """Ring at rest: ω_s = (1 + Z_r/Z_s)·ω_c, planets ω_p = −(r_c/r_p)·ω_c. Coordinates
    (input, carrier, output)."""
    i_sun = 1 + ZR / ZS
    planet = -RC / RP
    e = np.eye(3)
    M = energy_matrix(
        [(J_IN, e[0]), (J_ORBIT, e[1]), (J_SUN, i_sun * e[1]), (J_OUT, e[2])]
        + [(JP, planet * e[1])] * N
    )
    K = energy_matrix([(K_IN, e[0] - i_sun * e[1]), (K_OUT, e[1] - e[2])])
    hand = hand_frequencies(M, K)
    assert_same(program_frequencies("configs/planetary_braked.yaml"), hand, rigid=1)


def test_planetary_free_has_two_rigid_body_modes() -> None:
    """Coordinates (input, sun, ring, output, ring load); Willis gives the carrier
    θ_c = (Z_s·θ_s + Z_r·θ_r)/(Z_s + Z_r) and the planets θ_p = (r_r·θ_r − r_c·θ_c)/r_p."""
    e = np.eye(5)
    carrier = (ZS * e[1] + ZR * e[2]) / (ZS + ZR)
    planet = (RR * e[2] - RC * carrier) / RP
    M = energy_matrix(
        [(J_IN, e[0]), (J_SUN, e[1]), (J_RING, e[2]), (J_OUT, e[3]), (J_LOAD, e[4])]
        + [(J_ORBIT, carrier)]
        + [(JP, planet)] * N
    )
    K = energy_matrix([(K_IN, e[0] - e[1]), (K_OUT, carrier - e[3]), (K_RING, e[2] - e[4])])
    hand = hand_frequencies(M, K)
    system = assemble(load("configs/planetary_free.yaml").network())
    assert system.rigid_modes.shape[1] == 2
    assert_same(solve_modes(system).frequencies_hz, hand, rigid=2)


def flexible_hand() -> tuple[np.ndarray, np.ndarray]:
    """M, K of the flexible set in (input, sun, carrier, output, p1, p2, p3): the sun mesh
    δ = r_s·θ_s + r_p·θ_p − r_c·θ_c, the ring (at rest) mesh δ = −r_p·θ_p − r_c·θ_c [m]."""
    e = np.eye(7)
    k_mesh = 5e8
    M = energy_matrix(
        [(J_IN, e[0]), (J_SUN, e[1]), (J_ORBIT, e[2]), (J_OUT, e[3])]
        + [(JP, e[4 + p]) for p in range(N)]
    )
    K = energy_matrix(
        [(K_IN, e[0] - e[1]), (K_OUT, e[2] - e[3])]
        + [(k_mesh, RS * e[1] + RP * e[4 + p] - RC * e[2]) for p in range(N)]
        + [(k_mesh, -RP * e[4 + p] - RC * e[2]) for p in range(N)]
    )
    return M, K


def test_planetary_flexible_and_its_double_planet_mode() -> None:
    M, K = flexible_hand()
    hand = hand_frequencies(M, K)
    program = program_frequencies("configs/planetary_flexible.yaml")
    assert_same(program, hand, rigid=1)
    # planet modes of multiplicity N - 1 = 2: exactly one pair of equal frequencies
    gaps = np.diff(program[1:]) / program[2:]
    assert np.count_nonzero(gaps < 1e-9) == 1
    double = int(np.flatnonzero(gaps < 1e-9)[0]) + 1
    system = assemble(load("configs/planetary_flexible.yaml").network())
    shapes = solve_modes(system).shapes[:, [double, double + 1]]
    planets = [system.index(f"ps.p{p}") for p in range(1, N + 1)]
    others = [i for i in range(system.size) if i not in planets]
    # only the planets move, against each other (Lin & Parker 1999: planet modes)
    scale = np.abs(shapes).max()
    assert np.abs(shapes[others]).max() < 1e-9 * scale
    np.testing.assert_allclose(shapes[planets].sum(axis=0), 0.0, atol=1e-9 * scale)


def test_pressure_angle_scales_the_meshes_by_cos_squared(tmp_path: Path) -> None:
    """On base radii r·cos α every mesh term is cos²α times the α = 0 one: α = 20° with k
    equals α = 0 with k·cos²20°."""
    text = Path("configs/planetary_flexible.yaml").read_text()
    alpha = text.replace("pressure_angle: 0 deg", "pressure_angle: 20 deg")
    k = 5e8 * np.cos(np.radians(20.0)) ** 2
    scaled = text.replace("5e8 N/m", f"{float(k)!r} N/m")
    (tmp_path / "a.yaml").write_text(alpha)
    (tmp_path / "b.yaml").write_text(scaled)
    fa = program_frequencies(str(tmp_path / "a.yaml"))
    fb = program_frequencies(str(tmp_path / "b.yaml"))
    np.testing.assert_allclose(fa[1:], fb[1:], rtol=1e-9)
    assert not np.allclose(fa[1:], program_frequencies("configs/planetary_flexible.yaml")[1:])


RHO, J_SIDE, J_SPIDER, J_CASE, J_MOTOR = 1.6, 0.002, 1e-4, 0.04, 0.05
K_MOTOR, K_LEFT, K_RIGHT, K_TYRE, J_WHEEL = 2e4, 9440.0, 4980.0, 4e4, 1.2
J_VEHICLE = 2100 * 0.345**2


def test_eaxle_open_differential() -> None:
    """Coordinates (motor, case, δ, wheel_l, wheel_r, vehicle): the sides θ_L = θ_case + δ,
    θ_R = θ_case − δ, the two spiders ψ = ρ·δ."""
    e = np.eye(6)
    left, right = e[1] + e[2], e[1] - e[2]
    M = energy_matrix(
        [(J_MOTOR, e[0]), (J_CASE, e[1]), (J_SIDE, left), (J_SIDE, right)]
        + [(J_SPIDER, RHO * e[2])] * 2
        + [(J_WHEEL, e[3]), (J_WHEEL, e[4]), (J_VEHICLE, e[5])]
    )
    K = energy_matrix(
        [
            (K_MOTOR, e[0] - e[1]),
            (K_LEFT, left - e[3]),
            (K_RIGHT, right - e[4]),
            (K_TYRE, e[3] - e[5]),
            (K_TYRE, e[4] - e[5]),
        ]
    )
    hand = hand_frequencies(M, K)
    assert_same(program_frequencies("configs/eaxle_open_diff.yaml"), hand, rigid=1)


def test_eaxle_locked_differential() -> None:
    """Locked: case and both side gears one body (motor, case, wheel_l, wheel_r, vehicle)."""
    e = np.eye(5)
    M = energy_matrix(
        [
            (J_MOTOR, e[0]),
            (J_CASE + 2 * J_SIDE, e[1]),
            (J_WHEEL, e[2]),
            (J_WHEEL, e[3]),
            (J_VEHICLE, e[4]),
        ]
    )
    K = energy_matrix(
        [
            (K_MOTOR, e[0] - e[1]),
            (K_LEFT, e[1] - e[2]),
            (K_RIGHT, e[1] - e[3]),
            (K_TYRE, e[2] - e[4]),
            (K_TYRE, e[3] - e[4]),
        ]
    )
    hand = hand_frequencies(M, K)
    assert_same(program_frequencies("configs/eaxle_locked_diff.yaml"), hand, rigid=1)


def test_eaxle_flexible_differential(tmp_path: Path) -> None:
    """Flexible side-spider meshes (k at the side gears' mean radius r): every node a
    coordinate (motor, case, L, R, s1, s2, wheel_l, wheel_r, vehicle); each spider's meshes
    deflect by r·(θ_L − θ_case) − (r/ρ)·ψ and r·(θ_R − θ_case) + (r/ρ)·ψ [m]."""
    k_mesh, r = 2e8, 0.04
    text = Path("configs/eaxle_open_diff.yaml").read_text()
    text = text.replace(
        "      locked: false\n",
        f"      locked: false\n      mesh_stiffness: {k_mesh} N/m\n      side_radius: {r} m\n",
    )
    path = tmp_path / "flexible_diff.yaml"
    path.write_text(text)
    e = np.eye(9)
    inertias = [J_MOTOR, J_CASE, J_SIDE, J_SIDE, J_SPIDER, J_SPIDER, J_WHEEL, J_WHEEL, J_VEHICLE]
    M = energy_matrix(list(zip(inertias, e, strict=True)))
    meshes = [(k_mesh, r * (e[2] - e[1]) - r / RHO * e[4 + s]) for s in range(2)]
    meshes += [(k_mesh, r * (e[3] - e[1]) + r / RHO * e[4 + s]) for s in range(2)]
    shafts = [
        (K_MOTOR, e[0] - e[1]),
        (K_LEFT, e[2] - e[6]),
        (K_RIGHT, e[3] - e[7]),
        (K_TYRE, e[6] - e[8]),
        (K_TYRE, e[7] - e[8]),
    ]
    K = energy_matrix([*shafts, *meshes])
    assert_same(program_frequencies(str(path)), hand_frequencies(M, K), rigid=1)


def test_pressure_angle_leaves_rigid_kinematics(tmp_path: Path) -> None:
    """Rigid meshes are kinematics: Willis holds for any pressure angle, so α = 20° changes no
    frequency of the rigid set (the base radii scale all three terms of a constraint alike)."""
    text = Path("configs/planetary_braked.yaml").read_text()
    path = tmp_path / "alpha.yaml"
    path.write_text(
        text.replace("      rigid: true\n", "      rigid: true\n      pressure_angle: 20 deg\n")
    )
    np.testing.assert_allclose(
        program_frequencies(str(path)),
        program_frequencies("configs/planetary_braked.yaml"),
        rtol=1e-12,
        atol=1e-9,
    )
