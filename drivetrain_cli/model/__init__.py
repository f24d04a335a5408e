"""Driveline models: elements, networks and their assembly into matrices."""

from .assembly import Spring, System, assemble
from .elements import Coupling, GearMesh, Inertia, Shaft, Weld
from .network import Network

__all__ = [
    "Coupling",
    "GearMesh",
    "Inertia",
    "Network",
    "Shaft",
    "Spring",
    "System",
    "Weld",
    "assemble",
]
