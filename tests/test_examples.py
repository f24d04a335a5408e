"""Every script in examples/ runs as a notebook user would run it, and computes what it says;
the README's "Python API" section quotes the examples it shows verbatim."""

from __future__ import annotations

import csv
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import drivetrain_cli as dt

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
SCRIPTS = sorted(p.name for p in EXAMPLES.glob("*.py"))


def _blas_env() -> dict[str, str]:
    return {k: v for k, v in os.environ.items() if k.startswith(("OPENBLAS_", "OMP_", "MKL_"))}


def run_example(name: str, out: Path, cwd: Path) -> str:
    """Run ``examples/<name>`` with the test's python, from ``cwd``, writing into ``out``."""
    done = subprocess.run(
        [sys.executable, str(EXAMPLES / name), str(out)],
        cwd=cwd,
        capture_output=True,
        text=True,
        # the BLAS kernel settings pass through: the results are compared with this process's
        # to the last bit, and another kernel (OPENBLAS_CORETYPE) rounds differently
        env={"PATH": "", "MPLBACKEND": "Agg", "COLUMNS": "200", **_blas_env()},
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_every_example_is_tested() -> None:
    tested = {"paper_in_20_lines.py", "gear_sweep.py", "custom_network.py", "frf_export.py",
              "clutch_damper_tuning.py"}  # fmt: skip
    assert set(SCRIPTS) == tested | {"new_user_script.py"}


def test_clutch_damper_tuning(tmp_path: Path) -> None:
    """The tuned clutch spring's worst drag ratio, recomputed through the API, is the one
    printed; 5 % either side is worse (a min-max optimum); the DMF's is the API's."""
    run_example("clutch_damper_tuning.py", tmp_path / "out", tmp_path)
    got = json.loads((tmp_path / "out" / "clutch_damper_tuning.json").read_text())
    sys.path.insert(0, str(EXAMPLES))
    try:
        import clutch_damper_tuning as ex
    finally:
        sys.path.remove(str(EXAMPLES))
    k = got["clutch_stiffness_n_m_rad"]
    assert ex.worst(k, tmp_path) == pytest.approx(got["smf_worst_ratio"], rel=1e-12)
    assert got["tune_objective"] == pytest.approx(got["smf_worst_ratio"], rel=1e-9)
    assert ex.worst(1.05 * k, tmp_path) > got["smf_worst_ratio"]
    assert ex.worst(k / 1.05, tmp_path) > got["smf_worst_ratio"]
    assert got["smf_worst_ratio"] < got["original_worst_ratio"]
    dmf = ex.worst_ratios(ex.with_clutch(1838.0, tmp_path, True).variant(dmf=True))
    assert got["dmf"] == dmf and not got["smf_passes"] and not got["dmf_passes"]
    run = ex.with_clutch(k, tmp_path).variant(engaged="3").simulate("idle").runs[0]
    idle = max(s.drag_ratio for s in run.severity if s.drag_ratio is not None)
    assert got["smf_time"]["3"][0] == pytest.approx(idle, rel=1e-12)
    assert set(got["smf_time"]) == set(got["dmf_time"]) == set(got["smf"])


def test_paper_in_20_lines(tmp_path: Path) -> None:
    source = (EXAMPLES / "paper_in_20_lines.py").read_text()
    assert len(source.splitlines()) <= 20
    stdout = run_example("paper_in_20_lines.py", tmp_path / "out", tmp_path)
    files = {p.name for p in (tmp_path / "out").iterdir()}
    assert files == {"reduction_mobility.png", "frf.png", "dmf_transmissibility.png", "dmf.json"}
    paper = dt.load(ROOT / "configs" / "paper.yaml")
    saved = dt.load_results(tmp_path / "out" / "dmf.json")
    assert saved.to_dict() == paper.variant(reduced=True).dmf().to_dict()
    flat = " ".join(stdout.split())
    for row in paper.modes().table().rows:  # Table 4's frequencies, as the CLI prints them
        assert f"{row[1]:.3f}" in flat or row[1] == 0.0


def test_gear_sweep(tmp_path: Path) -> None:
    run_example("gear_sweep.py", tmp_path / "out", tmp_path)
    with (tmp_path / "out" / "gear_sweep.csv").open(newline="") as handle:
        rows = list(csv.DictReader(handle))
    car = dt.load(ROOT / "configs" / "six_speed.yaml")
    assert [r["gear"] for r in rows] == list(car.config.transmission.gears)
    surging = np.array([float(r["surging [Hz]"]) for r in rows])
    # a taller gear sees the vehicle through a smaller ratio: the surging mode rises
    assert np.all(np.diff(surging) > 0.0)
    for row in rows:
        modes = car.variant(engaged=int(row["gear"])).modes()
        assert float(row["surging [Hz]"]) == pytest.approx(
            modes.frequencies_hz[modes.select("surging")], abs=5e-4
        )
        saved = dt.load_results(tmp_path / "out" / f"modes_gear{row['gear']}.json")
        np.testing.assert_array_equal(saved.omega, modes.omega)


def test_custom_network_matches_a_hand_built_eigenproblem(tmp_path: Path) -> None:
    from scipy.linalg import eigh

    run_example("custom_network.py", tmp_path / "out", tmp_path)
    modes = dt.load_results(tmp_path / "out" / "modes.json")
    # M and K written out by hand: shafts k·[1, -1; -1, 1], the mesh kg·[Ra², Ra·Rb; Ra·Rb, Rb²]
    # (paper Eqs 13-19), DOFs engine, hub, pinion, wheel, load
    M = np.diag([0.20, 0.004, 0.002, 0.010, 2.5])
    K = np.zeros((5, 5))
    for i, j, k in ((0, 1, 900.0), (1, 2, 2.0e4), (3, 4, 5.0e3)):
        K[np.ix_([i, j], [i, j])] += k * np.array([[1.0, -1.0], [-1.0, 1.0]])
    ra, rb, kg = 0.025, 0.060, 3.0e8
    K[np.ix_([2, 3], [2, 3])] += kg * np.array([[ra * ra, ra * rb], [ra * rb, rb * rb]])
    lam = eigh(K, M, eigvals_only=True)
    expected = np.sqrt(np.clip(lam, 0.0, None)) / (2 * np.pi)
    expected[0] = 0.0
    np.testing.assert_allclose(modes.frequencies_hz, expected, rtol=1e-9, atol=1e-9)
    frf = dt.load_results(tmp_path / "out" / "frf.npz")
    assert frf.responses == ("hub", "load") and frf.frequencies_hz[0] == 1.0


def test_frf_export(tmp_path: Path) -> None:
    run_example("frf_export.py", tmp_path / "out", tmp_path)
    out = tmp_path / "out"
    back = dt.load_results(out / "frf.npz")
    assert json.loads((out / "frf.json").read_text()) == back.to_dict()
    with (out / "frf.csv").open(newline="") as handle:
        table = list(csv.DictReader(handle))
    assert len(table) == 600
    exc = back.excitation
    for r in back.shown:  # the CSV holds |Y| exactly (shortest repr round-trips)
        column = [float(row[f"Y_{r}{exc}_abs [rad/s/(N*m)]"]) for row in table]
        np.testing.assert_array_equal(column, np.abs(back.response(back.mobility, r)))


def test_new_user_script(tmp_path: Path) -> None:
    stdout = run_example("new_user_script.py", tmp_path / "out", tmp_path)
    steps = [
        line
        for line in (EXAMPLES / "new_user_script.py").read_text().split("\n\n")[-1].splitlines()
        if line and not line.startswith("#")
    ]
    assert len(steps) == 6  # load + gear, modes, FRF, plot, tables, save: one line each
    saved = dt.load_results(tmp_path / "out" / "frf.json")
    third = dt.load(ROOT / "configs" / "paper.yaml").variant(engaged="3")
    assert saved.to_dict() == third.frf(excite="f").to_dict()
    assert third.modes().title in " ".join(stdout.split())


@pytest.mark.parametrize("name", ["paper_in_20_lines.py", "new_user_script.py"])
def test_readme_quotes_the_example(name: str) -> None:
    readme = (ROOT / "README.md").read_text()
    section = readme.split("## Python API", 1)[1].split("\n## ", 1)[0]
    assert f"```python\n{(EXAMPLES / name).read_text()}```" in section
