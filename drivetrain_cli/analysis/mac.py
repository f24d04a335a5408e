"""Modal assurance criterion (Allemang & Brown, Proc. 1st IMAC, 1982, pp. 110-116).

MAC(φa, φb) = |φaᴴ·φb|² / ((φaᴴ·φa)·(φbᴴ·φb)), in [0, 1]: 1 when the two shapes are parallel,
0 when they are orthogonal. It ignores the scale and the sign of either shape.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import ModelError


def mac_matrix(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """MAC of every column of ``a`` (n, p) against every column of ``b`` (n, q): shape (p, q).

    A zero shape has MAC 0 with everything.
    """
    a = np.asarray(a)
    b = np.asarray(b)
    if a.ndim != 2 or b.ndim != 2 or a.shape[0] != b.shape[0]:
        raise ModelError(f"MAC needs shapes (n, p) and (n, q), got {a.shape} and {b.shape}")
    cross = np.abs(a.conj().T @ b) ** 2
    norms = np.outer(np.sum(np.abs(a) ** 2, axis=0), np.sum(np.abs(b) ** 2, axis=0))
    return np.divide(cross, norms, out=np.zeros_like(cross, dtype=float), where=norms > 0.0)


def pair_modes(mac: np.ndarray) -> list[tuple[int, int]]:
    """Greedy one-to-one pairing (row, column) by descending MAC; one pair per row where possible.

    Rows are usually the modes of the smaller (reduced) model.
    """
    pairs: list[tuple[int, int]] = []
    used_rows: set[int] = set()
    used_cols: set[int] = set()
    for flat in np.argsort(-mac, axis=None, kind="stable"):
        r, c = (int(v) for v in np.unravel_index(flat, mac.shape))
        if r in used_rows or c in used_cols:
            continue
        pairs.append((r, c))
        used_rows.add(r)
        used_cols.add(c)
        if len(used_rows) == mac.shape[0] or len(used_cols) == mac.shape[1]:
            break
    return sorted(pairs)


#: MAC [-] below which a tracked mode is said to veer between two neighbouring steps
VEERING_MAC = 0.8


@dataclass(frozen=True)
class TrackedMode:
    """One mode followed through a sequence of models by MAC between neighbouring steps.

    index : (p,) the mode's index in each step. mac : (p,) MAC of its shape with the one it
    was tracked from (1 at the anchor step). veering : (p,) True where that MAC falls below
    :data:`VEERING_MAC` or the mode's identity (the ``identity`` given per mode, e.g. its
    dominant spring group) differs from the previous step's: the modes exchange shapes there
    (curve veering; Leissa, ZAMP 25, 1974, pp. 99-111).
    """

    index: np.ndarray
    mac: np.ndarray
    veering: np.ndarray


def track_mode(
    shapes: Sequence[np.ndarray],
    anchor: int,
    start: int,
    identity: Sequence[Sequence[object]] | None = None,
    first: int = 0,
) -> TrackedMode:
    """Follow mode ``start`` of step ``anchor`` through ``shapes`` (one (n, m) array per step).

    From the anchor outwards, each step takes the mode (index ≥ ``first``, e.g. the first elastic
    one) whose shape has the largest MAC with the mode tracked at the step before it.
    ``identity[step][mode]`` labels each mode; a change of label between neighbours is a veering
    too. A flag sits on the step that is reached from the anchor side.
    """
    p = len(shapes)
    index = np.zeros(p, dtype=int)
    mac = np.ones(p)
    veering = np.zeros(p, dtype=bool)
    index[anchor] = start
    for order in (range(anchor + 1, p), range(anchor - 1, -1, -1)):
        previous = anchor
        for step in order:
            reference = shapes[previous][:, [index[previous]]]
            values = mac_matrix(reference, shapes[step][:, first:])[0]
            best = first + int(np.argmax(values))
            index[step], mac[step] = best, values[best - first]
            changed = identity is not None and (
                identity[step][best] != identity[previous][index[previous]]
            )
            veering[step] = mac[step] < VEERING_MAC or changed
            previous = step
    return TrackedMode(index, mac, veering)
