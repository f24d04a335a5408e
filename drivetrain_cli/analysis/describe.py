"""Names for modes from where their strain energy sits (modal strain energy, Friswell et al.
2010 §5.6): the spring group holding the largest share names the mode, as the paper's Table 5 does
("clutch spring mode", "driveline surging mode"). In a connected driveline with a vehicle, the
lowest elastic mode is the surging mode: the powertrain swinging against the vehicle on the axles
(in neutral nothing drives the vehicle, so no mode is called so)."""

from __future__ import annotations

import numpy as np

from ..model.assembly import System


def strain_energy_fractions(system: System, shapes: np.ndarray) -> np.ndarray:
    """(n_springs, m) fraction of each mode's strain energy ½·k·(d·φ)² held by each spring."""
    if not system.springs:
        return np.zeros((0, shapes.shape[1]))
    k = np.array([s.stiffness for s in system.springs])
    energy = k[:, None] * system.deflect(shapes) ** 2
    total = energy.sum(axis=0)
    return energy / np.where(total > 0.0, total, 1.0)


def describe_modes(system: System, shapes: np.ndarray, omega: np.ndarray) -> tuple[str, ...]:
    """One short description per mode: the dominant spring group, and a second one if strong."""
    fractions = strain_energy_fractions(system, shapes)
    groups = sorted({s.group for s in system.springs})
    position = {g: i for i, g in enumerate(groups)}
    by_group = np.zeros((len(groups), shapes.shape[1]))
    np.add.at(by_group, [position[s.group] for s in system.springs], fractions)
    names = []
    surging = "vehicle" in system.roles and len(system.components()) == 1
    for mode in range(shapes.shape[1]):
        if omega[mode] == 0.0:
            names.append("rigid body")
            continue
        order = np.argsort(-by_group[:, mode], kind="stable")
        text = groups[order[0]]
        if len(order) > 1 and by_group[order[1], mode] > 0.3:
            text += f" + {groups[order[1]]}"
        if surging:
            text, surging = f"driveline surging ({text})", False
        names.append(text)
    return tuple(names)
