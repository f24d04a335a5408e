"""Continuation of a harmonic-balance solution in a parameter at fixed ω, and the start it
gives: from the linear solution at a small forcing amplitude to the full one (a homotopy,
Allgower & Georg, Introduction to Numerical Continuation Methods, SIAM 2003, §1.1; Krack &
Gross, Harmonic Balance for Nonlinear Vibration Problems, 2019, §4.4), where Newton from the
linear start does not converge (wheels that rattle far from their contact state).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from ...errors import ModelError
from .condensed import Condensed
from .continuation import REACHED, Trace, continue_branch, newton
from .system import HBSystem

SMALL = 1e-3
"""The forcing fraction [-] the amplitude homotopy starts from (the linear start there)."""


@dataclass(frozen=True)
class ParameterProblem:
    """The condensed balance of a family of systems p → :class:`.condensed.Condensed` at fixed
    base frequency ``w`` [rad/s], as a :class:`.continuation.Problem` in p [``unit``].

    ∂r/∂p by a central difference of the residual (step 10⁻⁶ of max(|p|, |reference|));
    each row's length is the family's at ``reference``.
    """

    family: Callable[[float], Condensed]
    w: float
    reference: float
    unit: str = "-"

    def residual(self, X: np.ndarray, p: float) -> np.ndarray:
        return self.family(p).residual(X, self.w)

    def jacobian(self, X: np.ndarray, p: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        r, J, _ = self.family(p).jacobian(X, self.w)
        dp = 1e-6 * max(abs(p), abs(self.reference))
        rp = (self.residual(X, p + dp) - self.residual(X, p - dp)) / (2.0 * dp)
        return r, J, rp.ravel()

    def scale(self, p: float) -> np.ndarray:
        return self.family(self.reference).scale(self.w)


def forcing_family(system: HBSystem) -> Callable[[float], Condensed]:
    """λ [-] → the condensed balance of ``system`` with its harmonics of forcing times λ
    (its mean force kept)."""

    def family(lam: float) -> Condensed:
        def forcing(w: float) -> np.ndarray:
            F = system.forcing(w).copy()
            F[1:] *= lam
            return F

        return Condensed.of(replace(system, forcing=forcing))

    return family


def parameter_branch(
    problem: ParameterProblem, X0: np.ndarray, p0: float, p_end: float, steps: int = 40
) -> Trace:
    """The branch of solutions from X0 (m, k) at p0 (corrected by Newton first) towards
    ``p_end``: :func:`.continuation.continue_branch` in the parameter, given up where the
    step falls below 10⁻³ of its largest (a corner of the branch, e.g. a grazing one)."""
    start = newton(problem, X0, p0)
    return continue_branch(problem, start, p0, p_end, steps=steps, min_step=1e-3)


def at_end(problem: ParameterProblem, trace: Trace, p_end: float) -> np.ndarray:
    """X (m, k) at p = ``p_end`` [unit]: Newton from the interpolation between the trace's
    points about it (the last crossing, where the branch folds back and forth)."""
    if trace.end != REACHED:
        raise ModelError(f"the continuation in the parameter ended before {p_end:g}: {trace.end}")
    g = trace.w - p_end
    i = int(np.flatnonzero(np.sign(g[1:]) * np.sign(g[:-1]) <= 0.0)[-1])
    u = g[i] / (g[i] - g[i + 1])
    return newton(problem, (1 - u) * trace.X[i] + u * trace.X[i + 1], p_end)


def forcing_homotopy(
    system: HBSystem, linear: Callable[[float], np.ndarray], w: float, small: float = SMALL
) -> np.ndarray:
    """X (m, k) at base ω [rad/s] under the full forcing, continued in the forcing fraction λ
    from ``small`` (where ``linear(λ)``, the row coefficients of the linear response to the
    scaled forcing, starts Newton) to 1."""
    problem = ParameterProblem(forcing_family(system), w, 1.0, "× the forcing")
    trace = parameter_branch(problem, linear(small), small, 1.0)
    return at_end(problem, trace, 1.0)
