"""Time-domain laws of the nonlinear couplings, each vectorised over its elements (numpy arrays).

Every law maps the coupling's deflection x = d·θ and rate v = d·θ̇ of ``k`` elements, arrays of
shape (k,) (or (k, s) for s samples), to the generalised force f along d; the system receives
Dᵀ·f. Smoothing is explicit: each regularisation is a named parameter with its unit, and the
sign function is always the linear ramp :func:`ramp_sign`, never a silent tanh.

* Backlash mesh: dead zone of the clearance, then the mesh stiffness and a contact damper that
  may push but never pull (Kahraman & Singh, "Non-linear dynamics of a spur gear pair", J. Sound
  Vib. 142(1), 1990, Eq 2, the dead-zone displacement function; Modelica Standard Library,
  ``Modelica.Mechanics.Rotational.Components.ElastoBacklash``, the no-tension contact force).
* Staged spring: the piecewise-linear curve of :class:`~drivetrain_cli.model.clutch.ClutchCurve`
  plus a preload step and dry-friction hysteresis per stage (regularised Coulomb; Den Hartog,
  "Forced vibrations with combined Coulomb and viscous friction", Trans. ASME 53, 1931).
* Drag of a loose wheel: constant plus viscous, against its absolute speed (Singh, Xie &
  Comparin, J. Sound Vib. 131, 1989, the drag torque of unloaded gears).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from .clutch import ClutchCurve


def ramp_sign(u: np.ndarray, width: float | np.ndarray) -> np.ndarray:
    """Regularised sign: u/width clipped to [−1, 1] [-]; exactly sign(u) for |u| ≥ width.

    The linear ramp is continuous with a bounded slope 1/width, so an adaptive integrator does
    not chatter at u = 0 as it does on sign(u) (Karnopp, "Computer simulation of stick-slip
    friction", J. Dyn. Sys. Meas. Control 107, 1985, discusses the stiffness this trades).
    """
    return np.clip(u / width, -1.0, 1.0)


@dataclass(frozen=True)
class BacklashMeshes:
    """Penalty law of k gear meshes with clearance, along their lines of action.

    backlash : (k,) total clearance 2b [m] between the flanks (b on each side of the centre).
    stiffness : (k,) mesh stiffness k_g [N/m] once a flank is in contact.
    damping : (k,) contact damping c [N·s/m], acting only while in contact.

    With x the mesh deflection [m] (Ra·θa + Rb·θb, DESIGN.md) and v its rate [m/s]
    (Kahraman & Singh 1990, Eq 2: g(x) = x − b for x > b, 0 for |x| ≤ b, x + b for x < −b):

        f = max(k·(x − b) + c·v, 0)   for x > b   (drive side, pushes only)
        f = min(k·(x + b) + c·v, 0)   for x < −b  (back side)
        f = 0                         in the clearance

    as Modelica's ``ElastoBacklash`` limits the force so that the damper never pulls the flanks
    together. With zero clearance both flanks touch, and the law is the linear k·x + c·v (as
    ``ElastoBacklash`` with b = 0 is a ``SpringDamper``). Potential energy ½·k·g(x)² [J].
    """

    backlash: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray

    def __post_init__(self) -> None:
        b, k, c = (
            np.asarray(a, dtype=float) for a in (self.backlash, self.stiffness, self.damping)
        )
        if not (b.shape == k.shape == c.shape and b.ndim == 1):
            raise ModelError("backlash meshes need one clearance, stiffness and damping each")
        if np.any(b < 0.0) or np.any(k <= 0.0) or np.any(c < 0.0):
            raise ModelError("need backlash >= 0 m, mesh stiffness > 0 N/m and damping >= 0 N*s/m")
        object.__setattr__(self, "backlash", b)
        object.__setattr__(self, "stiffness", k)
        object.__setattr__(self, "damping", c)

    @property
    def half(self) -> np.ndarray:
        """(k,) half clearance b [m]."""
        return 0.5 * self.backlash

    def gap(self, x: np.ndarray) -> np.ndarray:
        """Dead-zone deflection g(x) [m] (Kahraman & Singh 1990, Eq 2)."""
        b = self._col(self.half, x)
        return np.where(x > b, x - b, np.where(x < -b, x + b, 0.0))

    def force(self, x: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Mesh force f [N] along the line of action, shape of ``x``."""
        b, k, c = (self._col(a, x) for a in (self.half, self.stiffness, self.damping))
        elastic = k * self.gap(x) + c * v
        contact = np.where(x > b, np.maximum(elastic, 0.0), np.minimum(elastic, 0.0))
        return np.where(b > 0.0, np.where(np.abs(x) > b, contact, 0.0), elastic)

    def energy(self, x: np.ndarray) -> np.ndarray:
        """Strain energy ½·k·g(x)² [J]."""
        return 0.5 * self._col(self.stiffness, x) * self.gap(x) ** 2

    @staticmethod
    def _col(a: np.ndarray, x: np.ndarray) -> np.ndarray:
        return a if np.ndim(x) == 1 else a[:, None]


@dataclass(frozen=True)
class StagedSprings:
    """k staged springs sharing one law each: a piecewise-linear curve, preload and friction.

    curves : (k,) :class:`ClutchCurve` — elastic torque T_e(δ) [N·m] of relative angle δ [rad].
    preload : (k,) P [N·m]: the torque needed to start compressing the spring; the curve is
        shifted to sign(δ)·P + T_e(δ), with the step regularised over ``preload_angle`` [rad].
    friction : list of (N_j,) arrays, half the hysteresis height H [N·m] in each stage.
    slip_speed : ω_ε [rad/s], the regularisation of the dry friction.

    Torque (Den Hartog 1931 for the Coulomb element; paper Fig 9 for the curve):

        T = T_e(δ) + P·ramp_sign(δ, preload_angle) + H_stage(δ)·ramp_sign(δ̇, ω_ε)

    so that a cycle of amplitude A inside one stage encloses a loop of area 4·H·A [J]. The
    friction is a regularised Coulomb element, stateless (no stick spring); below ω_ε it is a
    viscous damper H/ω_ε [N·m·s/rad].
    """

    curves: tuple[ClutchCurve, ...]
    preload: np.ndarray
    friction: tuple[np.ndarray, ...]
    slip_speed: float = 0.1
    preload_angle: float = 1e-4

    def __post_init__(self) -> None:
        p = np.asarray(self.preload, dtype=float)
        if p.shape != (len(self.curves),) or np.any(p < 0.0):
            raise ModelError("staged springs need one preload >= 0 N*m each")
        friction = tuple(np.asarray(h, dtype=float) for h in self.friction)
        if len(friction) != len(self.curves) or any(
            h.shape != (c.size,) or np.any(h < 0.0)
            for h, c in zip(friction, self.curves, strict=True)
        ):
            raise ModelError("staged springs need one friction torque >= 0 N*m per stage")
        if not (self.slip_speed > 0.0 and self.preload_angle > 0.0):
            raise ModelError("the slip speed [rad/s] and preload angle [rad] must be > 0")
        object.__setattr__(self, "preload", p)
        object.__setattr__(self, "friction", friction)

    @classmethod
    def plain(cls, curves: tuple[ClutchCurve, ...]) -> StagedSprings:
        """Curves without preload or friction."""
        return cls(curves, np.zeros(len(curves)), tuple(np.zeros(c.size) for c in curves))

    def force(self, x: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Torque T [N·m] of each spring (row) at relative angle x [rad] and rate v [rad/s]."""
        out = np.empty_like(np.asarray(x, dtype=float))
        for j, curve in enumerate(self.curves):  # k is 1 or 2 in a driveline (clutch, DMF)
            t = curve.torque(x[j]) + self.preload[j] * ramp_sign(x[j], self.preload_angle)
            h = self.friction[j]
            if np.any(h):
                t = t + h[curve.stage(x[j])] * ramp_sign(v[j], self.slip_speed)
            out[j] = t
        return out

    def energy(self, x: np.ndarray) -> np.ndarray:
        """Elastic energy ∫₀^δ T_e dδ [J] (the preload and friction parts are left out)."""
        out = np.empty_like(np.asarray(x, dtype=float))
        for j, curve in enumerate(self.curves):
            d = np.abs(x[j])
            edges = np.concatenate([[0.0], curve.transitions])
            widths = np.diff(np.concatenate([edges, [np.inf]]))
            inner = curve._edge_torques()
            covered = np.clip(d[..., None] - edges, 0.0, widths)
            out[j] = np.sum(inner * covered + 0.5 * curve.stiffness * covered**2, axis=-1)
        return out

    def tangent(self, x: np.ndarray) -> np.ndarray:
        """(k,) tangent stiffness dT_e/dδ [N·m/rad] at angles x [rad]."""
        return np.array([float(c.slope(x[j])) for j, c in enumerate(self.curves)])


@dataclass(frozen=True)
class Drag:
    """Drag torques of k loose wheels against their absolute speeds Ω [rad/s].

    constant : (k,) T_0 [N·m]; viscous : (k,) c_v [N·m·s/rad]; slip_speed : ω_ε [rad/s].

        T = −T_0·ramp_sign(Ω, ω_ε) − c_v·Ω

    (Singh, Xie & Comparin 1989: churning and bearing drag, constant plus viscous). The wheel
    turns at Ω = Ω_mean·r + θ̇, r its speed ratio to the engine; ω_ε regularises the constant
    part near Ω = 0 only (idle, neutral), and at a mean speed far above ω_ε the law is exact.
    """

    constant: np.ndarray
    viscous: np.ndarray
    slip_speed: float = 0.5

    def __post_init__(self) -> None:
        t0, cv = np.asarray(self.constant, dtype=float), np.asarray(self.viscous, dtype=float)
        if t0.shape != cv.shape or t0.ndim != 1 or np.any(t0 < 0.0) or np.any(cv < 0.0):
            raise ModelError("drag needs one constant >= 0 N*m and viscous >= 0 N*m*s/rad each")
        if not self.slip_speed > 0.0:
            raise ModelError("the drag slip speed must be > 0 rad/s")
        object.__setattr__(self, "constant", t0)
        object.__setattr__(self, "viscous", cv)

    def torque(self, speed: np.ndarray) -> np.ndarray:
        """Drag torque [N·m] on each wheel at absolute speed ``speed`` [rad/s]."""
        col = (lambda a: a) if np.ndim(speed) == 1 else (lambda a: a[:, None])
        return -col(self.constant) * ramp_sign(speed, self.slip_speed) - col(self.viscous) * speed
