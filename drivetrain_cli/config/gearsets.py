"""Config sections of the gear sets with three shafts: planetary sets and differentials.

``network.gearsets`` lists them; each names its members (DOFs of ``network.inertias``, or
``ground`` for a braked member) and compiles into the model elements of
:mod:`drivetrain_cli.model.planetary` and :mod:`drivetrain_cli.model.differential`
(each entry's ``model()``).
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from ..model.differential import Differential
from ..model.elements import GROUND
from ..model.planetary import PlanetarySet
from .network_elements import DOF_NAME
from .quantities import (
    AngleOrZero,
    InertiaQ,
    Length,
    LinearDamping,
    LinearStiffness,
    MassOrZero,
    Strict,
)
from .simulate import Backlash

Count = Annotated[int, Field(ge=1, le=64)]


class PlanetTeeth(Strict):
    """Tooth counts of sun and ring; with the module m, pitch radii r = m·z/2."""

    sun: Annotated[int, Field(ge=1, le=1000)]
    ring: Annotated[int, Field(ge=1, le=1000)]


class PlanetRadii(Strict):
    """Pitch radii of sun and ring [m]."""

    sun: Length
    ring: Length


class Planets(Strict):
    """The planets: how many, each one's mass [kg] (its orbit) and spin inertia [kg·m²]."""

    count: Count
    mass: MassOrZero = Field(description="mass of one planet m_p [kg]: N·m_p·r_c² on the carrier")
    inertia: InertiaQ = Field(description="spin inertia J_p of one planet about its axis [kg·m²]")


class NetPlanetary(Strict):
    """A simple planetary set (sun, internal ring, carrier, N planets); members are DOFs or
    ``ground``. Rigid (``rigid: true``: Willis' relation) or with both mesh stiffnesses."""

    type: Literal["planetary"]
    name: str = Field(pattern=DOF_NAME, description="name; the planets are <name>.p1 … <name>.pN")
    sun: str
    ring: str
    carrier: str
    teeth: PlanetTeeth | None = Field(None, description="tooth counts; needs 'module'")
    module: Length | None = Field(None, description="module m [m]: r = m·z/2")
    radii: PlanetRadii | None = Field(None, description="pitch radii, instead of teeth and module")
    planets: Planets
    rigid: bool = False
    sun_mesh: LinearStiffness | None = Field(None, description="sun-planet mesh stiffness [N/m]")
    ring_mesh: LinearStiffness | None = Field(None, description="ring-planet mesh stiffness [N/m]")
    mesh_damping: LinearDamping = Field(0.0, description="damping of each mesh [N·s/m]")
    pressure_angle: AngleOrZero = Field(
        0.0, description="pressure angle α: the meshes act on the base radii r·cos α"
    )
    sun_backlash: Backlash = Field(
        None, description="total flank clearance of each sun-planet mesh [m] (simulate only)"
    )
    ring_backlash: Backlash = Field(
        None, description="total flank clearance of each ring-planet mesh [m] (simulate only)"
    )

    @model_validator(mode="after")
    def _complete(self) -> NetPlanetary:
        if (self.teeth is None) == (self.radii is None):
            raise ValueError("give 'teeth' (with 'module') or 'radii', one of them")
        if self.teeth is not None and self.module is None:
            raise ValueError("'teeth' needs the 'module' [m], e.g. '2 mm'")
        if self.radii is not None and self.module is not None:
            raise ValueError("'module' goes with 'teeth', not with 'radii'")
        sun, ring = self.pitch_radii()
        if not ring > sun:
            raise ValueError(f"the ring ({ring:g} m) must be larger than the sun ({sun:g} m)")
        stiff = [k for k in ("sun_mesh", "ring_mesh") if getattr(self, k) is not None]
        if self.rigid and stiff:
            raise ValueError(
                f"a planetary takes 'rigid: true' or mesh stiffnesses, not both ({stiff[0]})"
            )
        if not self.rigid and len(stiff) < 2:
            raise ValueError("a planetary needs 'sun_mesh' and 'ring_mesh' [N/m], or 'rigid: true'")
        lash = [k for k in ("sun_backlash", "ring_backlash") if getattr(self, k)]
        if self.rigid and lash:
            raise ValueError(
                f"{lash[0]} needs flexible meshes (sun_mesh and ring_mesh): a rigid mesh has "
                "no flanks to separate"
            )
        if not self.pressure_angle < 1.5:
            raise ValueError("pressure_angle must be below 1.5 rad (about 86 deg)")
        members = [m for m in (self.sun, self.ring, self.carrier) if m != GROUND]
        if len(set(members)) < len(members):
            raise ValueError(
                "sun, ring and carrier must be different DOFs; clutch them with a weld"
            )
        return self

    def pitch_radii(self) -> tuple[float, float]:
        """(r_s, r_r) [m]."""
        if self.radii is not None:
            return self.radii.sun, self.radii.ring
        assert self.teeth is not None and self.module is not None
        return self.module * self.teeth.sun / 2.0, self.module * self.teeth.ring / 2.0

    def members(self) -> dict[str, str]:
        return {"sun": self.sun, "ring": self.ring, "carrier": self.carrier}

    def model(self) -> PlanetarySet:
        sun, ring = self.pitch_radii()
        p = self.planets
        return PlanetarySet(
            self.name,
            self.sun,
            self.ring,
            self.carrier,
            sun,
            ring,
            p.count,
            p.mass,
            p.inertia,
            self.sun_mesh,
            self.ring_mesh,
            self.mesh_damping,
            self.pressure_angle,
            self.sun_backlash or 0.0,
            self.ring_backlash or 0.0,
        )


class Spiders(Strict):
    """The differential's spiders (bevel pinions on the cross-pin)."""

    count: Count
    inertia: InertiaQ = Field(description="spin inertia of one spider about its pin [kg·m²]")
    ratio: Annotated[float, Field(gt=0.0, le=100.0, allow_inf_nan=False)] = Field(
        description="r_side/r_spider [-]: the spiders spin (ω_L − ω_R)/2·ratio"
    )


class NetDifferential(Strict):
    """An open bevel differential (ω_L + ω_R = 2·ω_case), or locked (``locked: true``)."""

    type: Literal["differential"]
    name: str = Field(pattern=DOF_NAME, description="name; the spiders are <name>.s1 … <name>.sN")
    case: str
    left: str
    right: str
    spiders: Spiders
    locked: bool = Field(False, description="the differential lock: both sides turn with the case")
    mesh_stiffness: LinearStiffness | None = Field(
        None, description="side-spider mesh stiffness [N/m] at the mean radius (none: rigid)"
    )
    side_radius: Length | None = Field(
        None, description="mean cone radius of the side gears [m], for flexible meshes"
    )

    @model_validator(mode="after")
    def _distinct(self) -> NetDifferential:
        if (self.mesh_stiffness is None) != (self.side_radius is None):
            raise ValueError("flexible meshes need both 'mesh_stiffness' and 'side_radius'")
        members = [self.case, self.left, self.right]
        if GROUND in members:
            raise ValueError("a differential's case and side gears are DOFs, not 'ground'")
        if len(set(members)) < 3:
            raise ValueError("case, left and right must be three different DOFs")
        return self

    def members(self) -> dict[str, str]:
        return {"case": self.case, "left": self.left, "right": self.right}

    def model(self) -> Differential:
        s = self.spiders
        return Differential(
            self.name,
            self.case,
            self.left,
            self.right,
            s.count,
            s.inertia,
            s.ratio,
            self.locked,
            self.mesh_stiffness,
            self.side_radius,
        )


NetGearSet = Annotated[NetPlanetary | NetDifferential, Field(discriminator="type")]
