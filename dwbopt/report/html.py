"""The report document as one self-contained HTML page: the same document as the markdown,
with the folder's figures embedded (no network, no separate files), readable on a laptop and
printable."""

from __future__ import annotations

import base64
import html
from pathlib import Path

from .document import Block, Bullets, Document, Figure, Paragraph, Section, Table

STYLE = """
body { font-family: system-ui, sans-serif; max-width: 72rem; margin: 2rem auto; padding: 0 1rem;
       color: #222; line-height: 1.45; }
h1 { font-size: 1.6rem; } h2 { font-size: 1.25rem; margin-top: 2rem; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; margin: 0.8rem 0; font-size: 0.9rem; }
th, td { border: 1px solid #ccc; padding: 0.25rem 0.5rem; vertical-align: top; }
th { background: #f2f2f2; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
figure { margin: 1rem 0; page-break-inside: avoid; } img { max-width: 100%; height: auto; }
figcaption { font-size: 0.85rem; color: #555; }
code { background: #f4f4f4; padding: 0 0.2rem; }
@media print { body { max-width: none; margin: 0; } h2 { page-break-after: avoid; } }
"""


def _inline(text: str) -> str:
    """The markdown this project's documents use inline: `code` and **bold**."""
    out, parts = [], text.split("`")
    for i, part in enumerate(parts):
        part = html.escape(part)
        if i % 2:
            out.append(f"<code>{part}</code>")
        else:
            bold = part.split("**")
            out.append("".join(f"<strong>{b}</strong>" if k % 2 else b for k, b in enumerate(bold)))
    return "".join(out)


def _block(block: Block, folder: Path) -> str:
    if isinstance(block, Paragraph):
        return f"<p>{_inline(block.text)}</p>"
    if isinstance(block, Bullets):
        return "<ul>" + "".join(f"<li>{_inline(item)}</li>" for item in block.items) + "</ul>"
    if isinstance(block, Table):
        head = "".join(f"<th>{html.escape(c.title)}</th>" for c in block.columns)
        rows = "".join("<tr>" + "".join(
            f'<td class="num">{_inline(cell)}</td>' if col.numeric else f"<td>{_inline(cell)}</td>"
            for col, cell in zip(block.columns, row, strict=False)) + "</tr>" for row in block.rows)
        return f"<table><thead><tr>{head}</tr></thead><tbody>{rows}</tbody></table>"
    if isinstance(block, Figure):
        data = base64.b64encode((folder / block.path).read_bytes()).decode("ascii")
        return (f'<figure><img src="data:image/png;base64,{data}" alt="{html.escape(block.caption)}">'
                f"<figcaption>{html.escape(block.caption)}</figcaption></figure>")
    raise TypeError(f"not a report block: {block!r}")


def render_html(doc: Document, folder: Path, figures: list[str] = ()) -> str:
    """``doc`` as a page; ``figures`` (PNG files in ``folder``) are embedded at the end."""
    parts = [f"<h1>{_inline(doc.title)}</h1>"]
    for block in doc.blocks:
        if isinstance(block, Section):
            parts.append(f"<h2>{_inline(block.title)}</h2>")
            parts += [_block(b, folder) for b in block.blocks]
        else:
            parts.append(_block(block, folder))
    if figures:
        parts.append("<h2>Figures</h2>")
        parts += [_block(Figure(name, name.removesuffix(".png").replace("_", " ")), folder)
                  for name in figures]
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
            f"<title>{html.escape(doc.title)}</title><style>{STYLE}</style></head><body>\n"
            + "\n".join(parts) + "\n</body></html>\n")


def write_html(doc: Document, folder: Path, name: str = "report.html") -> None:
    """The page beside the markdown, with every PNG the folder holds by then."""
    figures = sorted(p.name for p in folder.glob("*.png"))
    (folder / name).write_text(render_html(doc, folder, figures), encoding="utf-8")
