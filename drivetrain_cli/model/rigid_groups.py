"""Rigid couplings folded into DOFs: the walk that gives each node its DOF column and speed
ratio, θ_node = T·θ_dof, and names each rigid group by its carrier.

Every row of T has one non-zero (a node moves with one DOF at its speed ratio) or none (a node
welded to ground, clamped), Friswell et al., Dynamics of Rotating Machines, 2010, §2.4.
"""

from __future__ import annotations

from collections import deque

import numpy as np

from ..errors import ModelError
from .elements import GROUND, is_rigid, ratio_b_over_a
from .loops import RATIO_RTOL, contradictory_loop
from .matrices import sum_matrix
from .network import Network


def constraint_matrix(network: Network) -> tuple[np.ndarray, list[str], np.ndarray, np.ndarray]:
    """θ_node = T·θ_dof for the rigid couplings; DOF names are each group's carrier.

    Returns T (n_nodes, n), the DOF names, and per node its DOF column and speed ratio (the one
    non-zero of its row of T), as :func:`dof_columns` finds them.
    """
    dofs, column, value = dof_columns(network)
    free = np.flatnonzero(column >= 0)
    T = sum_matrix(len(column), len(dofs), free, column[free], value[free])
    return T, dofs, column, value


def _close(x: float, y: float) -> bool:
    """``np.isclose(x, y, rtol=RATIO_RTOL)`` for finite floats, without its per-call overhead."""
    return abs(x - y) <= 1e-8 + RATIO_RTOL * abs(y)


def dof_columns(network: Network) -> tuple[list[str], np.ndarray, np.ndarray]:
    """The DOF names (each rigid group's carrier, :func:`_carriers`), and per node its DOF
    column and speed ratio. A node tied rigidly to :data:`GROUND` is clamped: column −1, ratio
    0. Every rigid link between free nodes is checked against the ratios found.

    Scalar work on plain lists (a walk over the links): numpy's per-call overhead would be most
    of it for the tens of nodes of a driveline.
    """
    names = network.names
    n = len(names)
    links = [(c.a, c.b, ratio_b_over_a(c)) for c in network.couplings if is_rigid(c)]
    if not links:
        return list(names), np.arange(n), np.ones(n)
    index = {name: i for i, name in enumerate(names)}
    index[GROUND] = n  # the fixed frame, a node of the walk that owns no DOF
    rigid: list[list[tuple[int, float]]] = [[] for _ in range(n + 1)]
    pairs = []
    for a_name, b_name, r in links:
        a, b = index[a_name], index[b_name]
        rigid[a].append((b, r))
        rigid[b].append((a, 1.0 / r))
        pairs.append((a, b, r))
    clamped = [False] * (n + 1)
    clamped[n] = True
    queue = deque([n])
    while queue:  # everything rigidly tied to ground is clamped
        for j, _ in rigid[queue.popleft()]:
            if not clamped[j]:
                clamped[j] = True
                queue.append(j)
    column = [-1] * (n + 1)
    value = [1.0] * (n + 1)
    masters: list[int] = []
    for start in range(n):
        if column[start] >= 0 or clamped[start]:
            continue
        column[start] = len(masters)
        masters.append(start)
        queue = deque([start])
        while queue:
            i = queue.popleft()
            for j, r in rigid[i]:
                if column[j] < 0:
                    column[j] = column[start]
                    value[j] = value[i] * r
                    queue.append(j)
    for a, b, r in pairs:
        if clamped[a]:
            continue
        forward = _close(value[b], value[a] * r)
        if not (forward and _close(value[a], value[b] / r)):
            node = names[b if not forward else a]
            raise ModelError(rigid_lock_message(network, node))
    masters = _carriers(network, masters, column, value)
    ratio = np.array(value[:n])
    ratio[np.array(clamped[:n], dtype=bool)] = 0.0
    return [names[m] for m in masters], np.array(column[:n]), ratio


def _carriers(
    network: Network, masters: list[int], column: list[int], value: list[float]
) -> list[int]:
    """The node that names and measures each rigid group: the one of largest inertia reflected
    to the group's coordinate, J_i·r_i² (the shaft that carries its gears, never a loose wheel
    locked to it), then the one with most flexible couplings, then the first name in sort order.
    It never depends on the declaration order. ``value`` is re-based in place so that the carrier's
    speed ratio is 1 (θ_node = value·θ_carrier).
    """
    members: dict[int, list[int]] = {}
    for i, c in enumerate(column[: len(network.names)]):
        if c >= 0:
            members.setdefault(c, []).append(i)
    if all(len(m) == 1 for m in members.values()):
        return masters
    names = network.names
    inertia = [x.inertia for x in network.inertias]
    degree = dict.fromkeys(names, 0)
    for c in network.couplings:
        if not is_rigid(c):
            for end in (c.a, c.b):
                if end in degree:
                    degree[end] += 1
    out = list(masters)
    for c, group in members.items():
        if len(group) == 1:
            continue
        best = max(
            group, key=lambda i: (inertia[i] * value[i] ** 2, degree[names[i]], _neg(names[i]))
        )
        scale = value[best]
        for i in group:
            value[i] /= scale
        out[c] = best
    return out


def _neg(name: str) -> tuple[int, ...]:
    """A key under which ``max`` picks the first name in sort order."""
    return (*(-ord(ch) for ch in name), 0)


def rigid_lock_message(network: Network, node: str) -> str:
    """Why the rigid couplings of ``network`` lock ``node``: the loop whose ratios disagree."""
    loop = contradictory_loop(network, rigid_only=True)
    where = (
        f" (around the loop {loop.text()} they multiply to {loop.gain:.6g}, not 1)"
        if loop is not None
        else ""
    )
    return (
        f"rigid links lock {node!r}: two rigid paths give it different speed ratios{where}; "
        "make one of the meshes flexible or remove a weld"
    )
