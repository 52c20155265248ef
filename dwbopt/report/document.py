"""A renderer-neutral report: a document of sections, paragraphs, lists, tables with units and
figures, built once and rendered (to markdown here; another renderer is one more function).
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class Paragraph:
    text: str


@dataclass
class Bullets:
    items: list[str]


@dataclass
class Column:
    header: str
    unit: str = ""          # shown as "header [unit]"
    numeric: bool = False   # right-aligned

    @property
    def title(self) -> str:
        return f"{self.header} [{self.unit}]" if self.unit else self.header


@dataclass
class Table:
    """Rows of cell texts, already formatted to the precision the report wants."""

    columns: list[Column]
    rows: list[list[str]] = field(default_factory=list)

    def add(self, *cells: object) -> None:
        self.rows.append([str(c) for c in cells])


@dataclass
class Figure:
    path: str       # relative to the report
    caption: str


Block = Paragraph | Bullets | Table | Figure


@dataclass
class Section:
    title: str
    blocks: list[Block] = field(default_factory=list)


@dataclass
class Document:
    title: str
    blocks: list[Block | Section] = field(default_factory=list)

    def section(self, title: str) -> Section:
        """A new section at the end of the document."""
        s = Section(title)
        self.blocks.append(s)
        return s


# -- markdown -------------------------------------------------------------------------------

def _text(text: str) -> str:
    """Text as markdown shows it and no markdown viewer runs: '&' and '<' as entities, so that
    a name like ``<img onerror=…>`` from a user's file stays text (as the HTML report escapes
    it)."""
    return text.replace("&", "&amp;").replace("<", "&lt;")


def _cell(text: str) -> str:
    """Text for a markdown table cell (a bare '|' would end the cell)."""
    return _text(text).replace("|", "\\|")


def _row(cells: list[str]) -> str:
    return "|" + "|".join(f" {c} " if c else " " for c in cells) + "|"


def _markdown_block(block: Block) -> str:
    if isinstance(block, Paragraph):
        return _text(block.text)
    if isinstance(block, Bullets):
        return "\n".join(f"- {_text(item)}" for item in block.items)
    if isinstance(block, Table):
        lines = [_row([_cell(c.title) for c in block.columns]),
                 "|" + "|".join("---:" if c.numeric else "---" for c in block.columns) + "|"]
        lines += [_row([_cell(c) for c in row]) for row in block.rows]
        return "\n".join(lines)
    if isinstance(block, Figure):
        return f"![{_text(block.caption)}]({block.path})"
    raise TypeError(f"not a report block: {block!r}")


def render_markdown(doc: Document) -> str:
    """The document as markdown: blocks separated by blank lines, sections as ``##``."""
    parts = [f"# {_text(doc.title)}"]
    for block in doc.blocks:
        if isinstance(block, Section):
            parts.append(f"## {_text(block.title)}")
            parts += [_markdown_block(b) for b in block.blocks]
        else:
            parts.append(_markdown_block(block))
    return "\n\n".join(parts) + "\n"
