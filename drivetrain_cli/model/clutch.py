"""The multi-stage clutch damper: a piecewise-linear torque–angle curve (paper Sec. 3.4, Fig 9).

The curve is odd in the relative angle δ = θ_f − θ_h across the clutch ("four stages with
symmetric transition angles", Fig 9): stage j has stiffness k_j [N·m/rad] for
a_(j−1) ≤ |δ| < a_j, with a_0 = 0 and a_N = ∞, and the torque is continuous,
T(δ) = sign(δ)·[T(a_(j−1)) + k_j·(|δ| − a_(j−1))] [N·m]. Hysteresis, preload and stop are
left out, as in the paper.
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
    """

    stiffness: np.ndarray
    transitions: np.ndarray
    labels: tuple[str, ...]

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
        object.__setattr__(self, "stiffness", k)
        object.__setattr__(self, "transitions", a)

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

    def breakpoints(self) -> tuple[np.ndarray, np.ndarray]:
        """Slope changes of T on the whole axis: angles b [rad], ascending, and jumps Δk.

        T(δ) = c + k_N·δ + Σ Δk_b·(δ − b)₊ with k_N the outermost stiffness, which is how the
        describing function is summed in closed form.
        """
        a, k = self.transitions, self.stiffness
        left = -a[::-1]
        jump_left = (k[:-1] - k[1:])[::-1]
        return np.concatenate([left, a]), np.concatenate([jump_left, k[1:] - k[:-1]])
