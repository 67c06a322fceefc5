"""Display helpers for notebooks and terminals: text tables, HTML tables, progress bars.

* :class:`Table` is a ``str`` (so ``print``, ``in`` and string methods work as
  before) that a notebook shows as an HTML table and IPython prints as plain
  text instead of an escaped string literal.
* :func:`html_table` builds the HTML of the ``_repr_html_`` methods.
* :func:`progress` wraps an iterable in a tqdm bar: ``tqdm.notebook`` in a
  Jupyter kernel with ipywidgets, the plain text bar ``tqdm.std`` in a kernel
  without ipywidgets or on a terminal, and no bar at all when the output is
  neither (a pipe, a log file, a test run).
"""
from __future__ import annotations

import html
import sys
from collections.abc import Iterable, Sequence
from typing import Any, TypeVar

T = TypeVar("T")


def html_table(header: Sequence[str], rows: Iterable[Sequence[Any]], caption: str | None = None) -> str:
    """An HTML ``<table>`` (escaped cells) with a header row and an optional caption."""
    out = ["<table>"]
    if caption:
        out.append(f"<caption>{html.escape(caption)}</caption>")
    out.append("<thead><tr>" + "".join(f"<th>{html.escape(str(h))}</th>" for h in header)
               + "</tr></thead>")
    out.append("<tbody>")
    for row in rows:
        out.append("<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in row) + "</tr>")
    out.append("</tbody></table>")
    return "".join(out)


class Table(str):
    """A text table (a ``str``) that displays as an HTML table in a notebook."""

    header: tuple[str, ...]
    rows: tuple[tuple[Any, ...], ...]
    caption: str | None

    def __new__(cls, text: str, header: Sequence[str], rows: Iterable[Sequence[Any]],
                caption: str | None = None) -> Table:
        obj = super().__new__(cls, text)
        obj.header = tuple(header)
        obj.rows = tuple(tuple(r) for r in rows)
        obj.caption = caption
        return obj

    def _repr_html_(self) -> str:
        return html_table(self.header, self.rows, self.caption)

    def _repr_pretty_(self, p: Any, cycle: bool) -> None:
        p.text(str(self))


def in_notebook() -> bool:
    """True inside a Jupyter kernel (IPython's ZMQ shell)."""
    ipython = sys.modules.get("IPython")
    if ipython is None:
        return False
    shell = ipython.get_ipython()
    return shell is not None and type(shell).__name__ == "ZMQInteractiveShell"


def progress(iterable: Iterable[T], *, desc: str, unit: str, total: int | None = None,
             enabled: bool = True) -> Iterable[T]:
    """``iterable`` with a tqdm progress bar where someone can see it (see module doc)."""
    if not enabled:
        return iterable
    if in_notebook():
        try:
            import ipywidgets  # noqa: F401
            from tqdm.notebook import tqdm as bar
        except ImportError:
            from tqdm.std import tqdm as bar
        return bar(iterable, desc=desc, unit=unit, total=total)
    stream = sys.stderr
    if stream is None or not getattr(stream, "isatty", lambda: False)():
        return iterable
    from tqdm.std import tqdm as bar

    return bar(iterable, desc=desc, unit=unit, total=total, file=stream)
