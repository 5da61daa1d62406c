"""Display helpers for the notebooks and their PDF handouts.

Every notebook starts with::

    from classroom.display import setup_notebook, show_table
    setup_notebook()

``setup_notebook`` makes matplotlib figures carry a PDF (vector) copy beside the PNG, so
that the handout build (``tools/build_handouts.py``) puts vector graphics into the PDF
while JupyterLab shows the PNG, and sets a few plotting defaults.

``show_table`` displays a table as one output holding three representations: ``text/html``
(JupyterLab), ``text/latex`` (the PDF handout: a real booktabs table, shrunk to the line
width when it is wide, with its caption printed) and ``text/plain`` (terminals, tests).
The stock nbconvert LaTeX template would print a bare DataFrame as plain text and a
Styler as its repr; this is the way round both.

Only the standard library, numpy, pandas, matplotlib and IPython are used here.
"""

from __future__ import annotations

import itertools

import numbers
import re
from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

__all__ = ["setup_notebook", "show_table", "table_bundle", "latex_escape"]

#: Tables with more rows than this become a ``longtable`` (may break across pages;
#: not shrunk to the line width). Shorter ones are a ``tabular`` shrunk when too wide.
LONG_TABLE_ROWS = 40

_LATEX_SPECIALS = {
    "\\": r"\textbackslash{}",
    "&": r"\&",
    "%": r"\%",
    "$": r"\$",
    "#": r"\#",
    "_": r"\_",
    "{": r"\{",
    "}": r"\}",
    "~": r"\textasciitilde{}",
    "^": r"\textasciicircum{}",
}
_LATEX_SPECIALS_RE = re.compile("|".join(re.escape(k) for k in _LATEX_SPECIALS))
_INLINE_MATH_RE = re.compile(r"(?<!\\)\$(?:[^$\\]|\\.)+?(?<!\\)\$")


def latex_escape(text: str, math: bool = True) -> str:
    """Escape ``text`` for LaTeX text mode.

    With ``math=True`` (default) balanced ``$...$`` spans are passed through untouched, so a
    caption such as ``"Elements ($\\omega$, $\\phi$, $\\kappa$) of model 1"`` typesets its
    formulas. Unicode (Greek letters included) passes through: the handout template's fonts
    carry it.
    """
    text = str(text)

    def esc(s: str) -> str:
        return _LATEX_SPECIALS_RE.sub(lambda m: _LATEX_SPECIALS[m.group(0)], s)

    if not math:
        return esc(text)
    out, pos = [], 0
    for m in _INLINE_MATH_RE.finditer(text):
        out.append(esc(text[pos : m.start()]))
        out.append(m.group(0))
        pos = m.end()
    out.append(esc(text[pos:]))
    return "".join(out)


def _html_escape(text: str) -> str:
    return (
        str(text).replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    )


def _is_number(v: Any) -> bool:
    return isinstance(v, numbers.Real) and not isinstance(v, bool)


def _fixed(n: int, na_rep: str):
    """A formatter: numbers with ``n`` decimals, missing values as ``na_rep``, others str()."""

    def fmt(v: Any) -> str:
        if v is None or (isinstance(v, float) and np.isnan(v)) or v is pd.NA:
            return na_rep
        if _is_number(v):
            text = f"{float(v):.{n}f}"
            # a value that rounds to zero prints without a sign ("-0.00" misleads)
            return text[1:] if text.startswith("-") and float(text) == 0 else text
        return str(v)

    return fmt


def _formatters(df: pd.DataFrame, decimals, na_rep: str) -> dict:
    """Per-column formatters from ``decimals`` (None, an int, or a {column: int} dict)."""
    if decimals is None:
        return {}
    if isinstance(decimals, Mapping):
        unknown = [c for c in decimals if c not in df.columns]
        if unknown:
            raise KeyError(f"show_table: decimals given for unknown columns {unknown!r}; "
                           f"the columns are {list(df.columns)!r}")
        return {c: _fixed(int(n), na_rep) for c, n in decimals.items()}
    if isinstance(decimals, numbers.Integral) and not isinstance(decimals, bool):
        return {
            c: _fixed(int(decimals), na_rep)
            for c in df.columns
            if pd.api.types.is_float_dtype(df[c].dtype)
            or (df[c].dtype == object and df[c].map(lambda v: isinstance(v, float)).any())
        }
    raise TypeError("show_table: decimals must be None, an int, or a dict {column: int}, "
                    f"not {type(decimals).__name__}")


def _plain_text(df: pd.DataFrame, formatters: dict, index: bool, na_rep: str) -> str:
    fmts = {c: f for c, f in formatters.items()}
    return df.to_string(formatters=fmts or None, index=index, na_rep=na_rep)


def _latex_table(styler, n_rows: int, caption: str | None) -> str:
    long = n_rows > LONG_TABLE_ROWS
    body = styler.to_latex(
        hrules=True,
        multicol_align="c",
        environment="longtable" if long else None,
    ).strip()
    lines = [
        r"\begingroup",
        # The handout template defines \jerietablecaption (numbered "Table N."); with any
        # other template this fallback prints the caption in bold above the table.
        r"\providecommand{\jerietablecaption}[1]{{\centering\bfseries #1\par}\smallskip}",
        r"\par\medskip",
    ]
    if long:
        # may break across pages; keep the caption with the first rows
        if caption:
            lines += [r"\jerietablecaption{" + latex_escape(caption) + "}", r"\nopagebreak"]
        lines += [r"\small\setlength{\tabcolsep}{4pt}", body]
    else:
        # caption and table in one box: never split by a page break; shrunk when too wide
        lines += [r"\noindent\begin{minipage}{\linewidth}\centering"]
        if caption:
            lines.append(r"\jerietablecaption{" + latex_escape(caption) + "}")
        lines += [r"\adjustbox{max width=\linewidth}{%", body + "}", r"\end{minipage}"]
    lines += [r"\par\medskip", r"\endgroup"]
    return "\n".join(lines) + "\n"


def table_bundle(
    data,
    decimals: int | Mapping | None = None,
    caption: str | None = None,
    *,
    index: bool = True,
    na_rep: str = "",
) -> dict[str, str]:
    """The mimebundle ``show_table`` displays: {'text/html', 'text/latex', 'text/plain'}.

    Parameters
    ----------
    data : pandas.DataFrame, pandas.Series or pandas.io.formats.style.Styler
        The table. A Styler is rendered as it is styled (``decimals`` and ``index`` do not
        apply; format it yourself); its own caption is used when ``caption`` is None.
    decimals : int or dict, optional
        Fixed decimals: an int for every float column, or ``{column: n}`` per column
        (integer columns too). Columns not named keep pandas' formatting.
    caption : str, optional
        Printed above the table in JupyterLab and in the PDF. ``$...$`` is typeset as math
        in the PDF; Greek letters may be written directly (ω, φ, κ).
    index : bool
        Show the row labels (default True).
    na_rep : str
        How missing values print (default: empty).
    """
    from pandas.io.formats.style import Styler

    if isinstance(data, pd.Series):
        data = data.to_frame()
    if isinstance(data, Styler):
        styler = data
        df = styler.data
        if caption is None and styler.caption is not None:
            caption = styler.caption if isinstance(styler.caption, str) else styler.caption[0]
        saved = styler.caption
        styler.caption = caption
        html = styler.set_uuid(_next_uuid()).to_html()
        styler.caption = None  # the caption is printed by our own LaTeX, not a float
        latex = _latex_table(styler, len(df), caption)
        styler.caption = saved
        plain = df.to_string(na_rep=na_rep)
    elif isinstance(data, pd.DataFrame):
        df = data
        if (index and df.columns.nlevels == 1 and df.columns.name is None
                and all(name is not None for name in df.index.names)
                and not set(df.index.names) & set(df.columns)):
            # a named index ("point") becomes the first column: one header row, not two
            df = df.reset_index()
            index = False
        fmts = _formatters(df, decimals, na_rep)
        html_styler = df.style.format(na_rep=na_rep, escape="html")
        latex_styler = df.style.format(na_rep=na_rep, escape="latex-math")
        if fmts:
            html_styler = html_styler.format(fmts, na_rep=na_rep, escape="html")
            latex_styler = latex_styler.format(fmts, na_rep=na_rep, escape="latex-math")
        for axis in (0, 1):
            html_styler = html_styler.format_index(escape="html", axis=axis)
            latex_styler = latex_styler.format_index(escape="latex-math", axis=axis)
        if not index:
            html_styler = html_styler.hide(axis="index")
            latex_styler = latex_styler.hide(axis="index")
        if caption:
            html_styler = html_styler.set_caption(_html_escape(caption))
        html = html_styler.set_uuid(_next_uuid()).to_html()
        latex = _latex_table(latex_styler, len(df), caption)
        plain = _plain_text(df, fmts, index, na_rep)
    else:
        raise TypeError(
            "show_table: expected a pandas DataFrame, Series or Styler, "
            f"not {type(data).__name__}"
        )
    if caption:
        plain = f"{caption}\n{plain}"
    return {"text/html": html, "text/latex": latex, "text/plain": plain}


_TABLES = itertools.count(1)


def _next_uuid():
    """The HTML id of the next table: counted, not random (pandas' default), so that a
    notebook executed twice gives the same outputs."""
    return f"jerie{next(_TABLES)}"


def show_table(
    data,
    decimals: int | Mapping | None = None,
    caption: str | None = None,
    *,
    index: bool = True,
    na_rep: str = "",
) -> None:
    """Display a table for JupyterLab and for the PDF handout alike.

    ``show_table(df, decimals=4, caption="Picture coordinates (mm)")``, or per column
    ``decimals={"x": 3, "y": 3, "ω": 6}``. See :func:`table_bundle` for the parameters.
    Returns None, so a table as a cell's last line prints no extra repr.
    """
    from IPython.display import display

    display(
        table_bundle(data, decimals=decimals, caption=caption, index=index, na_rep=na_rep),
        raw=True,
    )


def setup_notebook(*, dpi: int = 110) -> None:
    """Set up a notebook for JupyterLab and the PDF handout (call it in the first cell).

    - figures are published as PNG (shown in JupyterLab) and PDF (used by the handout
      build, so the handout's figures are vector graphics);
    - matplotlib defaults: a readable size, a light grid, TrueType fonts embedded in the
      PDF copy (text stays text, Greek letters included), DejaVu Sans (it has Greek);
    - numpy prints fixed-point with up to 6 decimals, at most 80 characters a line (the
      width the handout's code boxes hold).

    Outside IPython (a plain ``python`` run, a test) only the matplotlib and numpy
    settings are made.
    """
    import matplotlib as mpl

    shell = None
    try:
        from IPython import get_ipython

        shell = get_ipython()
    except ImportError:  # pragma: no cover - IPython is part of the environment
        pass
    if shell is not None:
        # Importing pyplot activates the inline backend; it selects its figure formats
        # when activated, so the formats are chosen after it (the %config way).
        import matplotlib.pyplot  # noqa: F401

        try:
            shell.run_line_magic("config", "InlineBackend.figure_formats = ['png', 'pdf']")
        except Exception:  # a terminal IPython has no inline backend; nothing to set
            pass

    mpl.rcParams.update(
        {
            "figure.figsize": (6.4, 4.0),
            "figure.dpi": dpi,
            "savefig.dpi": 150,
            "font.size": 10,
            "font.family": "sans-serif",
            "font.sans-serif": ["DejaVu Sans"],
            "mathtext.fontset": "cm",
            "axes.grid": True,
            "grid.alpha": 0.3,
            "axes.spines.top": False,
            "axes.spines.right": False,
            "legend.frameon": False,
            "pdf.fonttype": 42,
            "ps.fonttype": 42,
        }
    )
    np.set_printoptions(precision=6, suppress=True, linewidth=80)
    pd.set_option("display.width", 80)
    # the Computer Modern fonts of mathtext have old timestamps, and fontTools warns on
    # every figure that embeds them (the warnings would print on the handout's pages)
    import logging
    logging.getLogger("fontTools.ttLib.tables._h_e_a_d").setLevel(logging.ERROR)


def show_form(form, desk=None, extra=3):
    """Display a form in a notebook (HTML and LaTeX, via :func:`show_table`)."""
    from jerie.hand.forms import display_frame

    for frame in form.frames():
        shown = display_frame(form, frame, desk, extra)
        show_table(shown, caption=form.title if frame is form.frames()[0] else None,
                   index=frame is form.body)
