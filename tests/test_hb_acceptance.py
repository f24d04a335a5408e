"""`drivetrain nlfrf configs/clearance_oscillator.yaml --json`: the issue's exact numbers through
the CLI (folds, grazing, three coexisting solutions), with the oscillator's own damper acting in
free flight as well as in contact (analysis/time/model.py: only modal damping has a mesh share)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from drivetrain_cli.cli import app

ROOT = Path(__file__).resolve().parents[1]
ZETA, F_A, F_M = 0.05, 0.02, 0.1


@pytest.fixture(scope="module")
def document() -> dict:
    config = ROOT / "configs/clearance_oscillator.yaml"
    result = CliRunner().invoke(app, ["nlfrf", str(config), "--json", "--no-plots"])
    assert result.exit_code == 0, result.stderr
    return json.loads(result.stdout)


def test_two_folds_where_the_jumps_are(document: dict) -> None:
    folds = sorted(2 * math.pi * f for f in document["folds_hz"])
    assert len(folds) == 2
    assert folds[0] == pytest.approx(0.798, abs=0.005)  # the separating branch ends
    assert folds[1] == pytest.approx(0.909, abs=0.005)  # the up-sweep jump


def test_grazing_is_the_closed_form(document: dict) -> None:
    # contact is first lost where the linear amplitude reaches the static deflection:
    # |1 − Ω² + 2iζΩ| = F_a/F_m
    from scipy.optimize import brentq

    def excess(w: float) -> float:
        return abs(1 - w**2 + 2j * ZETA * w) - F_A / F_M

    exact = brentq(excess, 0.8, 1.0)
    assert exact == pytest.approx(0.90649, abs=1e-5)
    grazing = [2 * math.pi * f for f in document["grazing_hz"]]
    assert min(abs(g - exact) for g in grazing) < 1e-4 * exact


def test_three_solutions_at_0_85(document: dict) -> None:
    found = []
    for branch in document["branches"]:
        w = 2 * math.pi * np.array(branch["frequency_hz"])
        a = np.array(branch["amplitude"]["x"])
        stable = np.array(branch["stable"])
        for i in np.flatnonzero((w[:-1] - 0.85) * (w[1:] - 0.85) <= 0.0):
            if w[i] != w[i + 1]:
                t = (0.85 - w[i]) / (w[i + 1] - w[i])
                found.append((a[i] + t * (a[i + 1] - a[i]), bool(stable[i] and stable[i + 1])))
    found.sort()
    assert len(found) == 3
    (low, s_low), (mid, s_mid), (high, s_high) = found
    assert s_low and s_high and not s_mid
    linear = F_A / abs(1 - 0.85**2 + 2j * ZETA * 0.85)  # in contact: the linear FRF
    assert low == pytest.approx(linear, rel=0.02) and linear == pytest.approx(0.06891, rel=1e-3)
    assert high == pytest.approx(0.2163, rel=0.02)
    assert low < mid < high


def test_an_rpm_sweep_of_a_sources_config_is_refused_not_misread(tmp_path: Path) -> None:
    """The harmonic balance takes every source at its DOF with its phase (tests/
    test_nlfrf_sources.py), but the P2 hybrid's orders (1/3 of the wheels behind the gear, up
    to 48 of the rotor) have no common base within 60 harmonics: refused, the orders named."""
    config = ROOT / "configs/p2_hybrid.yaml"
    result = CliRunner().invoke(
        app, ["nlfrf", str(config), "--rpm", "1000:3000", "--out", str(tmp_path / "o")]
    )
    assert result.exit_code == 2
    assert "0.333333, 2, 4, 24, 48" in result.stderr and "no common base" in result.stderr
    assert not (tmp_path / "o").exists()
