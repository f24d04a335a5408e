"""The escaping functions of report/text.py, one output format each, and the writers built on
them (CSV cells, JUnit XML, the terminal); the end-to-end cases are in test_hostile_text.py."""

from __future__ import annotations

import csv
import io
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from drivetrain_cli.report.export import csv_bytes, junit_xml
from drivetrain_cli.report.text import (
    csv_cell,
    md_escape,
    md_inline,
    printable,
    safe_console,
    xml_text,
)


@pytest.mark.parametrize(
    ("text", "cell"),
    [
        ('=HYPERLINK("http://x","y")', '"\'=HYPERLINK(""http://x"",""y"")"'),
        ("+cmd|' /C calc'!A0", "'+cmd|' /C calc'!A0"),
        ("-2+3", "'-2+3"),
        ("@SUM(A1)", "'@SUM(A1)"),
        ("\tx", "'\tx"),
        ("\rx", '"\'\rx"'),
        ("\uff1d1+1", "'\uff1d1+1"),
        ("-1.5", "-1.5"),
        ("+2e-3", "+2e-3"),
        ("-inf", "-inf"),
        ("-", "-"),
        ("a\rb", '"a\rb"'),
        ("a,b", '"a,b"'),
        ('say "hi"', '"say ""hi"""'),
        ("plain", "plain"),
    ],
)
def test_csv_cell(text: str, cell: str) -> None:
    assert csv_cell(text) == cell


def test_csv_reads_back_with_csv_and_pandas() -> None:
    texts = ["=1+1", "+a", "-b", "@c", "\td", "a\rb", "x\ny", 'q"q', "c,d", "-1.5"]
    data = csv_bytes({"=name": texts, "value [-]": np.arange(len(texts), dtype=float)})
    rows = list(csv.reader(io.StringIO(data.decode(), newline="")))
    assert rows[0] == ["'=name", "value [-]"]
    assert len(rows) == len(texts) + 1
    assert [r[0].removeprefix("'") for r in rows[1:]] == texts
    assert [float(r[1]) for r in rows[1:]] == list(range(len(texts)))
    assert all(not c.startswith(("=", "+", "-", "@", "\t")) or c == "-1.5" for r in rows for c in r)
    pd = pytest.importorskip("pandas")
    frame = pd.read_csv(io.BytesIO(data))
    assert frame.shape == (len(texts), 2)
    assert [t.removeprefix("'") for t in frame["'=name"]] == texts


def test_markdown_escaping() -> None:
    assert md_escape("<script>x</script>") == "\\<script>x\\</script>"
    assert md_escape("60.747 -> 60.75") == "60.747 -> 60.75"
    assert md_escape("![i](http://h/t.png)") == "!\\[i\\](http://h/t.png)"
    assert md_escape("k_i and _x_") == "k_i and \\_x\\_"
    assert md_escape("a\nb\rc\x1b[31m") == "a b c\\[31m"
    assert md_inline("> quote") == "\\> quote"
    assert md_inline("- item") == "\\- item" and md_inline("3. item") == "3\\. item"
    assert md_inline("`a|b` **<b>**", cell=True) == "`a\\|b` **\\<b>**"
    assert md_inline("`x` y") == "`x` y"


def test_printable_and_xml() -> None:
    osc8 = "\x1b]8;;http://h/\x1b\\link\x1b]8;;\x1b\\"
    assert printable(osc8) == "]8;;http://h/\\link]8;;\\"
    assert printable("a\r\nb\tc\u202ed") == "a b cd"
    assert printable("a\rb\nc", newlines=True) == "a\nb\nc"
    assert xml_text("a\x00b\x1bc\ud800d\ufffee") == "a\ufffdb\ufffdc\ufffdd\ufffde"


def test_safe_console_strips_escapes_on_a_terminal() -> None:
    console = safe_console(file=io.StringIO(), force_terminal=True, color_system="truecolor")
    console.print("[bold]x[/bold] \x1b[31mred\x1b[0m \x1b]8;;http://h/\x1b\\l\x1b]8;;\x1b\\")
    shown = console.file.getvalue()  # type: ignore[attr-defined]
    assert "\x1b[1m" in shown  # rich's own style reaches the terminal
    assert "\x1b[31m" not in shown and "\x1b]8" not in shown


def test_junit_xml_parses_with_control_characters() -> None:
    name = "mode \x1b[31m\x00\x0c\x7f\ud800 below 10 Hz"
    data = junit_xml([("suite\x01", [(name, "failed", "bad \x1b value"), ("ok", "passed", "")])])
    root = ET.fromstring(data)
    case = root.find("testsuite/testcase")
    assert case is not None and case.get("name", "").startswith("mode \ufffd[31m")
    assert root.get("failures") == "1"
