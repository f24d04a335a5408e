"""A bevel differential: case, left and right side gears, N spiders (open or locked).

Each spider turns with the case about the axle and spins about its cross-pin by ψ. Its flank
meets the left side gear at the mean radius r_side from the axle and at r_spider from the pin, so
the left side gear turns at ω_L = ω_case + (r_spider/r_side)·ψ̇ and the right one, meeting the
spider on the other side of the pin, at ω_R = ω_case − (r_spider/r_side)·ψ̇. Hence
ω_L + ω_R = 2·ω_case and ψ̇ = (ω_L − ω_R)/2·(r_side/r_spider) (Mitschke & Wallentowitz,
Dynamik der Kraftfahrzeuge, 5th ed., 2014, §11.2, the bevel differential). With ρ = r_side/r_spider
the two meshes of each spider are the constraints ρ·θ_L − ρ·θ_case − ψ = 0 and
ρ·θ_R − ρ·θ_case + ψ = 0 (2N constraints, rank N + 1). The spider keeps its spin inertia
(kinetic energy ½·J_spider·ψ̇²); its motion about the axle belongs to the case's inertia. Locked,
a weld holds the left side gear to the case: both sides then turn with it and the spiders rest.

Flexible, each mesh is a spring along the tangent of the mean cone radius r_side of the side gear
(r_spider = r_side/ρ on the spider): the flanks' relative displacement is
δ = r_side·(θ_side − θ_case) ∓ r_spider·ψ [m], the rigid constraint times r_spider (the
torsional model of a bevel mesh at its mean radius; Niemann & Winter, Maschinenelemente III,
1983, §24.2, the bevel pair's equivalent spur gear at the mean cone distance).
"""

from __future__ import annotations

from dataclasses import dataclass

from .elements import Coupling, Inertia, LinearMesh, Linkage, Weld


@dataclass(frozen=True)
class Differential:
    """``case``, ``left``, ``right``: DOF names. ``spiders`` N of spin inertia
    ``spider_inertia`` [kg·m²] each; ``ratio`` ρ = r_side/r_spider [-]; ``locked``: a weld
    between the left side gear and the case. ``mesh_stiffness`` [N/m] at the side gears' mean
    radius ``side_radius`` [m] makes the meshes flexible (None: rigid)."""

    name: str
    case: str
    left: str
    right: str
    spiders: int
    spider_inertia: float
    ratio: float
    locked: bool = False
    mesh_stiffness: float | None = None
    side_radius: float | None = None

    def spider_names(self) -> tuple[str, ...]:
        """The spiders' nodes ``<name>.s1 … <name>.sN``."""
        return tuple(f"{self.name}.s{i}" for i in range(1, self.spiders + 1))

    def elements(self) -> tuple[tuple[Inertia, ...], tuple[Coupling, ...]]:
        """The spiders' nodes, their 2N mesh constraints, and the lock's weld if locked."""
        rho = self.ratio
        inertias, couplings = [], []
        for k, spider in enumerate(self.spider_names(), start=1):
            inertias.append(Inertia(spider, self.spider_inertia, f"{self.name} spider {k}"))
            group = f"{self.name}: side-spider meshes"
            for side, node, sign in (("left", self.left, -1.0), ("right", self.right, 1.0)):
                name, nodes = f"{self.name} {side}-spider {k}", (node, self.case, spider)
                if self.mesh_stiffness is None or self.side_radius is None:
                    couplings.append(Linkage(name, nodes, (rho, -rho, sign), group))
                else:
                    r = self.side_radius
                    values = (r, -r, sign * r / rho)
                    couplings.append(
                        LinearMesh(name, nodes, values, self.mesh_stiffness, 0.0, group)
                    )
        if self.locked:
            couplings.append(Weld(f"{self.name} lock", self.left, self.case, f"{self.name} lock"))
        return tuple(inertias), tuple(couplings)

    def notes(self) -> tuple[str, ...]:
        """Lines for ``validate``: the kinematics of the open or locked differential."""
        if self.locked:
            return (
                f"differential {self.name!r} locked: ω_{self.left} = ω_{self.right} = "
                f"ω_{self.case}; the spiders rest",
            )
        kind = "rigid" if self.mesh_stiffness is None else "flexible"
        return (
            f"differential {self.name!r} open ({kind} meshes): ω_{self.left} + ω_{self.right} = "
            f"2·ω_{self.case}; {self.spiders} spiders spin ψ̇ = {self.ratio / 2:.6g}·"
            f"(ω_{self.left} − ω_{self.right})",
        )
