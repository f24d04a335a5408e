"""Sizes of a gear pair in one of three forms: two radii, teeth and centre distance, or a ratio
(or teeth) and one radius. Every template pair (either layout) reads its radii through here.

Pitch radii of a pair at centre distance a with z1 and z2 teeth, r_i = a·z_i/(z1 + z2) [m]: the
pitch circles roll on each other, so r2/r1 = z2/z1, and they touch, so r1 + r2 = a (Budynas &
Nisbett, *Shigley's Mechanical Engineering Design*, 9th ed., §13-3 and §13-5, d = m·z and
a = (d1 + d2)/2; Niemann & Winter, *Maschinenelemente* II, §21.1: the same holds for helical
and profile-shifted pairs with the operating pitch radii). The ratio form gives r2 = i·r1 with
i = r2/r1 = z2/z1 = ω1/ω2 [-].
"""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

Teeth = Annotated[
    tuple[Annotated[int, Field(ge=1, le=1000)], Annotated[int, Field(ge=1, le=1000)]],
    Field(description="tooth counts [z1, z2] of the pair, in the order of its radii"),
]
GearRatio = Annotated[
    float,
    Field(gt=0.0, le=1000.0, allow_inf_nan=False, description="r2/r1 = z2/z1 = ω1/ω2 [-]"),
]


def pair_radii(
    names: tuple[str, str],
    radii: tuple[float | None, float | None],
    teeth: tuple[int, int] | None,
    centre_distance: float | None,
    ratio: float | None,
    *,
    parallel: bool = True,
) -> tuple[float, float]:
    """Pitch radii (r1, r2) [m] from exactly one form; ValueError naming the forms otherwise.

    names : the fields of the two radii, e.g. ``("input_radius", "output_radius")``.
    radii : their values [m] (None: not given). teeth : [z1, z2] or None. centre_distance [m].
    ratio : r2/r1 [-]. parallel : False for a bevel or hypoid pair, which has no centre
    distance.
    """
    r1, r2 = radii
    given = [
        n
        for n, v in (
            (names[0], r1),
            (names[1], r2),
            ("teeth", teeth),
            ("centre_distance", centre_distance),
            ("ratio", ratio),
        )
        if v is not None
    ]
    if r1 is not None and r2 is not None and len(given) == 2:
        return r1, r2
    if parallel and teeth is not None and centre_distance is not None and len(given) == 2:
        z1, z2 = teeth
        return centre_distance * z1 / (z1 + z2), centre_distance * z2 / (z1 + z2)
    step = ratio if teeth is None else teeth[1] / teeth[0]
    if (ratio is None) != (teeth is None) and (r1 is None) != (r2 is None) and len(given) == 2:
        return (r1, r1 * step) if r1 is not None else (r2 / step, r2)  # type: ignore[operator]
    forms = [f"{names[0]} and {names[1]}"]
    if parallel:
        forms.append("teeth and centre_distance")
    forms.append(f"ratio (or teeth) with one of {names[0]} and {names[1]}")
    shown = ", ".join(given) or "nothing"
    extra = "" if parallel else " (a bevel or hypoid pair has no centre distance)"
    raise ValueError(
        f"give the gear size in exactly one form: {'; '.join(forms)}{extra}; given: {shown}"
    )
