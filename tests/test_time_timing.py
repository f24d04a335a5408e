"""Where a `simulate` run's time went: the typed timing in the results and ``--verbose``.

No timing is asserted (the machine is shared): only what the figures count and how they
relate, which holds at any speed.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

import drivetrain_cli as dt
from drivetrain_cli.analysis.time.kernel import available
from drivetrain_cli.analysis.time.timing import RunTiming
from drivetrain_cli.cli import app

CONFIGS = Path(__file__).resolve().parents[1] / "configs"
PARTS = ("start_s", "load_s", "integrate_s", "metrics_s", "severity_s")


@pytest.fixture(scope="module")
def result():
    return dt.load(CONFIGS / "rwd_propshaft.yaml").simulate(rpm=1500.0, duration=0.25)


def test_real_time_factor_counts_the_integration_only(result) -> None:
    """The real-time factor is the simulated time over the integration's own wall time: the
    start, the kernel load and the metrics are parts of their own."""
    run = result.runs[0]
    t = run.timing
    assert isinstance(t, RunTiming)
    assert run.real_time_factor == pytest.approx(run.duration / t.integrate_s, rel=1e-12)
    assert all(getattr(t, p) >= 0.0 for p in PARTS)
    assert t.total_s == pytest.approx(sum(getattr(t, p) for p in PARTS), rel=1e-12)
    assert t.metrics_s > 0.0 and t.severity_s > 0.0


@pytest.mark.skipif(not available(), reason="numba is not installed")
def test_compiled_kernel_load_is_its_own_part(result) -> None:
    """With the compiled kernel, reading numba's cache (or compiling) is timed apart from the
    integration (it was inside the real-time factor's wall time)."""
    assert result.runs[0].timing.load_s > 0.0


def test_json_carries_the_timing_and_it_survives_save(result, tmp_path: Path) -> None:
    document = result.to_dict()
    assert set(document["timing_s"]) == {*PARTS, "total_s"}
    result.save(tmp_path / "sim.json")
    again = dt.load_results(tmp_path / "sim.json")
    assert again.runs[0].timing == result.runs[0].timing


def test_verbose_prints_where_the_time_went(tmp_path: Path) -> None:
    """``--verbose`` prints the phases on stderr; with ``--json`` stdout stays the document."""
    args = ["simulate", str(CONFIGS / "rwd_propshaft.yaml"), "--rpm", "1500", "--duration",
            "0.25", "--no-plots", "--json", "--verbose", "--out", str(tmp_path)]  # fmt: skip
    done = CliRunner().invoke(app, args)
    assert done.exit_code == 0, done.stderr
    document = json.loads(done.stdout)
    assert set(document["timing_s"]) == {*PARTS, "total_s"}
    for phase in ("where the time went", "config load", "outputs", "kernel load",
                  "integration", "real-time factor", "metrics", "severity"):  # fmt: skip
        assert phase in done.stderr
    quiet = CliRunner().invoke(app, args[:-3] + args[-2:])
    assert quiet.exit_code == 0 and "where the time went" not in quiet.stderr


RAMP = ["simulate", str(CONFIGS / "paper_engine.yaml"), "--ramp", "--rpm", "1000:1400",
        "--no-plots", "--json"]  # fmt: skip


def test_a_run_up_carries_its_timing_and_verbose_prints_it(tmp_path: Path) -> None:
    """``--ramp --verbose`` prints the run-up's phases and parts as a steady run does; the
    JSON's ``timing_s`` is the typed timing, its real-time factor the integration's."""
    done = CliRunner().invoke(app, [*RAMP, "--verbose", "--out", str(tmp_path)])
    assert done.exit_code == 0, done.stderr
    document = json.loads(done.stdout)
    t = RunTiming(**{p: document["timing_s"][p] for p in PARTS})
    assert document["timing_s"]["total_s"] == pytest.approx(t.total_s, rel=1e-12)
    assert t.integrate_s > 0.0 and t.metrics_s > 0.0 and t.severity_s == 0.0
    assert document["real_time_factor"] == pytest.approx(
        document["duration_s"] / t.integrate_s, rel=1e-12
    )
    for phase in ("where the time went", "config load", "run-up 1000-1400 rpm", "outputs",
                  "kernel load", "integration", "real-time factor", "metrics"):  # fmt: skip
        assert phase in done.stderr
    quiet = CliRunner().invoke(app, [*RAMP, "--out", str(tmp_path)])
    assert quiet.exit_code == 0 and "where the time went" not in quiet.stderr


def test_a_run_ups_timing_survives_save(tmp_path: Path) -> None:
    result = dt.load(CONFIGS / "paper_engine.yaml").run_up(rpm=(1000.0, 1400.0))
    result.save(tmp_path / "runup.json")
    assert dt.load_results(tmp_path / "runup.json").timing == result.timing
