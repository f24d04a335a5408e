"""The objectives of ``tune`` over its cases, and the Pareto front of two (issue 23).

An objective aggregates a metric (:mod:`..config.tune_metrics`) over the cases (gears and
speeds): the worst (the largest when minimising, the smallest when maximising: a max-min
design, Bandler & Charalambous, IEEE Trans. MTT 20, 1972), the largest, the smallest or the
mean.

The Pareto front of designs with objectives F (c, 2), each to be minimised, is the set of
designs no other design dominates: G dominates F when G ≤ F in every objective and G < F in
one (Deb, Multi-Objective Optimization Using Evolutionary Algorithms, Wiley 2001, §2.4). The
design chosen on it is the compromise solution, nearest in the L2 norm to the ideal point (the
best of each objective over the front) with each objective scaled to [0, 1] over the front
(Zeleny, "Compromise programming", in Multiple Criteria Decision Making, 1973).
"""

from __future__ import annotations

import numpy as np


def aggregate(values: np.ndarray, how: str, goal: str) -> float:
    """The objective of the cases' ``values``: ``worst`` (max when minimising, min when
    maximising), ``max``, ``min`` or ``mean``."""
    if how == "worst":
        how = "max" if goal == "minimise" else "min"
    return float({"max": np.max, "min": np.min, "mean": np.mean}[how](values))


def pareto_mask(F: np.ndarray) -> np.ndarray:
    """(c,) whether each design of F (c, k), every objective minimised, is non-dominated
    (module docstring); a design with a non-finite objective never is."""
    F = np.asarray(F, dtype=float)
    ok = np.all(np.isfinite(F), axis=1)
    mask = ok.copy()
    for i in np.flatnonzero(ok):
        other = F[ok]
        dominated = np.all(other <= F[i], axis=1) & np.any(other < F[i], axis=1)
        mask[i] = not dominated.any()
    return mask


def compromise(F: np.ndarray, mask: np.ndarray) -> int:
    """Index of the front's design nearest the ideal point, each objective scaled to [0, 1]
    over the front (module docstring); ties go to the first."""
    front = np.flatnonzero(mask)
    G = F[front]
    lo, span = G.min(axis=0), np.ptp(G, axis=0)
    scaled = (G - lo) / np.where(span > 0.0, span, 1.0)
    return int(front[int(np.argmin(np.linalg.norm(scaled, axis=1)))])
