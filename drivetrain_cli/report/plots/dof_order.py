"""The order of a model's DOFs on a mode-shape plot's axis, from the model's topology alone.

The axis follows the power path: from the DOF of the ``engine`` role to that of the ``vehicle``
role (or the DOF farthest from the engine), by fewest springs. Every other DOF belongs to a
part of the spring graph that hangs off the path; it is placed at the mean position of the path
DOFs its part touches (a loose gear after the shaft it meshes with, a second wheel beside the
first, a part bridging two path DOFs between them), nearer DOFs of a part first. Declaration
order only breaks ties between DOFs at one place (the two wheels of an axle).
"""

from __future__ import annotations

from collections import deque
from typing import TYPE_CHECKING

import numpy as np
from scipy import sparse

if TYPE_CHECKING:
    from ...model.system import System


def _adjacency(system: System) -> list[set[int]]:
    """The DOFs each DOF shares a spring with (a mesh or shaft in DOF space)."""
    adjacent: list[set[int]] = [set() for _ in range(system.size)]
    for spring in system.springs:
        index = [int(i) for i in spring.index]
        for i in index:
            adjacent[i].update(j for j in index if j != i)
    return adjacent


def _bfs(adjacent: list[set[int]], sources: list[int], blocked: set[int]) -> dict[int, int]:
    """Fewest springs from ``sources`` to each DOF reached without entering ``blocked``."""
    depth = dict.fromkeys(sources, 0)
    queue = deque(sources)
    while queue:
        node = queue.popleft()
        for other in sorted(adjacent[node]):
            if other not in depth and other not in blocked:
                depth[other] = depth[node] + 1
                queue.append(other)
    return depth


def role_dof(system: System, role: str) -> str | None:
    """The DOF that carries the inertia named by ``role`` (itself, or the DOF a weld or a rigid
    mesh merged it into: the largest entry of its row of T); None without that role."""
    node = system.roles.get(role)
    if not node:
        return None
    if node in system.dofs:
        return node
    if node not in system.nodes:
        return None
    row = system.T[system.nodes.index(node)]
    row = np.abs(row.toarray() if sparse.issparse(row) else np.asarray(row)).ravel()
    return system.dofs[int(np.argmax(row))] if row.any() else None


def path_order(system: System) -> tuple[str, ...]:
    """``system.dofs`` in power-path order (see the module doc)."""
    n = system.size
    if n == 0:
        return ()
    adjacent = _adjacency(system)
    engine = role_dof(system, "engine")
    start = system.dofs.index(engine) if engine is not None else 0
    depth = _bfs(adjacent, [start], set())
    vehicle = role_dof(system, "vehicle")
    end = system.dofs.index(vehicle) if vehicle is not None else -1
    if end not in depth:
        end = max(depth, key=lambda k: (depth[k], -k))  # the farthest, first declared
    path = [end]
    while path[-1] != start:  # back along strictly decreasing depth, first declared first
        path.append(min(j for j in adjacent[path[-1]] if depth.get(j) == depth[path[-1]] - 1))
    path.reverse()
    rank = {dof: k for k, dof in enumerate(path)}
    key: dict[int, tuple[float, int, int, int, int]] = {
        dof: (float(k), 0, 0, 0, dof) for k, dof in enumerate(path)
    }
    for first in range(n):  # each part of the graph off the path, found from its first DOF
        if first in key:
            continue
        part = _bfs(adjacent, [first], set(path))
        touched = {rank[j] for i in part for j in adjacent[i] if j in rank}
        place = float(np.mean(sorted(touched))) if touched else float(len(path))
        near = _bfs(adjacent, [i for i in part if adjacent[i] & rank.keys()] or [first], set(path))
        for i in part:
            key[i] = (place, 1, first, near.get(i, 0), i)
    return tuple(system.dofs[i] for i in sorted(range(n), key=key.__getitem__))
