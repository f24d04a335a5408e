"""The paper's printed values (Yoon & Lee 2013, Tables 4-6) as reference data, and the check of
computed values against them.

The printed values are what the computation is compared with, never results: every number the
tool reports is computed. A computed value agrees when it rounds to the printed digits. Where it
does not and the difference has been traced to the paper, :data:`TRACED` holds the explanation
and the value the computation is expected to round to instead; anything else is a failure.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Literal

from .compare import DmfComparison, ReductionComparison
from .sweep import ClutchSweep


@dataclass(frozen=True)
class Printed:
    """One printed cell. value None is the paper's '-' (no such mode). decimals: digits printed."""

    key: str
    table: str
    row: str
    column: str
    value: float | None
    decimals: int


PRINTED: tuple[Printed, ...] = (
    Printed("table4.6dof.f1", "Table 4", "f1", "6-DOF", 7.6, 1),
    Printed("table4.6dof.f2", "Table 4", "f2", "6-DOF", 60.6, 1),
    Printed("table4.6dof.f3", "Table 4", "f3", "6-DOF", 273.0, 0),
    Printed("table4.14dof.f1", "Table 4", "f1", "14-DOF", 7.6, 1),
    Printed("table4.14dof.f2", "Table 4", "f2", "14-DOF", 60.8, 1),
    Printed("table4.14dof.f3", "Table 4", "f3", "14-DOF", 272.0, 0),
    Printed("table5.smf.surging", "Table 5", "Driveline surging mode", "SMF", 7.6, 1),
    Printed("table5.smf.flywheel", "Table 5", "Flywheel mode", "SMF", None, 1),
    Printed("table5.smf.clutch", "Table 5", "Clutch spring mode", "SMF", 60.6, 1),
    Printed("table5.dmf.surging", "Table 5", "Driveline surging mode", "DMF", 7.1, 1),
    Printed("table5.dmf.flywheel", "Table 5", "Flywheel mode", "DMF", 22.9, 1),
    Printed("table5.dmf.clutch", "Table 5", "Clutch spring mode", "DMF", 124.0, 0),
    Printed("table6.k_c3", "Table 6", "clutch mode", "k_c3 = 595.8", 40.6, 1),
    Printed("table6.k_c4", "Table 6", "clutch mode", "k_c4 = 1838", 60.6, 1),
    Printed("table6.30:70", "Table 6", "clutch mode", "k_c3:k_c4 = 30:70", 55.6, 1),
    Printed("table6.20:80", "Table 6", "clutch mode", "k_c3:k_c4 = 20:80", 57.3, 1),
    Printed("table6.10:90", "Table 6", "clutch mode", "k_c3:k_c4 = 10:90", 59.0, 1),
)

#: Table 6's time shares x (fraction in the softer stage k_c3) and its measurement [Hz].
TABLE6_SHARES: tuple[tuple[str, float], ...] = (("30:70", 0.3), ("20:80", 0.2), ("10:90", 0.1))
TABLE6_MEASURED_HZ = 60.0


@dataclass(frozen=True)
class Traced:
    """A printed value the computation does not round to, with the reason found in the paper.

    expected : what the computed value rounds to (at the printed digits) under our reading.
    """

    key: str
    expected: str
    explanation: str


TRACED: tuple[Traced, ...] = (
    Traced(
        "table4.14dof.f2",
        "60.7",
        "The 14-DOF model gives 60.747 Hz, which rounds to 60.7. The printed 60.8 is what rounding "
        "twice gives (60.747 -> 60.75 -> 60.8). Rounding twice leaves every other cell of Table 4 "
        "as printed (7.600 -> 7.60 -> 7.6, 272.465 -> 272.47 -> 272, 7.609 -> 7.61 -> 7.6, "
        "60.603 -> 60.60 -> 60.6, 272.806 -> 272.81 -> 273), so the paper most likely rounded a "
        "two-decimal value once more.",
    ),
    Traced(
        "table5.dmf.flywheel",
        "22.8",
        "The 7-DOF DMF model gives 22.839 Hz (the 15-DOF model with the DMF 22.842 Hz), which "
        "rounds to 22.8, and rounding twice does not lift it (22.839 -> 22.84 -> 22.8). No reading "
        "of the DMF data that keeps 7.1 and 124 Hz prints 22.9: it needs k_f >= 562.85 N*m/rad "
        "(printed 562.1) or I_fb <= 0.2995 I_f (0.3 I_f). The paper itself calls the mode 23 Hz "
        "in its Fig 8 discussion; we take 22.9 for a rounding slip of 22.84.",
    ),
    Traced(
        "table6.30:70",
        "55.5",
        "k_eff = 0.3 k_c3 + 0.7 k_c4 = 1465.34 N*m/rad gives 55.542 Hz, which rounds to 55.5. The "
        "same reading reproduces the 20:80 and 10:90 columns (57.296, 58.981 Hz); the 14-DOF model "
        "(55.67, 57.43, 59.12 Hz), a compliance average (50.42 Hz), a frequency average (54.59 Hz) "
        "and a period average (52.78 Hz) miss every column. The printed 55.6 needs "
        "k_eff >= 1465.90 N*m/rad (a share of 29.95 % in k_c3), e.g. k_eff rounded up to "
        "1466 N*m/rad; we take it for a rounding slip of 55.54.",
    ),
)

#: Readings of the paper's inputs (not of its results) that the tables force on us.
READINGS: tuple[tuple[str, str], ...] = (
    (
        "DMF inertias (Sec 3.3)",
        "The text gives I_fa = 0.7 I_f and I_fb = 0.7 I_f. With the second mass at 0.7 I_f the "
        "7-DOF model gives 6.5, 17.9 and 115 Hz; with I_fb = 0.3 I_f (the two masses summing to "
        "I_f) it gives 7.1, 22.8 and 124 Hz, Table 5's 7.1, 22.9 and 124 Hz but for the traced "
        "22.9. configs/paper.yaml carries 0.3.",
    ),
    (
        "Clutch stages (Sec 3.4, Fig 9)",
        "k_c3 = 595.8 and k_c4 = 1838 N*m/rad are the third and fourth stages; k_c4 is the linear "
        "k_C of Table 1. Time share x in k_c3 gives k_eff = x k_c3 + (1 - x) k_c4.",
    ),
    (
        "Reduced model (Sec 2.2)",
        "Table 5 and Table 6 are computed with the reduced model (their SMF / k_c4 columns are the "
        "6-DOF 7.6 and 60.6 Hz of Table 4).",
    ),
)

Status = Literal["match", "traced", "unexplained", "stale"]


@dataclass(frozen=True)
class Check:
    """A printed value against the computed one.

    status : 'match' (rounds to the print), 'traced' (differs as :data:`TRACED` explains),
    'unexplained' (differs, no or another explanation), 'stale' (explained but now matches).
    """

    printed: Printed
    computed: float | None
    status: Status
    explanation: str

    @property
    def ok(self) -> bool:
        return self.status in ("match", "traced")

    @property
    def difference(self) -> float | None:
        """computed − printed [Hz], None where either is absent."""
        if self.computed is None or self.printed.value is None:
            return None
        return self.computed - self.printed.value


def rounded(value: float | None, decimals: int) -> str:
    """``value`` as printed with ``decimals`` digits ('-' for an absent value)."""
    return "-" if value is None else f"{value:.{decimals}f}"


def check(computed: Mapping[str, float | None]) -> tuple[Check, ...]:
    """Check every printed value; a key missing from ``computed`` is 'unexplained'."""
    traced = {t.key: t for t in TRACED}
    out = []
    for p in PRINTED:
        value = computed.get(p.key)
        missing = p.key not in computed
        agrees = not missing and rounded(value, p.decimals) == rounded(p.value, p.decimals)
        t = traced.get(p.key)
        if agrees:
            status: Status = "stale" if t else "match"
            text = f"explained as a difference, but now matches: {t.explanation}" if t else ""
        elif t is not None and rounded(value, p.decimals) == t.expected:
            status, text = "traced", t.explanation
        else:
            status = "unexplained"
            text = "not computed" if missing else "differs from the print; no explanation"
        out.append(Check(p, value, status, text))
    return tuple(out)


def computed_values(
    reduction: ReductionComparison, dmf: DmfComparison, sweep: ClutchSweep
) -> dict[str, float | None]:
    """The computed counterpart of every printed value, keyed as :data:`PRINTED`.

    Table 4: the first three elastic modes of the reduced and the full model (paired by MAC).
    Table 5: the modes it names, from ``dmf`` (reduced SMF and DMF models). Table 6: the clutch
    mode of each row of ``sweep``, whose rows are k_c3, k_c4, then the shares in Table 6's order.
    """
    values: dict[str, float | None] = {}
    for k, pair in enumerate(reduction.elastic_pairs(3), start=1):
        values[f"table4.6dof.f{k}"] = pair.reduced_hz
        values[f"table4.14dof.f{k}"] = pair.full_hz
    for named, key in zip(dmf.named, ("surging", "flywheel", "clutch"), strict=True):
        values[f"table5.smf.{key}"] = named.smf_hz
        values[f"table5.dmf.{key}"] = named.dmf_hz
    keys = ["table6.k_c3", "table6.k_c4"] + [f"table6.{name}" for name, _ in TABLE6_SHARES]
    for key, row in zip(keys, sweep.rows, strict=True):
        values[key] = row.clutch_hz
    return values
