"""Which DOFs carry the drive torque, and which wheels are loose, from the model's graph alone.

The mean (drive) torque enters at the excitation DOF and leaves at the load: the vehicle DOF and
every DOF held to ground by a spring. In static equilibrium a part of the network that hangs on
the rest by one DOF only, and has no load of its own, carries no torque in its springs: a sum of
moments about that part vanishes (it is a dead end of the torque flow). The DOFs that *can*
carry the drive torque are therefore those on some simple path from the excitation to the load
in the graph of flexible couplings: the blocks (biconnected components) on the path from the
excitation to the load in the block-cut tree (Hopcroft & Tarjan, "Efficient algorithms for graph
manipulation", Comm. ACM 16, 1973). A wheel is loose where its DOF is off that path: it is held
on a flank by its own drag torque, not by the drive torque (Singh, Xie & Comparin 1989).

Names, declaration order and descriptions play no part: only the springs' DOF indices, the
excitation and the load.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable
from itertools import combinations

from ..errors import ModelError
from .system import System


def load_path(system: System, source: int, sinks: Iterable[int]) -> frozenset[int]:
    """DOF indices on a simple path of flexible couplings from ``source`` to a DOF of ``sinks``
    (or to ground, through a spring on one DOF). Empty when no path exists (neutral: the engine
    is cut off from its load). ``source`` counts only when it reaches a load."""
    n = system.size
    ground = n  # a virtual vertex: every load is joined to it
    adjacency: list[set[int]] = [set() for _ in range(n + 1)]
    for spring in system.springs:
        index = [int(i) for i in spring.index]
        if len(index) == 1:
            adjacency[index[0]].add(ground)
            adjacency[ground].add(index[0])
        for i, j in combinations(index, 2):  # a condensed spring joins all of its DOFs
            adjacency[i].add(j)
            adjacency[j].add(i)
    for s in sinks:
        adjacency[s].add(ground)
        adjacency[ground].add(s)
    blocks = _blocks(adjacency, source)
    # block-cut tree: vertex v ↔ block b where v ∈ b; the path from source to ground in it
    members: dict[int, list[int]] = {}
    for b, block in enumerate(blocks):
        for v in block:
            members.setdefault(v, []).append(b)
    start, goal = ("v", source), ("v", ground)
    before: dict[tuple[str, int], tuple[str, int] | None] = {start: None}
    queue = deque([start])
    while queue:
        kind, k = queue.popleft()
        nexts = members.get(k, []) if kind == "v" else blocks[k]
        for m in nexts:
            key = ("b", m) if kind == "v" else ("v", m)
            if key not in before:
                before[key] = (kind, k)
                queue.append(key)
    if goal not in before:
        return frozenset()
    on: set[int] = set()
    step: tuple[str, int] | None = goal
    while step is not None:
        if step[0] == "b":
            on |= blocks[step[1]]
        step = before[step]
    return frozenset(on - {ground})


def _blocks(adjacency: list[set[int]], root: int) -> list[set[int]]:
    """Vertex sets of the blocks of the connected component of ``root`` (Hopcroft-Tarjan, by
    an explicit stack: depth-first discovery times, low points, and a stack of tree and back
    edges that a block pops when its articulation vertex is closed)."""
    discovered = {root: 0}
    low = {root: 0}
    edges: list[tuple[int, int]] = []
    blocks: list[set[int]] = []
    stack = [(root, -1, iter(sorted(adjacency[root])))]
    while stack:
        u, parent, rest = stack[-1]
        for v in rest:
            if v not in discovered:
                edges.append((u, v))
                discovered[v] = low[v] = len(discovered)
                stack.append((v, u, iter(sorted(adjacency[v]))))
                break
            if v != parent and discovered[v] < discovered[u]:
                edges.append((u, v))
                low[u] = min(low[u], discovered[v])
        else:
            stack.pop()
            if not stack:
                continue
            p = stack[-1][0]
            low[p] = min(low[p], low[u])
            if low[u] >= discovered[p]:  # p separates u's subtree: pop its block
                block: set[int] = set()
                while True:
                    a, b = edges.pop()
                    block |= {a, b}
                    if (a, b) == (p, u):
                        break
                blocks.append(block)
    return blocks


def load_ends(system: System) -> tuple[int, tuple[int, ...]]:
    """The excitation DOF (role ``engine``) and the load DOFs (role ``vehicle``) of ``system``.

    A spring to ground is a load too (:func:`load_path` adds those). Raises :class:`ModelError`
    when neither the engine nor any load is named, naming the roles to set.
    """
    engine = system.roles.get("engine")
    if not engine:
        raise ModelError(
            "which DOF carries the drive torque needs the excitation: set network.roles.engine"
        )
    sinks = []
    vehicle = system.roles.get("vehicle")
    if vehicle and system.selector(system.resolve(vehicle)).any():  # clamped: ground is the load
        sinks.append(system.index(system.resolve(vehicle)))
    grounded = any(s.index.size == 1 for s in system.springs)
    if not sinks and not grounded:
        raise ModelError(
            "which DOF carries the drive torque needs a load: set network.roles.vehicle or "
            "join the driveline to ground"
        )
    return system.index(system.resolve(engine)), tuple(sinks)


def loose_nodes(system: System) -> frozenset[str]:
    """Nodes (network inertias) off the drive torque's path in this variant: the loose wheels
    and whatever is rigidly joined to them. A node welded (or rigidly geared) to a loaded shaft
    shares that shaft's DOF, which is on the path, so it is not loose; nor is the excitation's
    or a load's DOF. In neutral (no path) every other DOF is loose."""
    source, sinks = load_ends(system)
    grounded = {int(s.index[0]) for s in system.springs if s.index.size == 1}
    # the excitation and the load are never loose wheels, even where no path joins them (neutral)
    loaded = load_path(system, source, sinks) | {source, *sinks, *grounded}
    rows, columns = system.T.nonzero()  # one non-zero per moving node (its DOF), none if clamped
    return frozenset(
        system.nodes[int(r)] for r, c in zip(rows, columns, strict=True) if int(c) not in loaded
    )
