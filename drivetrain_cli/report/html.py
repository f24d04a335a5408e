"""report.html: a :class:`~drivetrain_cli.report.model_report.Document` as one self-contained page.

Figures are embedded as base64 PNG data URIs, the style sheet is inline, there is no script and
no external resource (the page reads the same offline, attached to a mail, or archived). Every
text is escaped, its control characters removed. Pure: the document and the figure bytes in,
the page's text out.
"""

from __future__ import annotations

import base64
import re
from collections.abc import Mapping
from html import escape as _escape

from .model_report import Block, Document, Figure, Items, Table, Text
from .text import printable


def escape(text: str) -> str:
    """``text`` as HTML text or attribute value: markup escaped, control characters removed
    (HTML 5 section 13.2.5: they are parse errors)."""
    return _escape(printable(text))


STYLE = """
body{font:15px/1.45 system-ui,-apple-system,"Segoe UI",sans-serif;color:#1b1f24;margin:0;
background:#f6f7f9}
main{max-width:1100px;margin:0 auto;padding:1.5rem 2rem 3rem;background:#fff}
h1{font-size:1.6rem;margin:.2rem 0 .8rem}h2{font-size:1.25rem;margin:2rem 0 .6rem;
border-bottom:1px solid #d0d7de;padding-bottom:.2rem}
nav ol{columns:2;margin:.4rem 0 1rem}
table{border-collapse:collapse;margin:.6rem 0 1rem;font-size:.88rem;display:block;
overflow-x:auto;max-width:100%}
th,td{border:1px solid #d0d7de;padding:.25rem .55rem;text-align:left;vertical-align:top}
th{background:#eef1f4}tbody tr:nth-child(even){background:#fafbfc}
td.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}
td.passed{background:#dafbe1;font-weight:600}td.failed,td.error{background:#ffebe9;
font-weight:600}
figure{margin:1rem 0}figure img{max-width:100%;height:auto;border:1px solid #eee}
figcaption{font-size:.85rem;color:#57606a;font-style:italic}
code{background:#eef1f4;padding:0 .25rem;border-radius:3px;font-size:.85em}
"""

_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$")
_CODE = re.compile(r"`([^`]+)`")
_BOLD = re.compile(r"\*\*([^*]+)\*\*")


def inline(text: str) -> str:
    """Escaped ``text`` with the document's two marks: `code` and **bold**."""
    out = escape(text)
    out = _CODE.sub(lambda m: f"<code>{m.group(1)}</code>", out)
    return _BOLD.sub(lambda m: f"<strong>{m.group(1)}</strong>", out)


def _cell(value: str) -> str:
    if value in ("passed", "failed", "error"):
        return f'<td class="{value}">{escape(value)}</td>'
    if _NUMBER.match(value):
        return f'<td class="num">{escape(value)}</td>'
    return f"<td>{escape(value)}</td>"


def table_html(table: Table) -> str:
    head = "".join(f"<th>{escape(h)}</th>" for h in table.headers)
    body = "".join("<tr>" + "".join(_cell(c) for c in row) + "</tr>" for row in table.rows)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def figure_html(figure: Figure, png: bytes) -> str:
    data = base64.b64encode(png).decode("ascii")
    return (
        f'<figure><img src="data:image/png;base64,{data}" alt="{escape(figure.caption)}">'
        f"<figcaption>{escape(figure.caption)}</figcaption></figure>"
    )


def _block(block: Block, images: Mapping[str, bytes]) -> str:
    if isinstance(block, Table):
        return table_html(block)
    if isinstance(block, Figure):
        return figure_html(block, images[block.file])
    if isinstance(block, Items):
        return "<ul>" + "".join(f"<li>{inline(i)}</li>" for i in block.items) + "</ul>"
    assert isinstance(block, Text)
    return f"<p>{inline(block.text)}</p>"


def _anchor(k: int) -> str:
    return f"s{k + 1}"


def document_html(doc: Document, images: Mapping[str, bytes]) -> str:
    """The page. ``images`` : figure file name → PNG bytes, for every figure of ``doc``."""
    missing = [f for f in doc.figures() if f not in images]
    if missing:
        raise ValueError(f"no image bytes for {', '.join(missing)}")
    toc = "".join(
        f'<li><a href="#{_anchor(k)}">{escape(s.title)}</a></li>'
        for k, s in enumerate(doc.sections)
    )
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        '<link rel="icon" href="data:,">',  # no favicon request
        f"<title>{escape(doc.title)}</title><style>{STYLE}</style></head><body><main>",
        f"<h1>{escape(doc.title)}</h1>",
        *(_block(b, images) for b in doc.intro),
        f"<nav><ol>{toc}</ol></nav>",
    ]
    for k, section in enumerate(doc.sections):
        parts.append(f'<section id="{_anchor(k)}"><h2>{escape(section.title)}</h2>')
        parts += [_block(b, images) for b in section.blocks]
        parts.append("</section>")
    parts.append("</main></body></html>")
    return "\n".join(parts) + "\n"
