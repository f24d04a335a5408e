"""`drivetrain report`: a self-contained page and report.md for any config, with the commands'
own numbers; the page checked in a real browser (headless Chromium) when one is installed."""

from __future__ import annotations

import base64
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from drivetrain_cli.cli import app
from drivetrain_cli.cli.browser import check_page, find_browser
from drivetrain_cli.report.html import document_html
from drivetrain_cli.report.model_report import Document, Figure, Section, Table, Text
from drivetrain_cli.report.text import md_escape

ROOT = Path(__file__).resolve().parents[1]
RWD = ROOT / "configs" / "rwd_propshaft.yaml"
SIX = ROOT / "configs" / "six_speed.yaml"
PAPER = ROOT / "configs" / "paper.yaml"
PNG = b"\x89PNG\r\n\x1a\n"

runner = CliRunner()
needs_chromium = pytest.mark.skipif(
    find_browser() is None,
    reason="no Chromium on PATH: install it (apt-get install -y chromium) for the browser test",
)


def run(*args: str | Path):
    return runner.invoke(app, [str(a) for a in args], catch_exceptions=False)


@pytest.fixture(scope="module")
def rwd_report(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("rwd") / "report"
    result = run("report", RWD, "--out", folder, "--no-browser-check")
    assert result.exit_code == 0, result.stdout + result.stderr
    return folder


def images_of(page: str) -> list[bytes]:
    sources = re.findall(r'<img src="([^"]*)"', page)
    assert all(s.startswith("data:image/png;base64,") for s in sources), sources
    return [base64.b64decode(s.split(",", 1)[1]) for s in sources]


def test_page_is_self_contained_and_embeds_the_figures_written_beside_report_md(
    rwd_report: Path,
) -> None:
    page = (rwd_report / "report.html").read_text()
    markdown = (rwd_report / "report.md").read_text()
    assert page.startswith("<!DOCTYPE html>")
    # no script, no external resource: nothing is fetched, nothing runs
    assert "<script" not in page.lower()
    assert not re.search(r'(src|href)="(?!data:|#)', page), "external reference in the page"
    assert "url(" not in page and "@import" not in page
    linked = re.findall(r"!\[[^\]]*\]\(([^)]+\.png)\)", markdown)
    expected = ["schematic.png", "mode_shapes.png", "frf.png", "campbell.png", "orders.png"]
    expected += ["dmf.png", "dmf_shapes.png"]
    assert linked == expected
    embedded = images_of(page)
    assert embedded == [(rwd_report / f).read_bytes() for f in linked]
    assert all(image.startswith(PNG) for image in embedded)


def test_sections_follow_what_the_config_has(rwd_report: Path) -> None:
    markdown = (rwd_report / "report.md").read_text()
    titles = re.findall(r"^## (.+)$", markdown, flags=re.M)
    assert titles == [
        "Model",
        "Modes and mode shapes",
        "Frequency response",
        "Campbell diagram and critical speeds",
        "Engine orders and rattle ranges",
        "Dual-mass flywheel",
        "Checks",
    ]
    # no clutch stages in a network config: the page says so instead of a section
    assert "clutch stages not shown" in markdown
    # the model: every coupling with its stiffness and units, the roles, the power path
    for text in ("k = 300000 N·m/rad", "R = 24.4/95 mm, k = 6e+08 N/m", "roles: engine = e"):
        assert text in markdown
    assert "power path (the schematic's row): e – f – h – gi – cs" in markdown
    # cs, c3 and m3 are welded or rigidly meshed to the main shaft os, the heaviest of them
    # reflected to its speed: one DOF, the main shaft's, carries them
    assert "| os | main (output) shaft with flange |" in markdown
    assert "cs, c3, m3" in markdown


def test_numbers_are_the_commands_numbers(rwd_report: Path, tmp_path: Path) -> None:
    markdown = (rwd_report / "report.md").read_text()
    modes = json.loads(run("modes", RWD, "--json", "--no-plots", "--out", tmp_path / "m").stdout)
    for mode in modes["modes"]:
        description = md_escape(mode["description"])  # a cell shows its text literally
        assert f"| {mode['index']} | {mode['frequency_hz']:.3f} | {description} |" in markdown
    checks = json.loads((rwd_report / "checks.json").read_text())
    assert [c["status"] for c in checks] == ["passed"] * 5
    for c in checks:
        name = md_escape(c["name"])  # a Markdown cell escapes its bars (and * _ < [ ...)
        assert f"| {name} | passed | {c['value']:.4g} |" in markdown
    campbell = json.loads(
        run("campbell", RWD, "--json", "--no-plots", "--out", tmp_path / "c").stdout
    )
    for c in campbell["critical_speeds"]:
        assert f"| {c['order']:g} | {c['rpm']:.0f} |" in markdown
    dmf = json.loads(run("dmf", RWD, "--json", "--no-plots", "--out", tmp_path / "d").stdout)
    for m in dmf["modes"]:
        assert m["dmf_hz"] is not None and f"{m['dmf_hz']:.3f}" in markdown


def test_engaged_gear_of_a_template_config(tmp_path: Path) -> None:
    """--engaged G reports that gear: the modes of `modes --engaged G`, the gear's power path,
    and the clutch stages of a config that has them (no DMF section: it has no dmf:)."""
    out = tmp_path / "r"
    result = run("report", SIX, "--engaged", "2", "--out", out, "--no-browser-check")
    assert result.exit_code == 0, result.stdout + result.stderr
    markdown = (out / "report.md").read_text()
    modes = json.loads(
        run("modes", SIX, "--engaged", "2", "--json", "--no-plots", "--out", tmp_path / "m").stdout
    )
    fourth = json.loads(run("modes", SIX, "--json", "--no-plots", "--out", tmp_path / "m4").stdout)
    surging = modes["modes"][1]["frequency_hz"]
    assert surging != pytest.approx(fourth["modes"][1]["frequency_hz"], rel=0.05)
    assert f"| 1 | {surging:.3f} |" in markdown
    assert "`drivetrain modes " in markdown and "--engaged 2`" in markdown
    assert "gear 2" in markdown and "power path: f -clutch- h -k_i- i -gear 2-" in markdown
    titles = re.findall(r"^## (.+)$", markdown, flags=re.M)
    assert "Clutch stages" in titles and "Dual-mass flywheel" not in titles
    assert len(images_of((out / "report.html").read_text())) == 6


def test_paper_config_reports_every_section(tmp_path: Path) -> None:
    out = tmp_path / "p"
    result = run("report", PAPER, "--out", out, "--no-browser-check")
    assert result.exit_code == 0, result.stdout + result.stderr
    titles = re.findall(r"^## (.+)$", (out / "report.md").read_text(), flags=re.M)
    assert "Dual-mass flywheel" in titles and "Clutch stages" in titles


def test_a_failing_check_exits_1_and_shows_failed(tmp_path: Path) -> None:
    config = tmp_path / "strict.yaml"
    text = RWD.read_text().replace(
        "{type: mode-frequency, mode: surging, above: 6 Hz, below: 8 Hz}",
        "{type: mode-frequency, mode: surging, below: 5 Hz}",
    )
    assert text != RWD.read_text()
    config.write_text(text)
    out = tmp_path / "r"
    result = run("report", config, "--out", out, "--no-browser-check")
    assert result.exit_code == 1
    assert "checks: 4 of 5 passed" in result.stdout
    markdown = (out / "report.md").read_text()
    assert "**1 of 5 checks did not pass.**" in markdown
    assert '<td class="failed">failed</td>' in (out / "report.html").read_text()


def test_warnings_of_the_config_load_are_in_the_report(tmp_path: Path) -> None:
    config = tmp_path / "slip.yaml"
    text = RWD.read_text().replace("radii: [30 mm, 45 mm]", "radii: [30, 45]")  # 30 m gears
    assert text != RWD.read_text()
    config.write_text(text)
    out = tmp_path / "r"
    result = run("report", config, "--out", out, "--no-browser-check")
    assert result.exit_code == 0, result.stdout + result.stderr
    markdown = (out / "report.md").read_text()
    assert "Warnings of the config load:" in markdown
    assert f"- {config}:" in markdown and "mm" in markdown.split("Warnings of the config load:")[1]


def test_bad_config_and_bad_gear_write_nothing(tmp_path: Path) -> None:
    out = tmp_path / "r"
    result = run("report", tmp_path / "missing.yaml", "--out", out)
    assert result.exit_code == 2
    assert "missing.yaml" in result.stderr and "Traceback" not in result.stderr
    result = run("report", SIX, "--engaged", "9", "--out", out)
    assert result.exit_code == 2
    assert "9" in result.stderr and "Traceback" not in result.stderr
    assert not out.exists()


def test_without_chromium_the_check_is_skipped_with_a_note(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import drivetrain_cli.cli.browser as browser

    monkeypatch.setattr(browser, "find_browser", lambda: None)
    result = run("report", RWD, "--out", tmp_path / "r")
    assert result.exit_code == 0
    assert "browser check skipped" in result.stdout and "--no-browser-check" in result.stdout


def test_a_browser_that_cannot_run_is_not_a_failed_page(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import drivetrain_cli.cli.browser as browser

    def out_of_memory(page: Path) -> None:
        raise browser.BrowserError("Chromium did not answer within 30 s")

    monkeypatch.setattr(browser, "find_browser", lambda: "/usr/bin/chromium")
    monkeypatch.setattr(browser, "check_page", out_of_memory)
    result = run("report", RWD, "--out", tmp_path / "r")
    assert result.exit_code == 0, result.stdout  # the page is not known to be broken
    said = " ".join(result.stdout.split())
    assert "the browser check could not run: Chromium did not answer within 30 s" in said


def test_the_sandbox_is_dropped_only_as_root_or_when_it_cannot_start(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    import drivetrain_cli.cli.browser as browser

    tried: list[str | None] = []

    def fake(executable: str, page: Path, width: int, unsandboxed: str | None):
        tried.append(unsandboxed)
        if unsandboxed is None:
            raise browser.BrowserError("no usable sandbox")
        return unsandboxed

    monkeypatch.setattr(browser, "_check", fake)
    monkeypatch.setattr(browser.os, "geteuid", lambda: 1000)
    said = browser.check_page(Path("p.html"), browser="chromium")
    assert tried == [None, said] and "a sandboxed start failed (no usable sandbox)" in said
    tried.clear()
    monkeypatch.setattr(browser.os, "geteuid", lambda: 0)
    assert browser.check_page(Path("p.html"), browser="chromium") == (
        "without the sandbox: running as root"
    )
    assert tried == ["without the sandbox: running as root"]


def test_text_is_escaped_and_missing_images_refused() -> None:
    doc = Document(
        "a <b> & c",
        (Text("x < y & `<code>` **<bold>**"),),
        (Section("<s>", (Table(("<h>",), (("<td>",),)), Figure("<cap>", "f.png"))),),
    )
    page = document_html(doc, {"f.png": PNG})
    assert "<b>" not in page and "a &lt;b&gt; &amp; c" in page
    assert "<code>&lt;code&gt;</code>" in page and "<strong>&lt;bold&gt;</strong>" in page
    assert "<th>&lt;h&gt;</th>" in page and "<td>&lt;td&gt;</td>" in page
    assert 'alt="&lt;cap&gt;"' in page
    with pytest.raises(ValueError, match=r"f\.png"):
        document_html(doc, {})


# --- in a real browser ------------------------------------------------------------------------


@needs_chromium
def test_chromium_renders_the_rwd_report_with_every_image(rwd_report: Path) -> None:
    seen = check_page(rwd_report / "report.html")
    assert seen.errors == ()
    assert len(seen.images) == 7
    assert all(width > 0 for _, width in seen.images), seen.images
    assert seen.broken == () and seen.ok
    assert seen.screenshot.startswith(PNG)
    width, height = seen.size
    assert width >= 1000 and height > 5000  # the whole page, not one viewport
    shot = rwd_report.parent / "report_screenshot.png"
    shot.write_bytes(seen.screenshot)
    assert shot.stat().st_size > 100_000


@needs_chromium
def test_the_browser_check_sees_broken_images_and_console_errors(tmp_path: Path) -> None:
    """The check can fail: a missing image file and a console error are both reported."""
    page = tmp_path / "bad.html"
    page.write_text(
        '<!DOCTYPE html><html><head><link rel="icon" href="data:,"></head><body>'
        '<img src="missing.png" alt="missing"><script>console.error("boom")</script></body></html>'
    )
    seen = check_page(page)
    assert seen.broken == ("missing",)
    assert any("boom" in e for e in seen.errors)
    assert any("ERR_FILE_NOT_FOUND" in e for e in seen.errors)
    assert not seen.ok


@needs_chromium
def test_report_command_runs_the_browser_check(tmp_path: Path) -> None:
    result = run("report", RWD, "--out", tmp_path / "r")
    assert result.exit_code == 0, result.stdout
    said = " ".join(result.stdout.split())  # rich wraps at the terminal's width
    sandbox = "without the sandbox: running as root" if os.geteuid() == 0 else "sandboxed"
    assert f"browser check: Chromium ({sandbox}) rendered" in said
    assert "7 of 7 images loaded, no console errors" in said


@needs_chromium
def test_the_browser_check_runs_from_the_installed_command(tmp_path: Path) -> None:
    """`drivetrain report` in its own process, with the browser check on: Popen's
    pass_fds=(3, 4) made those fds inheritable before preexec_fn ran and failed (EBADF) in the
    command's process; the pipe ends are now moved to 3 and 4 by preexec_fn alone."""
    out = tmp_path / "report"
    done = subprocess.run(
        [sys.executable, "-m", "drivetrain_cli", "report", str(SIX), "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    assert "Traceback" not in done.stderr
    assert "images loaded, no console errors" in " ".join(done.stdout.split())
