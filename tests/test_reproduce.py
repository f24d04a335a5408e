"""`drivetrain reproduce` and the check of computed values against the paper's printed ones."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from drivetrain_cli.analysis.paper_tables import PRINTED, TRACED, check, rounded
from drivetrain_cli.cli import app

runner = CliRunner()


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce")
    result = runner.invoke(app, ["reproduce", "--out", str(out)])
    return result, out


def test_reproduce_exits_0_and_writes_the_report(report) -> None:
    result, out = report
    assert result.exit_code == 0, result.output
    text = (out / "report.md").read_text()
    for heading in ("## Table 4", "## Table 5", "## Table 6", "## Traced differences"):
        assert heading in text
    for name in (
        "fig4_mode_shapes.png",
        "fig5_mobility.png",
        "fig7_dmf_mode_shapes.png",
        "fig8_transmissibility.png",
        "table6_clutch_sweep.png",
    ):
        assert f"]({name})" in text and (out / name).stat().st_size > 10_000
    assert "| f2 | 14-DOF | 60.8 | 60.747 | 60.7 | -0.053 | traced (see below) |" in text
    assert "FAIL" not in text
    assert "reproduced" in result.output


def test_checks_csv_lists_every_printed_value(report) -> None:
    _, out = report
    lines = (out / "checks.csv").read_text().splitlines()
    assert len(lines) == len(PRINTED) + 1
    statuses = [line.rsplit(",", 1)[1] for line in lines[1:]]
    assert statuses.count("traced") == len(TRACED) and statuses.count("match") == 14


def _values_as_printed() -> dict[str, float | None]:
    return {p.key: p.value for p in PRINTED}


def test_check_statuses() -> None:
    values = _values_as_printed()
    for t in TRACED:
        values[t.key] = float(t.expected)
    checks = {c.printed.key: c for c in check(values)}
    assert all(c.ok for c in checks.values())
    assert {k for k, c in checks.items() if c.status == "traced"} == {t.key for t in TRACED}


def test_a_new_unexplained_difference_fails() -> None:
    values = _values_as_printed()
    for t in TRACED:
        values[t.key] = float(t.expected)
    values["table6.20:80"] = 57.4
    failed = [c for c in check(values) if not c.ok]
    assert [(c.printed.key, c.status) for c in failed] == [("table6.20:80", "unexplained")]


def test_a_traced_difference_that_changes_or_vanishes_fails() -> None:
    values = _values_as_printed()  # every traced cell now matches the print: stale
    values["table4.14dof.f2"] = 60.9  # and one differs in another way than explained
    status = {c.printed.key: c.status for c in check(values)}
    assert status["table4.14dof.f2"] == "unexplained"
    assert status["table5.dmf.flywheel"] == "stale" and status["table6.30:70"] == "stale"


def test_missing_and_absent_values() -> None:
    values = _values_as_printed()
    del values["table4.6dof.f1"]
    values["table5.smf.flywheel"] = 30.0  # the paper prints '-' for this mode
    status = {c.printed.key: c.status for c in check(values)}
    assert status["table4.6dof.f1"] == "unexplained"
    assert status["table5.smf.flywheel"] == "unexplained"


def test_traced_entries_refer_to_printed_cells() -> None:
    keys = {p.key for p in PRINTED}
    decimals = {p.key: p.decimals for p in PRINTED}
    for t in TRACED:
        assert t.key in keys
        assert rounded(float(t.expected), decimals[t.key]) == t.expected
    assert rounded(60.747, 1) == "60.7" and rounded(None, 1) == "-"


def test_reproduce_with_an_explicit_config(tmp_path) -> None:
    result = runner.invoke(app, ["reproduce", "configs/paper.yaml", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    assert "`configs/paper.yaml`" in (tmp_path / "report.md").read_text()


def test_explanations_quote_computed_numbers_only(tmp_path) -> None:
    # the traced explanations are templates: every number in them is filled from the computation
    import string

    from drivetrain_cli.analysis.paper_tables import READINGS

    for text in [t.explanation for t in TRACED] + [r for _, r in READINGS]:
        fields = [f for _, f, _, _ in string.Formatter().parse(text) if f]
        assert all(f.isidentifier() for f in fields)
    result = runner.invoke(app, ["reproduce", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    report = (tmp_path / "report.md").read_text()
    assert "{" not in report and "}" not in report
    assert "60.747 -> 60.75 -> 60.8" in report  # Table 4's f2, rounded twice, from the model
