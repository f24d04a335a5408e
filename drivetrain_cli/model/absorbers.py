"""Vibration absorbers: the tuned torsional absorber and the centrifugal pendulum absorber.

* **Tuned absorber** (Den Hartog, Mechanical Vibrations, 4th ed. 1956, ch. 3, the dynamic
  vibration absorber): an inertia J_a [kg·m²] on a spring k_a [N·m/rad] and a damper c_a
  [N·m·s/rad] to a host DOF. Seen from the host it is the dynamic stiffness
  Z_a(ω) = −ω²·J_a·(k_a + iωc_a)/(k_a + iωc_a − ω²J_a); undamped, Z_a → ∞ at ω_a = √(k_a/J_a), so
  the host does not move at ω_a whatever excites it. It is an ordinary DOF and spring of the
  network (:func:`tuned_absorber`).
* **Centrifugal pendulum absorber** (Den Hartog 1956, ch. 5, the pendulum damper; Nester, Haddow
  & Shaw, "Vibration reduction in a variable displacement engine using pendulum absorbers",
  SAE 2003-01-1484, 2003): point masses m [kg] (total) on pivots at radius r [m] from the axis of a
  rotor that spins at Ω [rad/s], each of length l [m], swinging by φ [rad] relative to the rotor.
  Lagrange's equations of T = ½m[r²θ̇² + l²(θ̇ + φ̇)² + 2rl·θ̇(θ̇ + φ̇)·cos φ], linearised about
  θ̇ = Ω, φ = 0 (small φ, small rotor oscillation θ̃):

      pendulum:  m·l²·φ̈ + m·r·l·Ω²·φ = −m·l·(l + r)·θ̃̈
      rotor:     m(r + l)²·θ̃̈ + m·l(l + r)·φ̈   added to the host's equation

  The pendulum's natural frequency is Ω·√(r/l): it is tuned to the engine order n_t = √(r/l),
  whatever the speed. For θ̃ = Θ·e^{inΩt} (engine order n), φ = (l + r)/l·n²/(n_t² − n²)·Θ, and
  the rotor sees the inertia

      J_eff(n) = J_p·n_t²/(n_t² − n²),   J_p = m·(r + l)²   [kg·m²]

  (J_eff(0) = J_p, the pendulums held rigid; J_eff → ∞ at n = n_t, the host is held still; J_eff
  < 0 above n_t). It depends on the order, not the speed, so each order's response is that of
  one linear model; the pendulum is taken undamped.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import ModelError
from .elements import Inertia, Shaft

TUNING_RTOL = 1e-12
"""Relative distance |n − n_t|/n_t below which an order is the tuned order (J_eff = ∞)."""


def tuned_absorber(
    name: str, host: str, inertia: float, stiffness: float, damping: float = 0.0
) -> tuple[Inertia, Shaft]:
    """The tuned absorber as the DOF ``name`` (J_a [kg·m²]) and the spring-damper joining it to
    ``host`` (k_a [N·m/rad], c_a [N·m·s/rad]); its group is ``absorber <name>``."""
    group = f"absorber {name}"
    return (
        Inertia(name, inertia, f"tuned absorber on {host}"),
        Shaft(group, host, name, stiffness, damping, group),
    )


def tuned_frequency_hz(inertia: float, stiffness: float) -> float:
    """f_a = √(k_a/J_a)/(2π) [Hz] of a tuned absorber (Den Hartog 1956, ch. 3)."""
    return math.sqrt(stiffness / inertia) / (2.0 * math.pi)


@dataclass(frozen=True)
class PendulumAbsorber:
    """Centrifugal pendulums on ``host``: total mass [kg], pivot radius r [m], length l [m]."""

    name: str
    host: str
    mass: float
    pivot_radius: float
    length: float

    def __post_init__(self) -> None:
        for what, v in (("mass", self.mass), ("pivot radius", self.pivot_radius)):
            if not (math.isfinite(v) and v > 0.0):
                raise ModelError(f"pendulum absorber {self.name!r}: {what} must be > 0")
        if not (math.isfinite(self.length) and self.length > 0.0):
            raise ModelError(f"pendulum absorber {self.name!r}: length must be > 0 m")

    @property
    def tuned_order(self) -> float:
        """n_t = √(r/l) [-]."""
        return math.sqrt(self.pivot_radius / self.length)

    @property
    def inertia(self) -> float:
        """J_p = m·(r + l)² [kg·m²], the pendulums held rigid."""
        return self.mass * (self.pivot_radius + self.length) ** 2

    def tuned(self, order: float) -> bool:
        """Whether ``order`` is the tuned order (within :data:`TUNING_RTOL`)."""
        return abs(order - self.tuned_order) <= TUNING_RTOL * self.tuned_order

    def effective_inertia(self, order: float) -> float:
        """J_eff(n) = J_p·n_t²/(n_t² − n²) [kg·m²] for engine order n; inf at n = n_t."""
        if order < 0.0:
            raise ModelError(f"engine orders must be >= 0, got {order}")
        if self.tuned(order):
            return math.inf
        nt2 = self.tuned_order**2
        return self.inertia * nt2 / (nt2 - order * order)
