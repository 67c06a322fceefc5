"""Notebook-friendly objects: short reprs, valid HTML tables, plots shown once, quiet progress bars."""
from __future__ import annotations

import io
import sys
from html.parser import HTMLParser

import numpy as np
import pytest

import helisim as hs
from helisim._display import Table, html_table, progress


class _TableChecker(HTMLParser):
    """Parses an HTML fragment: balanced tags, and every <table>'s rows with as many cells
    as its header row."""

    VOID = {"br", "hr", "img"}

    def __init__(self) -> None:
        super().__init__()
        self.stack: list[str] = []
        self.tables: list[list[int]] = []  # per table: cells per row (first = header)
        self.errors: list[str] = []

    def handle_starttag(self, tag, attrs):
        if tag in self.VOID:
            return
        self.stack.append(tag)
        if tag == "table":
            self.tables.append([])
        elif tag == "tr":
            if not self.tables:
                self.errors.append("<tr> outside a <table>")
            else:
                self.tables[-1].append(0)
        elif tag in ("td", "th"):
            if not self.tables or not self.tables[-1]:
                self.errors.append(f"<{tag}> outside a row")
            else:
                self.tables[-1][-1] += 1

    def handle_endtag(self, tag):
        if not self.stack or self.stack[-1] != tag:
            self.errors.append(f"unbalanced </{tag}> (open: {self.stack})")
        else:
            self.stack.pop()


def check_html_tables(text: str) -> list[list[int]]:
    """The cell counts of each table in ``text``; fails on malformed HTML."""
    p = _TableChecker()
    p.feed(text)
    p.close()
    assert not p.errors, p.errors
    assert not p.stack, f"unclosed tags {p.stack}"
    assert p.tables, "no <table> in the HTML"
    for rows in p.tables:
        assert len(rows) >= 2, "a table needs a header and at least one row"
        assert len(set(rows)) == 1, f"rows with different cell counts: {rows}"
    return p.tables


def test_table_checker_rejects_broken_html():
    with pytest.raises(AssertionError):
        check_html_tables("<table><tr><th>a</th></tr><tr><td>1</td><td>2</td></tr></table>")
    with pytest.raises(AssertionError):
        check_html_tables("<table><tr><td>1</td></table>")
    with pytest.raises(AssertionError):
        check_html_tables("<p>no table</p>")


def test_html_table_escapes_cells():
    t = html_table(("a<b",), [("<script>",)])
    assert "<script>" not in t and "&lt;script&gt;" in t
    assert check_html_tables(t) == [[1, 1]]


@pytest.fixture(scope="module")
def hover(heli):
    return heli.trim()


@pytest.fixture(scope="module")
def lin(heli, hover):
    return heli.linearize(hover)


# Bounds: one line of a notebook cell output is ~120 characters; a repr names what
# the object is and its key numbers in a few such lines at most.
def test_trim_result_repr_and_html(hover):
    r = repr(hover)
    assert len(r) < 300, r
    assert r.startswith("TrimResult(") and "converged" in r and "\n" not in r
    (rows,) = check_html_tables(hover._repr_html_())
    assert rows[0] == 3 and len(rows) >= 9
    s = hover.summary()
    assert isinstance(s, str) and s.startswith("trim V=(0, 0, 0) m/s")
    check_html_tables(s._repr_html_())


def test_time_history_repr_and_html(heli, hover):
    hist = hs.simulate(heli, hover.state, 0.1, u=hover.controls)
    r = repr(hist)
    assert len(r) < 200, r
    assert f"{len(hist.t)} samples" in r
    (rows,) = check_html_tables(hist._repr_html_())
    assert rows[0] == 6 and len(rows) == 1 + 13  # header + 12 rigid-body states + Omega


def test_linearization_reprs_and_html(lin):
    # a linearization printed as arrays was ~24 KB; now a line per object
    assert len(repr(lin.reduced)) < 200 and len(repr(lin.floquet)) < 200
    assert len(repr(lin)) < 800, repr(lin)
    tables = check_html_tables(lin._repr_html_())
    assert len(tables) == 2 and tables[0][0] == 5 and tables[1][0] == 7
    assert len(tables[1]) - 1 == len(lin.floquet.modes)
    table = lin.reduced.mode_table()
    assert isinstance(table, str) and "T2 =" in table
    (rows,) = check_html_tables(table._repr_html_())
    assert len(rows) - 1 == len(lin.reduced.modes)


def test_trim_sweep_repr_and_html(heli):
    sw = hs.trim_sweep(heli, "V_N", [0.0, 2.0], progress=False)
    assert repr(sw) == "TrimSweep(V_N = 0 .. 2 m/s, 2 points)"
    (rows,) = check_html_tables(sw._repr_html_())
    assert len(rows) == 3


def test_parameter_descriptions_display_as_tables():
    d = hs.Params.describe()
    assert isinstance(d, str) and "kg m^2" in d
    (rows,) = check_html_tables(d._repr_html_())
    n = len(hs._core.param_table())
    assert len(rows) == 1 + n
    (rows,) = check_html_tables(hs.Params.trex()._repr_html_())
    assert len(rows) == 1 + n


def test_table_prints_as_text_in_ipython():
    """IPython's pretty printer shows a Table as its text, not as an escaped literal."""
    pretty = pytest.importorskip("IPython.lib.pretty", reason="IPython comes with ipykernel (test extra)")
    t = Table("a  b\n1  2", ("a", "b"), [(1, 2)])
    assert pretty.pretty(t) == "a  b\n1  2"
    assert pretty.pretty("a\nb") == "'a\\nb'"  # what a plain str shows


def test_plots_are_closed_in_pyplot(heli, hover, tmp_path):
    """plot() returns a Figure that pyplot does not hold open (so a notebook shows it once)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    hist = hs.simulate(heli, hover.state, 0.05, u=hover.controls)
    sw = hs.trim_sweep(heli, "V_N", [0.0, 1.0], progress=False)
    for fig in (hist.plot(), sw.plot(), hist.plot(tmp_path / "h.png")):
        assert isinstance(fig, matplotlib.figure.Figure)
        assert not plt.fignum_exists(fig.number)
        buf = io.BytesIO()
        fig.savefig(buf, format="png")  # still drawable
        assert buf.tell() > 1000
    assert (tmp_path / "h.png").stat().st_size > 1000


def test_progress_is_quiet_off_a_terminal(heli, capsys):
    hs.trim_sweep(heli, "V_N", [0.0, 1.0], progress=True)
    assert capsys.readouterr().err == ""


def test_progress_draws_on_a_terminal(monkeypatch):
    class Tty(io.StringIO):
        def isatty(self):
            return True

    tty = Tty()
    monkeypatch.setattr(sys, "stderr", tty)
    assert list(progress(range(3), desc="work", unit="pt")) == [0, 1, 2]
    assert "work" in tty.getvalue() and "3/3" in tty.getvalue()
    assert list(progress(range(2), desc="x", unit="pt", enabled=False)) == [0, 1]


def test_notebook_shows_plot_once_and_progress_without_widget_warnings(tmp_path):
    """In a Jupyter kernel (nbclient): a cell ending with hist.plot() has exactly one
    image, and a sweep's progress bar without ipywidgets prints no warning."""
    nbformat = pytest.importorskip("nbformat", reason="nbformat comes with nbmake (test extra)")
    nbclient = pytest.importorskip("nbclient", reason="nbclient comes with nbmake (test extra)")
    nb = nbformat.v4.new_notebook()
    nb.cells = [
        nbformat.v4.new_code_cell("import helisim as hs\nheli = hs.Helicopter()\ntr = heli.trim()\n"
                                  "hist = hs.simulate(heli, tr.state, 0.05, u=tr.controls)"),
        nbformat.v4.new_code_cell("hist.plot()"),
        nbformat.v4.new_code_cell("sw = hs.trim_sweep(heli, 'V_N', [0.0, 1.0])\nsw"),
        nbformat.v4.new_code_cell("hs.Params.describe()"),
    ]
    nbclient.NotebookClient(nb, timeout=300, kernel_name="python3",
                            resources={"metadata": {"path": str(tmp_path)}}).execute()
    plot_out = nb.cells[1].outputs
    images = [o for o in plot_out if "data" in o and "image/png" in o["data"]]
    assert len(images) == 1, plot_out
    sweep_out = nb.cells[2].outputs
    text = "".join(o.get("text", "") for o in sweep_out if o["output_type"] == "stream")
    assert "IProgress" not in text and "Warning" not in text, text
    assert any("text/html" in o.get("data", {}) for o in sweep_out)
    desc = nb.cells[3].outputs[0]["data"]
    assert "<table>" in desc["text/html"] and not desc["text/plain"].startswith("'")


def test_to_statespace_names_states_inputs_and_outputs(lin):
    control = pytest.importorskip("control", reason="python-control is in the test extra")
    sys_ = lin.reduced.to_statespace()
    assert list(sys_.state_labels) == list(lin.reduced.states)
    assert list(sys_.input_labels) == ["theta_0", "theta_1c", "theta_1s", "theta_TR"]
    assert list(sys_.output_labels) == list(lin.reduced.states)
    # names select the same entries as indices: pitch rate from longitudinal cyclic
    sub = sys_[["q"], ["theta_1s"]]
    i, j = lin.reduced.states.index("q"), 2
    np.testing.assert_allclose(sub.B[:, 0], lin.reduced.B[:, j])
    np.testing.assert_allclose(sub.C[0], np.eye(len(lin.reduced.states))[i])
