"""What each mode is, as data: its kind and the springs that hold its strain energy.

Modal strain energy (Friswell et al., Dynamics of Rotating Machines, 2010, §5.6): spring s holds
½·k_s·(d_s·φ)² of a mode's strain energy, and its share of the total says where the mode flexes.
The spring group holding the largest share is the mode's *dominant group*; the mode's *kind*
follows from the roles and the group's own words, never from a display string:

* ``rigid``: a rigid-body mode (ω = 0).
* ``surging``: the lowest elastic mode of a connected, free driveline (one rigid-body mode)
  with a ``vehicle`` role, the powertrain swinging against the vehicle (in neutral nothing
  drives the vehicle, so none is; a grounded driveline has no rigid-body mode and no surging).
* ``clutch``: the dominant group is the clutch's: the group of the coupling the ``clutch`` role
  names (without that role no mode is the clutch's: a group's name is no judgment, and what
  needs the clutch mode refuses, naming the shaft groups that lead a mode). Where the clutch
  leads no mode but the surging one (a stiff axle in a high gear), the modes in which it holds
  more than 30 % are the clutch modes; their dominant group is then another.
* ``flywheel``: the dominant group's name holds the word "flywheel" (the DMF spring's group).
* ``mesh`` / ``shaft``: otherwise, after the element type of the dominant group's largest spring.

:class:`ModeCharacter` renders its description from that data ("clutch spring",
"driveline surging (axles / vehicle)"); nothing parses a description back.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import overload

import numpy as np

from ..model.system import System

#: group words that name a kind of mode (the DMF spring's group, "flywheel (DMF spring)")
GROUP_KINDS: tuple[str, ...] = ("flywheel",)

#: the kind of the clutch role's modes (never of a group's words)
CLUTCH = "clutch"

#: every kind a mode can be
KINDS: tuple[str, ...] = ("rigid", "surging", CLUTCH, *GROUP_KINDS, "mesh", "shaft")

#: share of strain energy [-] above which a second group is named in the description
SECOND_GROUP_SHARE = 0.3
#: springs whose shares a mode's JSON lists by name, largest first (the rest are summed)
JSON_SPRINGS = 20


@dataclass(frozen=True)
class SpringShare:
    """A spring (coupling ``name`` of ``group``) and its share [-] of a mode's strain energy."""

    name: str
    group: str
    fraction: float


class SpringShares(Sequence[SpringShare]):
    """Every spring's share of one mode's strain energy, largest first: a sequence of
    :class:`SpringShare` made on access, so that a model of 10,000 shaft elements does not
    build 10,000 objects per mode (the JSON shows :data:`JSON_SPRINGS` of them).

    fractions : the shares [-], a list of floats in the sequence's order.
    """

    __slots__ = ("_groups", "_names", "fractions")

    def __init__(self, names: list[str], groups: list[str], fractions: list[float]) -> None:
        self._names, self._groups, self.fractions = names, groups, fractions

    def __len__(self) -> int:
        return len(self._names)

    @overload
    def __getitem__(self, k: int) -> SpringShare: ...
    @overload
    def __getitem__(self, k: slice) -> tuple[SpringShare, ...]: ...
    def __getitem__(self, k: int | slice) -> SpringShare | tuple[SpringShare, ...]:
        if isinstance(k, slice):
            rows = zip(self._names[k], self._groups[k], self.fractions[k], strict=True)
            return tuple(SpringShare(*row) for row in rows)
        return SpringShare(self._names[k], self._groups[k], self.fractions[k])

    def __eq__(self, other: object) -> bool:
        if isinstance(other, SpringShares):
            return (self._names, self._groups, self.fractions) == (
                other._names,
                other._groups,
                other.fractions,
            )
        return isinstance(other, Sequence) and tuple(self) == tuple(other)

    def __hash__(self) -> int:
        return hash((tuple(self._names), tuple(self.fractions)))

    def __repr__(self) -> str:
        return f"SpringShares({list(self)!r})"

    def __reduce__(self) -> tuple:
        return (SpringShares, (self._names, self._groups, self.fractions))


@dataclass(frozen=True)
class ModeCharacter:
    """One mode as data.

    kind : one of rigid, surging, clutch, flywheel, mesh, shaft (see the module docstring).
    springs : every spring with a share of the strain energy, largest share first.
    groups : (group, share [-]) summed over each group's springs, largest first.
    """

    kind: str
    springs: Sequence[SpringShare]
    groups: tuple[tuple[str, float], ...]

    @property
    def dominant_group(self) -> str | None:
        """The group holding the largest share of the strain energy (None for a rigid mode)."""
        return self.groups[0][0] if self.groups else None

    def share(self, group: str) -> float:
        """Share [-] of the strain energy held by ``group`` (0 if it holds none)."""
        return dict(self.groups).get(group, 0.0)

    @property
    def description(self) -> str:
        """The dominant group, a second one holding more than 30 %, and the surging frame."""
        if self.kind == "rigid":
            return "rigid body"
        text = self.groups[0][0]
        if len(self.groups) > 1 and self.groups[1][1] > SECOND_GROUP_SHARE:
            text += f" + {self.groups[1][0]}"
        return f"driveline surging ({text})" if self.kind == "surging" else text

    def to_dict(self) -> dict:
        """The JSON view: kind, dominant group, and the shares of the :data:`JSON_SPRINGS`
        groups and of the :data:`JSON_SPRINGS` springs holding most energy, the rest of each
        counted and summed (so that a model of thousands of shaft elements, or of as many
        one-spring groups, does not write every element's share for every mode)."""
        shown = self.springs[:JSON_SPRINGS]
        if isinstance(self.springs, SpringShares):  # the same floats, none made into objects
            rest = self.springs.fractions[JSON_SPRINGS:]
        else:
            rest = [s.fraction for s in self.springs[JSON_SPRINGS:]]
        groups, others = self.groups[:JSON_SPRINGS], self.groups[JSON_SPRINGS:]
        return {
            "kind": self.kind,
            "dominant_group": self.dominant_group,
            "groups": [{"group": g, "fraction": f} for g, f in groups],
            "groups_omitted": len(others),
            "groups_omitted_fraction": float(sum(f for _, f in others)),
            "springs": [{"name": s.name, "group": s.group, "fraction": s.fraction} for s in shown],
            "springs_omitted": len(rest),
            "omitted_fraction": float(sum(rest)),
        }


def strain_energy_fractions(system: System, shapes: np.ndarray) -> np.ndarray:
    """(n_springs, m) fraction of each mode's strain energy ½·k·(d·φ)² held by each spring."""
    if not system.springs:
        return np.zeros((0, shapes.shape[1]))
    k = np.array([s.stiffness for s in system.springs])
    energy = k[:, None] * system.deflect(shapes) ** 2
    total = energy.sum(axis=0)
    return energy / np.where(total > 0.0, total, 1.0)


def group_kind(group: str, element: str) -> str:
    """Kind named by a group's own words: a word of :data:`GROUP_KINDS` in it, else ``element``."""
    words = set(re.findall(r"[a-z]+", group.lower()))
    for kind in GROUP_KINDS:
        if kind in words:
            return kind
    return element


def group_kinds(system: System) -> dict[str, str]:
    """Kind of each spring group: ``clutch`` for the clutch role's group (a coupling or group
    name; only the role says which group is the clutch), else :func:`group_kind` of the group's
    words; ``shaft``/``mesh`` otherwise."""
    clutch = system.roles.get("clutch")
    kinds = {}
    for s in system.springs:
        is_clutch = bool(clutch) and clutch in (s.name, s.group)
        kind = CLUTCH if is_clutch else group_kind(s.group, s.element)
        if kinds.get(s.group) not in (CLUTCH, "flywheel"):
            kinds[s.group] = kind
    return kinds


def no_clutch_role(system: System, characters: Sequence[ModeCharacter]) -> str:
    """Why no mode is of kind ``clutch`` in a model without the ``clutch`` role, and how to name
    it: the candidates are the shaft groups that lead an elastic mode, by name."""
    element = {s.group: s.element for s in system.springs}
    leading = sorted(
        {
            c.dominant_group
            for c in characters
            if c.dominant_group and element.get(c.dominant_group) == "shaft"
        }
    )
    return (
        "the model has no 'clutch' role (a group's name does not make one): set "
        "network.roles.clutch to the clutch's coupling name or group; shaft groups that lead a "
        f"mode: {', '.join(leading) or 'none'}"
    )


def characterise(
    system: System, fractions: np.ndarray, omega: np.ndarray
) -> tuple[ModeCharacter, ...]:
    """:class:`ModeCharacter` of each mode from its strain-energy ``fractions`` (n_springs, m).

    Groups of equal share rank by name, so the result does not depend on the springs' order.
    """
    springs = system.springs
    names, members = [s.name for s in springs], [s.group for s in springs]
    name_array, group_array = np.array(names, dtype=object), np.array(members, dtype=object)
    groups = sorted(set(members))
    position = {g: i for i, g in enumerate(groups)}
    by_group = np.zeros((len(groups), omega.size))  # (groups, m) share of each group
    if springs:  # summed in the springs' order, as np.add.at would, one mode at a time
        at = np.array([position[g] for g in members])
        for mode in range(omega.size):
            by_group[:, mode] = np.bincount(at, fractions[:, mode], minlength=len(groups))
    kinds = group_kinds(system)
    # a free driveline only: with a spring to ground (a clamped end, a dynamometer) the
    # lowest mode is not the powertrain swinging against a free vehicle
    free = system.rigid_modes.shape[1] == 1
    surging = "vehicle" in system.roles and len(system.components()) == 1 and free
    out = []
    for mode in range(omega.size):
        col = fractions[:, mode]
        if omega[mode] == 0.0 or not np.any(col > 0.0):
            out.append(ModeCharacter("rigid" if omega[mode] == 0.0 else "shaft", (), ()))
            continue
        order = np.argsort(-col, kind="stable")
        order = order[col[order] > 0.0]
        shares = SpringShares(
            name_array[order].tolist(), group_array[order].tolist(), col[order].tolist()
        )
        totals = by_group[:, mode]
        ranking = np.argsort(-totals, kind="stable")
        ranking = ranking[totals[ranking] > 0.0]
        ranked = tuple(
            zip([groups[g] for g in ranking.tolist()], totals[ranking].tolist(), strict=True)
        )
        top = ranked[0][0]
        kind = "surging" if surging else kinds[top]
        surging = False
        out.append(ModeCharacter(kind, shares, ranked))
    return _clutch_runner_up(out, {g for g, k in kinds.items() if k == CLUTCH})


def _clutch_runner_up(modes: list[ModeCharacter], clutch: set[str]) -> tuple[ModeCharacter, ...]:
    """Where the clutch leads no mode but the surging one (a stiff axle in a high gear), the
    modes in which it holds more than :data:`SECOND_GROUP_SHARE` are the clutch modes."""
    if any(c.kind == CLUTCH for c in modes):
        return tuple(modes)
    return tuple(
        replace(c, kind=CLUTCH)
        if c.kind not in ("rigid", "surging")
        and sum(c.share(g) for g in clutch) > SECOND_GROUP_SHARE
        else c
        for c in modes
    )
