"""The multi-stage clutch damper: a piecewise-linear torque–angle curve (paper Sec. 3.4, Fig 9).

The curve is odd in the relative angle δ = θ_f − θ_h across the clutch ("four stages with
symmetric transition angles", Fig 9): stage j has stiffness k_j [N·m/rad] for
a_(j−1) ≤ |δ| < a_j, with a_0 = 0 and a_N = ∞, and the torque is continuous,
T(δ) = sign(δ)·[T(a_(j−1)) + k_j·(|δ| − a_(j−1))] [N·m]. The paper leaves hysteresis,
preload and stop out; a curve may carry a preload P [N·m] (the static curve becomes
sign(δ)·P + T(δ)) and a friction torque H_j [N·m] per stage (half the hysteresis height,
regularised Coulomb in the time domain, :class:`~drivetrain_cli.model.nonlinear.StagedSprings`).
Linear analyses use :meth:`ClutchCurve.tangent_at`, the slope at the operating mean torque.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError


@dataclass(frozen=True)
class ClutchCurve:
    """Stage stiffnesses and transition angles of a symmetric multi-stage clutch damper.

    stiffness : (N,) stage stiffnesses k_j [N·m/rad], softest (innermost) stage first.
    transitions : (N−1,) angles a_j [rad] where stage j ends, increasing, > 0.
    labels : (N,) stage names.
    preload : P [N·m] >= 0, the torque needed to start compressing the spring.
    friction : (N,) half hysteresis height H_j [N·m] >= 0 per stage (None: frictionless).
    """

    stiffness: np.ndarray
    transitions: np.ndarray
    labels: tuple[str, ...]
    preload: float = 0.0
    friction: np.ndarray | None = None

    def __post_init__(self) -> None:
        k = np.asarray(self.stiffness, dtype=float)
        a = np.asarray(self.transitions, dtype=float)
        if k.ndim != 1 or k.size < 1 or a.shape != (k.size - 1,):
            raise ModelError("a clutch curve needs N stiffnesses and N-1 transition angles")
        if not (np.all(np.isfinite(k)) and np.all(k > 0.0)):
            raise ModelError("clutch stage stiffnesses must be finite and > 0")
        if a.size and not (a[0] > 0.0 and np.all(np.diff(a) > 0.0) and np.isfinite(a[-1])):
            raise ModelError("clutch transition angles must be finite, > 0 and increasing")
        if len(self.labels) != k.size:
            raise ModelError("a clutch curve needs one label per stage")
        if not (np.isfinite(self.preload) and self.preload >= 0.0):
            raise ModelError("a clutch curve's preload must be finite and >= 0 N·m")
        h = np.zeros(k.size) if self.friction is None else np.asarray(self.friction, dtype=float)
        if h.shape != k.shape or not (np.all(np.isfinite(h)) and np.all(h >= 0.0)):
            raise ModelError("a clutch curve needs one friction torque >= 0 N·m per stage")
        object.__setattr__(self, "stiffness", k)
        object.__setattr__(self, "transitions", a)
        object.__setattr__(self, "preload", float(self.preload))
        object.__setattr__(self, "friction", h)

    @classmethod
    def linear(cls, stiffness: float, label: str = "1") -> ClutchCurve:
        """A single-stage (linear) clutch of ``stiffness`` [N·m/rad]."""
        return cls(np.array([stiffness]), np.zeros(0), (label,))

    @property
    def size(self) -> int:
        return int(self.stiffness.size)

    def _edge_torques(self) -> np.ndarray:
        """(N,) torque T(a_(j−1)) [N·m] at the inner edge of each stage."""
        widths = np.diff(np.concatenate([[0.0], self.transitions]))
        return np.concatenate([[0.0], np.cumsum(self.stiffness[:-1] * widths)])

    def stage(self, delta: np.ndarray | float) -> np.ndarray:
        """Index of the stage that holds relative angle ``delta`` [rad] (same shape)."""
        return np.searchsorted(self.transitions, np.abs(np.asarray(delta, dtype=float)), "right")

    def slope(self, delta: np.ndarray | float) -> np.ndarray:
        """Local stiffness dT/dδ [N·m/rad] at ``delta`` [rad]."""
        return self.stiffness[self.stage(delta)]

    def torque(self, delta: np.ndarray | float) -> np.ndarray:
        """Static clutch torque T(δ) [N·m] at relative angle ``delta`` [rad] (Fig 9)."""
        d = np.asarray(delta, dtype=float)
        j = self.stage(d)
        inner = np.concatenate([[0.0], self.transitions])[j]
        return np.sign(d) * (self._edge_torques()[j] + self.stiffness[j] * (np.abs(d) - inner))

    def angle(self, torque: np.ndarray | float) -> np.ndarray:
        """Relative angle δ [rad] where the static curve carries ``torque`` [N·m] (inverse)."""
        t = np.asarray(torque, dtype=float)
        edges = self._edge_torques()
        j = np.searchsorted(edges[1:], np.abs(t), "right")
        inner = np.concatenate([[0.0], self.transitions])[j]
        return np.sign(t) * (inner + (np.abs(t) - edges[j]) / self.stiffness[j])

    def operating_angle(self, torque: float) -> float:
        """Relative angle δ_m [rad] where the static curve with preload, sign(δ)·P + T(δ),
        carries the mean ``torque`` [N·m]; 0 while |torque| <= P (the preload holds it)."""
        excess = max(abs(float(torque)) - self.preload, 0.0)
        return float(np.sign(torque) * self.angle(excess))

    def tangent_at(self, torque: float) -> float:
        """Tangent stiffness dT/dδ [N·m/rad] at the operating mean ``torque`` [N·m]: the slope of
        the stage that holds δ_m (:meth:`operating_angle`); inside the preload, |torque| <= P, the
        first stage's (small motions about δ = 0 then need the preload overcome: the linear view
        is the first stage, and friction is left out of every linear view)."""
        return float(self.slope(self.operating_angle(torque)))

    def breakpoints(self) -> tuple[np.ndarray, np.ndarray]:
        """Slope changes of T on the whole axis: angles b [rad], ascending, and jumps Δk.

        T(δ) = c + k_N·δ + Σ Δk_b·(δ − b)₊ with k_N the outermost stiffness, which is how the
        describing function is summed in closed form.
        """
        a, k = self.transitions, self.stiffness
        left = -a[::-1]
        jump_left = (k[:-1] - k[1:])[::-1]
        return np.concatenate([left, a]), np.concatenate([jump_left, k[1:] - k[:-1]])
