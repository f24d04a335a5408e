"""Physical quantities written as strings in configs, e.g. ``"18.30 mm"`` or ``"1838 N*m/rad"``.

A deliberately small parser: SI base dimensions (kg, m, s) plus the plane angle (rad) kept as a
dimension of its own, so that a torque (N·m) is never taken for a torsional stiffness (N·m/rad).
It replaces pint for one reason: pint costs ~0.3 s of import on every CLI start.
"""

from __future__ import annotations

import functools
import math
import re

# dimension exponents: (kg, m, s, rad)
Dim = tuple[int, int, int, int]

_UNITS: dict[str, tuple[float, Dim]] = {
    "kg": (1.0, (1, 0, 0, 0)),
    "g": (1e-3, (1, 0, 0, 0)),
    "t": (1e3, (1, 0, 0, 0)),
    "m": (1.0, (0, 1, 0, 0)),
    "cm": (1e-2, (0, 1, 0, 0)),
    "mm": (1e-3, (0, 1, 0, 0)),
    "um": (1e-6, (0, 1, 0, 0)),
    "km": (1e3, (0, 1, 0, 0)),
    "s": (1.0, (0, 0, 1, 0)),
    "ms": (1e-3, (0, 0, 1, 0)),
    "min": (60.0, (0, 0, 1, 0)),
    "h": (3600.0, (0, 0, 1, 0)),
    "N": (1.0, (1, 1, -2, 0)),
    "kN": (1e3, (1, 1, -2, 0)),
    "MN": (1e6, (1, 1, -2, 0)),
    "J": (1.0, (1, 2, -2, 0)),
    "Pa": (1.0, (1, -1, -2, 0)),
    "kPa": (1e3, (1, -1, -2, 0)),
    "MPa": (1e6, (1, -1, -2, 0)),
    "GPa": (1e9, (1, -1, -2, 0)),
    "rad": (1.0, (0, 0, 0, 1)),
    "mrad": (1e-3, (0, 0, 0, 1)),
    "deg": (math.pi / 180.0, (0, 0, 0, 1)),
    "rev": (2.0 * math.pi, (0, 0, 0, 1)),
    "Hz": (1.0, (0, 0, -1, 0)),
    "kHz": (1e3, (0, 0, -1, 0)),
    "rpm": (2.0 * math.pi / 60.0, (0, 0, -1, 1)),
}

# Named dimensions that config fields ask for, with the SI unit they are stored in.
DIMENSIONS: dict[str, tuple[Dim, str]] = {
    "inertia": ((1, 2, 0, 0), "kg*m^2"),
    "length": ((0, 1, 0, 0), "m"),
    "torsional_stiffness": ((1, 2, -2, -1), "N*m/rad"),
    "linear_stiffness": ((1, 0, -2, 0), "N/m"),
    "torsional_damping": ((1, 2, -1, -1), "N*m*s/rad"),
    "linear_damping": ((1, 0, -1, 0), "N*s/m"),
    "torque": ((1, 2, -2, 0), "N*m"),
    "angle": ((0, 0, 0, 1), "rad"),
    "frequency": ((0, 0, -1, 0), "Hz"),
    "angular_speed": ((0, 0, -1, 1), "rad/s"),
    "speed": ((0, 1, -1, 0), "m/s"),
    "force": ((1, 1, -2, 0), "N"),
    "mass": ((1, 0, 0, 0), "kg"),
    "pressure": ((1, -1, -2, 0), "Pa"),
    "density": ((1, -3, 0, 0), "kg/m^3"),
    "quadratic_damping": ((1, -1, 0, 0), "N*s^2/m^2"),
    "dimensionless": ((0, 0, 0, 0), "1"),
}

_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_QUANTITY = re.compile(rf"^\s*({_NUMBER})\s*(.*?)\s*$")
_TOKEN = re.compile(r"([*/]?)\s*([A-Za-z]+)(?:\^?(-?\d+))?")
_SUPERSCRIPT = str.maketrans({"²": "2", "³": "3", "·": "*", "⁻": "-", "¹": "1", "⁴": "4"})
_SPACED_OPERATOR = re.compile(r"\s*([*/^])\s*")


class UnitError(ValueError):
    """A quantity string cannot be parsed or has the wrong dimension."""


class _UnknownUnit(UnitError):
    def __init__(self, name: str) -> None:
        super().__init__(f"unknown unit {name!r}; known units: {', '.join(sorted(_UNITS))}")
        self.name = name


@functools.lru_cache(maxsize=4096)
def _parse_unit(text: str) -> tuple[float, Dim]:
    """Scale factor to SI and dimension of a unit expression such as ``N*m/rad`` (cached: a
    config writes the same few units many times).

    Factors join with ``*``, a space or ``·``; powers are ``^2``, ``2`` or ``²``. Every factor
    after a ``/`` is in the denominator (``N*m/rad*s`` is N·m/(rad·s), not N·m·s/rad), and the
    dimension check of :func:`parse_quantity` refuses such a misreading rather than scaling it.
    """
    original = text
    text = _SPACED_OPERATOR.sub(r"\1", text.translate(_SUPERSCRIPT)).replace(" ", "*")
    scale, dim = 1.0, [0, 0, 0, 0]
    pos, sign = 0, 1
    while pos < len(text):
        match = _TOKEN.match(text, pos)
        if not match or match.end() == pos:
            raise UnitError(f"cannot read unit {original!r}")
        op, name, power = match.groups()
        if op == "/":
            sign = -1
        elif op == "*" and pos == 0:
            raise UnitError(f"cannot read unit {original!r}")
        if name not in _UNITS:
            raise _UnknownUnit(name)
        factor, unit_dim = _UNITS[name]
        exponent = sign * (int(power) if power else 1)
        try:
            scale *= factor**exponent
        except OverflowError:
            raise UnitError(f"unit {original!r}: exponent {exponent} is out of range") from None
        dim = [d + exponent * u for d, u in zip(dim, unit_dim, strict=True)]
        pos = match.end()
    return scale, (dim[0], dim[1], dim[2], dim[3])


def _splits(name: str) -> list[list[str]]:
    """Every reading of ``name`` as known unit symbols run together (``Nms``: N m s, N ms), or
    as one symbol with a case slip (``hz``: Hz)."""
    out = [[name]] if name in _UNITS else [[u] for u in _UNITS if u.lower() == name.lower()]
    for cut in range(len(name) - 1, 0, -1):
        if name[:cut] in _UNITS:
            out += [[name[:cut], *rest] for rest in _splits(name[cut:])]
    return out


def _near_miss(text: str, expected: Dim) -> str | None:
    """``text`` with its unknown factors repaired so that it has dimension ``expected``:
    ``Nm/rad`` -> ``N*m/rad``, ``kgm^2`` -> ``kg*m^2``, ``hz`` -> ``Hz``; None if no repair fits."""
    readings = [""]
    pos = 0
    text = _SPACED_OPERATOR.sub(r"\1", text.translate(_SUPERSCRIPT)).replace(" ", "*")
    while pos < len(text):
        match = _TOKEN.match(text, pos)
        if not match or match.end() == pos:
            return None
        op, name, power = match.groups()
        tail = f"^{power}" if power else ""
        readings = [r + op + "*".join(parts) + tail for r in readings for parts in _splits(name)]
        if not readings or len(readings) > 64:
            return None
        pos = match.end()
    for reading in readings:
        try:
            if _parse_unit(reading)[1] == expected:
                return reading
        except UnitError:
            continue
    return None


def parse_quantity(value: object, dimension: str) -> float:
    """Return ``value`` in SI units of ``dimension`` (a key of :data:`DIMENSIONS`).

    Numbers are taken as already in SI. Strings are ``"<number> <unit>"``.
    """
    si = DIMENSIONS[dimension][1]
    if isinstance(value, bool):
        raise UnitError(f"expected a number or a quantity in {si}, got {value!r}")
    if isinstance(value, int | float):
        return float(value)
    if not isinstance(value, str):
        raise UnitError(f"expected a number or a quantity in {si}, got {type(value).__name__}")
    return _parse_text(value, dimension)


@functools.lru_cache(maxsize=8192)
def _parse_text(value: str, dimension: str) -> float:
    """:func:`parse_quantity` of a string (cached: a config writes the same values often)."""
    expected, si = DIMENSIONS[dimension]
    match = _QUANTITY.match(value)
    if not match:
        raise UnitError(f"expected '<number> <unit>' with a unit of {si}, got {value!r}")
    number, unit = float(match.group(1)), match.group(2)
    if not unit:
        return number
    try:
        scale, dim = _parse_unit(unit)
    except _UnknownUnit as exc:
        fix = _near_miss(unit, expected)
        if fix is None:
            raise
        raise UnitError(
            f"unknown unit {exc.name!r} in {unit!r}; did you mean {fix!r}? "
            f"Known units: {', '.join(sorted(_UNITS))}"
        ) from None
    if dim != expected:
        what = dimension.replace("_", " ")
        article = "an" if what[0] in "aeiou" else "a"
        raise UnitError(f"unit {unit!r} is not {article} {what} (expected {si})")
    return number * scale
