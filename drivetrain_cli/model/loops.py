"""Closed loops of a network whose speed ratios disagree.

In rigid-body motion every coupling is undeflected, so each one fixes the speed ratio of its
ends: θb/θa = 1 for a shaft or weld, −Ra/Rb for a gear mesh (meshing gears counter-rotate,
paper Eqs 13-19). Around a closed loop of couplings the ratios must multiply to 1. Where they
do not, a loop of rigid couplings (welds, rigid meshes) admits no motion at all (the constraint
rows are contradictory), and a loop with a flexible coupling can turn only by twisting it: the
part loses its rigid-body mode although nothing holds it to ground (a 1:1 transfer written as a
mesh makes two tandem axles counter-rotate, and the vehicle closes the loop).

The loop is found by a walk over a spanning tree (breadth first, from each part's first DOF):
each coupling that closes a loop is checked against the ratios the tree gives its ends, and the
first that disagrees names the loop, with the tree paths from its ends to their common node.
Which coupling closes the loop depends on the declaration order; the loop itself does not.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

from .elements import GROUND, Coupling, Damper, is_rigid, ratio_b_over_a
from .network import Network

RATIO_RTOL = 1e-9
"""Relative tolerance of two speed ratios that rigid paths (or rigid-body motion) give a DOF,
and of the product of the ratios around a loop against 1."""


@dataclass(frozen=True)
class Loop:
    """A closed loop of couplings: ``dofs[k]`` and ``dofs[k + 1]`` (cyclically) are joined by
    ``couplings[k]``. gain : the product of the speed ratios θ_next/θ_this around it [-] (1 for
    a consistent loop). rigid : every coupling of the loop is rigid."""

    dofs: tuple[str, ...]
    couplings: tuple[str, ...]
    gain: float
    rigid: bool

    def text(self) -> str:
        """``a -c1- b -c2- c -c3- a``: the DOFs and couplings around the loop."""
        steps = [f"{d} -{c}-" for d, c in zip(self.dofs, self.couplings, strict=True)]
        return " ".join([*steps, self.dofs[0]])


def _links(network: Network, rigid_only: bool) -> list[tuple[str, str, float, Coupling]]:
    """(a, b, θb/θa, coupling) of every coupling that fixes a speed ratio between two DOFs."""
    keep = is_rigid if rigid_only else (lambda c: not isinstance(c, Damper))
    return [(c.a, c.b, ratio_b_over_a(c), c) for c in network.couplings if keep(c)]


def contradictory_loop(network: Network, *, rigid_only: bool) -> Loop | None:
    """The first loop whose speed ratios do not multiply to 1, or None.

    rigid_only : look at the rigid couplings only (a contradiction there is an error: the
    constraints cannot all hold), else at every coupling but dampers, in the parts that nothing
    holds to ground (there a contradiction removes the rigid-body mode).

    A weighted union-find (each node's speed ratio to its set's root) tells in near-linear
    time whether any ungrounded part disagrees; only then is the loop traced by :func:`_trace`.
    """
    links = _links(network, rigid_only)
    parent: dict[str, str] = {}  # a root has no entry
    ratio: dict[str, float] = {}  # θ_node / θ_parent

    def find(node: str) -> tuple[str, float]:
        up = parent.get(node)
        if up is None:
            return node, 1.0
        if up not in parent:  # the usual case: one step from the root
            return up, ratio[node]
        path = [node]
        while up in parent:
            path.append(up)
            up = parent[up]
        total = 1.0
        for n in reversed(path):  # compress: every node on the path to the root directly
            total *= ratio[n]
            parent[n], ratio[n] = up, total
        return up, total

    bad: list[str] = []  # a node of each part whose ratios disagree
    for a, b, r, _ in links:
        (ra, va), (rb, vb) = find(a), find(b)
        if ra == rb:
            if abs(va * r / vb - 1.0) > 1e-8 + RATIO_RTOL:
                bad.append(a)
        else:  # θ_rb/θ_ra from θ_b = r·θ_a: vb·θ_rb = r·va·θ_ra
            parent[rb], ratio[rb] = ra, r * va / vb
    ground = find(GROUND)[0]
    if not any(find(n)[0] != ground for n in bad):
        return None
    return _trace(network, links)


def _trace(network: Network, links: list[tuple[str, str, float, Coupling]]) -> Loop | None:
    """The first disagreeing loop of a walk over a spanning tree of each ungrounded part."""
    around: dict[str, list[tuple[str, float, Coupling]]] = {n: [] for n in network.names}
    around[GROUND] = []
    for a, b, r, c in links:
        around[a].append((b, r, c))
        around[b].append((a, 1.0 / r, c))
    value: dict[str, float] = {}
    parent: dict[str, tuple[str, Coupling] | None] = {}
    for start in network.names:
        if start in value:
            continue
        value[start], parent[start] = 1.0, None
        part, queue, tree = [start], deque([start]), set()
        while queue:
            i = queue.popleft()
            for j, r, c in around[i]:
                if j not in value:
                    value[j], parent[j] = value[i] * r, (i, c)
                    tree.add(id(c))
                    part.append(j)
                    queue.append(j)
        if GROUND in value:  # held by (or clamped to) the fixed frame: no rigid-body motion
            del value[GROUND]
            continue
        members = set(part)
        for a, b, r, c in links:
            if id(c) in tree or a not in members:
                continue
            gain = value[a] * r / value[b]
            if abs(gain - 1.0) > 1e-8 + RATIO_RTOL:
                return _loop(a, b, c, parent, gain)
    return None


def _loop(
    a: str, b: str, closing: Coupling, parent: dict[str, tuple[str, Coupling] | None], gain: float
) -> Loop:
    """The loop b → (tree) → common node → (tree) → a → ``closing`` → b, whose ratios
    multiply to ``gain``."""

    def chain(node: str) -> tuple[list[str], list[Coupling]]:
        nodes, edges = [node], []
        while (step := parent[node]) is not None:
            node = step[0]
            nodes.append(node)
            edges.append(step[1])
        return nodes, edges

    (na, ea), (nb, eb) = chain(a), chain(b)
    ia = next(k for k, n in enumerate(na) if n in nb)
    ib = nb.index(na[ia])
    dofs = nb[: ib + 1] + na[:ia][::-1]
    steps = eb[:ib] + ea[:ia][::-1] + [closing]
    rigid = all(is_rigid(c) for c in steps)
    return Loop(tuple(dofs), tuple(c.name for c in steps), gain, rigid)


def what_holds(network: Network) -> str:
    """What keeps parts of ``network`` from turning freely: 'held by ground' (a spring or weld
    to the fixed frame), and a loop whose speed ratios disagree (:func:`contradictory_loop`)."""
    reasons = []
    if any(GROUND in (c.a, c.b) and not isinstance(c, Damper) for c in network.couplings):
        reasons.append("held by ground")
    loop = contradictory_loop(network, rigid_only=False)
    if loop is not None:
        reasons.append(f"held by the loop {loop.text()}, whose ratios multiply to {loop.gain:.6g}")
    return "; ".join(reasons) or "held by nothing"
