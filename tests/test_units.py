"""The quantity parser of drivetrain_cli.units: SI conversion and dimension checks."""

from __future__ import annotations

import math
import re

import pytest

from drivetrain_cli.units import DIMENSIONS, UnitError, parse_quantity


@pytest.mark.parametrize(
    ("text", "dimension", "si"),
    [
        ("18.30 mm", "length", 18.30e-3),
        ("1.8e1mm", "length", 18.0e-3),
        ("2 cm", "length", 0.02),
        ("0.5 m", "length", 0.5),
        ("2.7e8 N/m", "linear_stiffness", 2.7e8),
        ("270 kN/m", "linear_stiffness", 2.7e5),
        ("0.138 kg*m^2", "inertia", 0.138),
        ("0.138 kg·m²", "inertia", 0.138),
        ("0.138 kg m^2", "inertia", 0.138),
        ("0.138 kg*m2", "inertia", 0.138),
        ("138 g*m^2", "inertia", 0.138),
        ("1380 kg*cm^2", "inertia", 0.138),
        ("1838 N*m/rad", "torsional_stiffness", 1838.0),
        ("1838 N m / rad", "torsional_stiffness", 1838.0),
        ("1838 N·m/rad", "torsional_stiffness", 1838.0),
        ("1838 J/rad", "torsional_stiffness", 1838.0),
        ("1 N*m/deg", "torsional_stiffness", 180.0 / math.pi),
        ("1.838 kN*m/rad", "torsional_stiffness", 1838.0),
        ("2 N*m*s/rad", "torsional_damping", 2.0),
        ("2 N*s/m", "linear_damping", 2.0),
        ("3 kg*m^2/s/rad", "torsional_damping", 3.0),  # everything after '/' divides
        ("1 kg*m*s⁻²*m/rad", "torsional_stiffness", 1.0),
        ("5 deg", "angle", math.radians(5.0)),
        ("1 rev", "angle", 2.0 * math.pi),
        ("20 mrad", "angle", 0.02),
        ("60 Hz", "frequency", 60.0),
        ("120 N*m", "torque", 120.0),
    ],
)
def test_good_strings(text: str, dimension: str, si: float) -> None:
    assert parse_quantity(text, dimension) == pytest.approx(si, rel=1e-14)


@pytest.mark.parametrize("value", [0.138, 7, -2.5, 1e300])
def test_numbers_are_si(value: float) -> None:
    assert parse_quantity(value, "inertia") == float(value)


def test_bare_number_string_is_si() -> None:
    assert parse_quantity("  2.5e-3 ", "inertia") == 2.5e-3


@pytest.mark.parametrize(
    ("value", "dimension", "words"),
    [
        ("1838 N*m", "torsional_stiffness", "not a torsional stiffness"),  # a torque
        ("1838 N*m/rad", "torque", "not a torque"),
        ("18.30 kg", "length", "not a length"),
        ("60 rpm", "frequency", "not a frequency"),  # an angular speed
        ("2.7e8 N/m", "torsional_stiffness", "not a torsional stiffness"),
        ("18 inch", "length", "unknown unit 'inch'"),
        ("1 Nm/rad", "torsional_stiffness", "unknown unit 'Nm'"),
        ("18 mm^", "length", "cannot read unit"),
        ("18 mm/", "length", "cannot read unit"),
        ("18 *mm", "length", "cannot read unit"),
        ("18 N//m", "linear_stiffness", "cannot read unit"),
        ("1.5.3 mm", "length", "cannot read unit"),
        ("1 km^400", "length", "out of range"),
        ("mm", "length", "expected '<number> <unit>'"),
        ("", "length", "expected '<number> <unit>'"),
        ("nan", "length", "expected '<number> <unit>'"),
        ("inf mm", "length", "expected '<number> <unit>'"),
        (True, "length", "expected a number"),
        (None, "length", "expected a number"),
        ([1.0], "length", "expected a number"),
    ],
)
def test_bad_strings(value: object, dimension: str, words: str) -> None:
    with pytest.raises(UnitError, match=words.replace("*", r"\*").replace("^", r"\^")):
        parse_quantity(value, dimension)


def test_error_names_the_unit_as_written() -> None:
    with pytest.raises(UnitError, match=r"'N m / rad'"):
        parse_quantity("1 N m / rad", "torque")


def test_unit_error_is_a_value_error() -> None:
    assert issubclass(UnitError, ValueError)


@pytest.mark.parametrize("dimension", sorted(DIMENSIONS))
def test_every_si_unit_reads_back(dimension: str) -> None:
    """The SI unit each dimension is stored in parses to scale 1 (dimensionless is '1')."""
    si = DIMENSIONS[dimension][1]
    text = "4.5" if si == "1" else f"4.5 {si}"
    assert parse_quantity(text, dimension) == 4.5


def test_everything_after_a_slash_is_in_the_denominator() -> None:
    """N*m/rad*s reads N·m/(rad·s); asked for a torsional damping it is refused, not rescaled."""
    with pytest.raises(UnitError, match="is not a torsional damping"):
        parse_quantity("2 N*m/rad*s", "torsional_damping")
    assert parse_quantity("2 N*m*s/rad", "torsional_damping") == 2.0
    with pytest.raises(UnitError, match="is not a linear stiffness"):
        parse_quantity("3 kg/m/s^2", "linear_stiffness")  # kg/(m·s²); N/m is kg/s²


@pytest.mark.parametrize(
    ("text", "dimension", "fix"),
    [
        ("1838 Nm/rad", "torsional_stiffness", "N*m/rad"),
        ("120 Nm", "torque", "N*m"),
        ("0.1 kgm^2", "inertia", "kg*m^2"),
        ("0.1 kgm2", "inertia", "kg*m^2"),
        ("2 Nms/rad", "torsional_damping", "N*m*s/rad"),  # not N*ms: the dimension decides
        ("60 hz", "frequency", "Hz"),
        ("0.1 KG*m^2", "inertia", "kg*m^2"),
    ],
)
def test_near_miss_units_get_a_suggestion(text: str, dimension: str, fix: str) -> None:
    with pytest.raises(UnitError, match=rf"did you mean '{re.escape(fix)}'\?"):
        parse_quantity(text, dimension)
    assert parse_quantity(text.split()[0] + " " + fix, dimension) > 0.0


@pytest.mark.parametrize(("text", "dimension"), [("5 lb", "inertia"), ("1 Nm", "inertia")])
def test_no_suggestion_where_no_repair_fits(text: str, dimension: str) -> None:
    with pytest.raises(UnitError) as info:
        parse_quantity(text, dimension)
    assert "did you mean" not in str(info.value)


def test_a_spaced_product_is_no_near_miss() -> None:
    assert parse_quantity("0.1 kg m2", "inertia") == pytest.approx(0.1, rel=1e-15)


def test_khz_and_angular_speed() -> None:
    assert parse_quantity("0.5 kHz", "frequency") == 500.0
    assert parse_quantity("60 rpm", "angular_speed") == pytest.approx(2.0 * math.pi, rel=1e-15)


# --- the quantity types of config/quantities.py, in every section that writes a quantity --------


def test_frf_band_takes_units() -> None:
    """Before: `frf: {fmax: 500 Hz}` was refused while checks took `45 Hz`."""
    from drivetrain_cli.config.schema import FrfSpec

    spec = FrfSpec.model_validate({"fmin": "0.5 Hz", "fmax": "0.5 kHz"})
    assert (spec.fmin, spec.fmax) == (0.5, 500.0)
    assert FrfSpec.model_validate({"fmax": 200}).fmax == 200.0


def test_engine_speeds_take_units_and_bare_numbers_are_rpm() -> None:
    from drivetrain_cli.config.schema import Engine

    engine = Engine.model_validate(
        {
            "idle_rpm": "800 rpm",
            "max_rpm": f"{6000 * 2 * math.pi / 60} rad/s",
            "operating_rpm": [1800, "2500 rpm", "3000"],
            "harmonics": [{"order": 2, "table": [["1000 rpm", "50 N*m"], [2000, 80]]}],
        }
    )
    assert engine.idle_rpm == 800.0
    assert engine.max_rpm == pytest.approx(6000.0, rel=1e-14)
    assert engine.operating_rpm == [1800.0, 2500.0, 3000.0]
    assert engine.harmonics[0].table == [(1000.0, 50.0), (2000.0, 80.0)]


@pytest.mark.parametrize("bad", ["800 Hz", "-5 rpm", "fast", True])
def test_engine_speed_refused(bad: object) -> None:
    from pydantic import ValidationError

    from drivetrain_cli.config.schema import Engine

    with pytest.raises(ValidationError):
        Engine.model_validate({"idle_rpm": bad})


def test_checks_share_the_quantity_types() -> None:
    from drivetrain_cli.config import checks, quantities

    assert checks.RpmQ is quantities.Speed
    assert checks.FrequencyQ is quantities.Frequency
    assert checks.Percent is quantities.Percent


def test_check_speeds_take_rpm_and_one_over_minute() -> None:
    from pydantic import TypeAdapter

    from drivetrain_cli.config.checks import Check

    check = TypeAdapter(Check).validate_python(
        {"type": "order-clearance", "order": 2, "rpm": ["1000 1/min", "3000 rpm"]}
    )
    assert check.rpm == (1000.0, 3000.0)
