"""The README documents every command, and CI runs exactly the README's test command."""

from __future__ import annotations

import re
from pathlib import Path

import typer.main

from drivetrain_cli.cli import app

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def quick_start() -> list[str]:
    section = README.split("## Quick start", 1)[1].split("\n## ", 1)[0]
    block = re.search(r"```bash\n(.*?)```", section, re.S)
    assert block, "Quick start has no bash block"
    return [line for line in block.group(1).splitlines() if line.strip()]


def test_quick_start_has_two_commands() -> None:
    install_and_run, install_and_test = quick_start()
    assert "pip install" in install_and_run and "drivetrain " in install_and_run
    assert "pip install" in install_and_test and "pytest" in install_and_test


def test_ci_runs_the_readme_test_command() -> None:
    ci = (ROOT / ".ci" / "run").read_text()
    assert quick_start()[1] in ci.splitlines()


def test_every_command_is_in_the_readme() -> None:
    names = sorted(typer.main.get_command(app).list_commands(None))  # type: ignore[attr-defined]
    assert len(names) >= 12
    missing = [n for n in names if f"`drivetrain {n}" not in README]
    assert not missing, f"commands missing from README: {missing}"


def flat(text: str) -> str:
    return " ".join(text.split())


def test_the_readme_count_is_the_computed_one() -> None:
    """The README quotes the verdict `drivetrain reproduce` prints, from one source."""
    from importlib.resources import as_file, files

    from drivetrain_cli.analysis.paper_tables import tally
    from drivetrain_cli.config import load
    from drivetrain_cli.studies.paper import paper_run

    with as_file(files("drivetrain_cli") / "data" / "paper.yaml") as bundled:
        count = tally(paper_run(load(bundled)).checks)
    assert count.matched + count.traced == count.frequencies
    assert count.sentence() in flat(README), count.sentence()
    numbers = re.findall(r"(\d+) of the (\d+) printed frequencies", flat(README))
    assert numbers == [(str(count.matched), str(count.frequencies))]  # no other, stale, count


def test_the_readme_documents_version_and_json_errors() -> None:
    text = flat(README)
    assert "`drivetrain --version`" in text
    assert '{"error": {"file": ..., "line": ..., "field": ..., "message": ...}}' in text
    assert '"errors": [...]' in text
