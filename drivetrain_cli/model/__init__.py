"""Driveline models: elements, networks and their assembly into matrices."""

from .assembly import assemble
from .elements import Coupling, GearMesh, Inertia, Shaft, Weld
from .network import Network
from .spring import Spring
from .system import System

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
