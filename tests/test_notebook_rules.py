"""The rules of the notebooks, read from their stored sources (no kernel, no build).

The notebooks narrate; the packages compute: no code cell of a notebook defines a function,
a class or a lambda (their place is jerie/ or derivations/, with tests), and the notebooks
are stored with their outputs cleared. The markup is what renders both in the course book
(Sphinx, myst-nb) and in JupyterLab (jupyterlab-myst): see the README, "The notebooks and
the handouts".

A derivation step in a cell is content, not hidden logic: a handout that derives a formula
does it in printed cells, a few lines of SymPy each, marked in their metadata
``"jerie": {"derives": {"(14)": "p14"}}`` (the scheme is described, and the results are
held against ``derivations/``, in tests/test_notebook_derivations.py). A cell that solves,
expands in series or eliminates (``sp.solve``, ``taylor``, ``LUsolve``, ``nullspace``) is
such a step: it is printed and marked, never out of print."""

import ast
import re
from pathlib import Path

import nbformat
import pytest

NOTEBOOKS = sorted((Path(__file__).resolve().parents[1] / "notebooks").glob("*.ipynb"))
FORBIDDEN = (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef, ast.Lambda)


def code_cells(path):
    notebook = nbformat.read(path, as_version=4)
    return [(i, cell) for i, cell in enumerate(notebook.cells) if cell.cell_type == "code"]


def python_of(source):
    """A cell's source without its IPython magics and shell escapes (lines with % or !)."""
    return "\n".join(line for line in source.splitlines()
                     if not line.lstrip().startswith(("%", "!")))


def test_there_are_notebooks():
    assert len(NOTEBOOKS) >= 11


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_no_definitions_in_code_cells(path):
    found = []
    for i, cell in code_cells(path):
        tree = ast.parse(python_of(cell.source), filename=f"{path.name} cell {i}")
        for node in ast.walk(tree):
            if isinstance(node, FORBIDDEN):
                what = getattr(node, "name", "lambda")
                found.append(f"cell {i}, line {node.lineno}: {type(node).__name__} {what}")
    assert not found, f"{path.name} defines logic in its cells: " + "; ".join(found)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_stored_with_outputs_cleared(path):
    dirty = [i for i, cell in code_cells(path) if cell.outputs or cell.execution_count]
    assert not dirty, f"{path.name}: cells {dirty} are stored with outputs"


#: the calls of a derivation step: solving, a series, an elimination
DERIVATION_CALLS = re.compile(r"\b(sp\.solve|taylor|sp\.series)\(|\.(LUsolve|nullspace)\(")


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_derivation_steps_are_printed_and_marked(path):
    hidden = []
    for i, cell in code_cells(path):
        if not DERIVATION_CALLS.search(cell.source):
            continue
        tags = set(cell.metadata.get("tags", []))
        if tags & {"remove-input", "hide-input", "remove-cell"} or \
                not cell.metadata.get("jerie", {}).get("derives"):
            hidden.append(i)
    assert not hidden, (f"{path.name}: cells {hidden} derive out of print or unmarked "
                        "(print them and mark them \"jerie\": {\"derives\": ...})")


def test_the_rule_catches_definitions_and_skips_magics():
    source = "%matplotlib inline\n!ls\nsquare = lambda v: v * v\n"
    nodes = [n for n in ast.walk(ast.parse(python_of(source))) if isinstance(n, FORBIDDEN)]
    assert [type(n).__name__ for n in nodes] == ["Lambda"]
    source = "class A:\n    def f(self):\n        pass\nasync def g():\n    pass\n"
    nodes = [n for n in ast.walk(ast.parse(python_of(source))) if isinstance(n, FORBIDDEN)]
    assert sorted(type(n).__name__ for n in nodes) == ["AsyncFunctionDef", "ClassDef",
                                                      "FunctionDef"]


# ---------------------------------------------------------------------------------------
# The printed page (the course book is built from these notebooks by Sphinx + myst-nb):
# plumbing out of print, figures captioned and referenced, numbers computed, works cited
# ---------------------------------------------------------------------------------------

import json  # noqa: E402

#: the keys of book/references.bib
CITATION_KEYS = set(re.findall(r"^@\w+\{([^,\s]+),", (
    Path(__file__).resolve().parents[1] / "book" / "references.bib").read_text("utf-8"), re.M))
#: calls that draw a figure of classroom.figures
FIGURE_CALLS = re.compile(r"\b(figure_1|parallax_patterns|three_photographs|neglected_terms|"
                          r"strip_plan_profile|study_figure|convergence_figure|patterns_figure|field_figure)\(|"
                          r"\bconvergence\(results")
#: calls that only display (tables, forms, text) and the numbers of the text
PLUMBING_CALLS = re.compile(r"\b(show_table|show_form|show_text)\(|\bprose\[[^\]]+\]\s*=")
OUT_OF_PRINT = {"remove-input", "remove-cell"}


def _cells(path, kind):
    return [(i, c) for i, c in enumerate(nbformat.read(path, as_version=4).cells)
            if c.cell_type == kind]


def _markdown(path):
    return "\n".join(c.source for _, c in _cells(path, "markdown"))


def _tags(cell):
    return set(cell.metadata.get("tags", []))


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_set_up_and_display_plumbing_are_out_of_print(path):
    cells = _cells(path, "code")
    assert OUT_OF_PRINT & _tags(cells[0][1]), f"{path.name}: the set-up cell is printed"
    printed = [i for i, c in cells if PLUMBING_CALLS.search(c.source)
               and not OUT_OF_PRINT & _tags(c)]
    assert not printed, f"{path.name}: cells {printed} print display plumbing"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_every_figure_is_captioned_named_and_referenced(path):
    number = path.name[:2]
    text = _markdown(path)
    for i, c in _cells(path, "code"):
        figure = c.metadata.get("mystnb", {}).get("figure")
        if not FIGURE_CALLS.search(c.source):
            assert figure is None, f"{path.name} cell {i}: figure metadata on no figure"
            continue
        assert figure, f"{path.name} cell {i} draws a figure without a caption"
        assert len(figure.get("caption", "")) > 40, (path.name, i, figure)
        assert re.fullmatch(rf"fig-{number}-[a-z0-9-]+", figure.get("name", "")), figure
        assert "_" not in re.sub(r"\$[^$]*\$", "", figure["caption"]), figure   # no identifier
        assert re.search(rf"\{{ref\}}`[^`<]*<{re.escape(figure['name'])}>`", text), \
            f"{path.name}: {figure['name']} is never referenced from the text"
        assert OUT_OF_PRINT & _tags(c), f"{path.name} cell {i}: the figure's code is printed"


def figure_numbers() -> dict[str, str]:
    """Every figure of the book: its name and its number, "N.k" for the k-th figure cell of
    notebook N (as Sphinx numbers them: the chapter, then the figure within it)."""
    numbers = {}
    for path in NOTEBOOKS:
        figures = [c.metadata["mystnb"]["figure"]["name"] for _, c in _cells(path, "code")
                   if c.metadata.get("mystnb", {}).get("figure")]
        numbers |= {name: f"{int(path.name[:2])}.{k}" for k, name in enumerate(figures, 1)}
    return numbers


#: a reference to a figure: {ref}`Figure 4.1 <fig-04-name>`, {ref}`handout 05, Figure 5.1 <...>`
FIGURE_REF = re.compile(r"\{ref\}`([^`<]*?)(\d+\.\d+)?\s*<(fig-[\w-]+)>`")


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_figures_are_referred_to_by_their_number(path):
    """A figure is referred to as {ref}`Figure 4.1 <fig-04-name>`: the number written out,
    so that JupyterLab, which does not number the figures of code cells, shows the same
    words as the book ({numref} would show the bare name there, "fig-04-name"). The number
    written is the figure's number in the book."""
    text = _markdown(path)
    assert "{numref}" not in text, (
        f"{path.name}: {{numref}} shows the figure's name in JupyterLab; write "
        "{ref}`Figure N.k <name>`")
    numbers = figure_numbers()
    for words, number, name in FIGURE_REF.findall(text):
        assert name in numbers, f"{path.name}: no figure {name}"
        assert number == numbers[name] and words.rstrip().endswith("Figure"), (
            f"{path.name}: {{ref}}`{words}{number} <{name}>` is Figure {numbers[name]}")


def test_the_figure_reference_rule_reads_numbers():
    text = "See {ref}`Figure 2.1 <fig-02-a>` and {ref}`handout 05, Figure 5.1 <fig-05-b>`."
    assert FIGURE_REF.findall(text) == [("Figure ", "2.1", "fig-02-a"),
                                        ("handout 05, Figure ", "5.1", "fig-05-b")]
    assert FIGURE_REF.findall("{ref}`the line <fig-02-a>`") == [("the line", "", "fig-02-a")]


def test_figure_names_are_unique_across_the_book():
    names = [c.metadata["mystnb"]["figure"]["name"] for path in NOTEBOOKS
             for _, c in _cells(path, "code") if "mystnb" in c.metadata]
    assert len(names) == len(set(names)) and len(names) >= 10, names


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_cells_run_in_order_for_the_numbers_of_the_text(path):
    """myst-nb evaluates an {eval} when it reads the markdown cell, after executing the code
    cells it has rendered so far: a ``remove-cell`` cell is not rendered and so runs late
    (use ``remove-input`` with ``remove-output``), and a code cell ending in ``;`` leaves the
    next {eval} without a value (IPython's display hook takes it as silenced)."""
    cells = _cells(path, "code")
    assert not [i for i, c in cells if "remove-cell" in _tags(c)], \
        f"{path.name}: remove-cell cells (tag them remove-input and remove-output)"
    assert not [i for i, c in cells if c.source.rstrip().endswith(";")], \
        f"{path.name}: cells ending in ';' (assign the result instead)"


#: a number of the text: {eval}`prose["key"]` or {eval}`f"{prose['key']:.2f}"`
EVAL_ROLE = re.compile(r"\{eval\}`([^`]+)`")
PROSE_KEY = re.compile(r"""prose\[\s*['"]([^'"]+)['"]\s*\]""")


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_numbers_of_the_text_are_computed_by_the_notebook(path):
    """Every {eval} of the markdown reads a key of the notebook's ``prose`` dict that a code
    cell sets (``prose["key"] = ...``, or ``prose[name] = ...`` in a loop over names)."""
    roles = EVAL_ROLE.findall(_markdown(path))
    assert all(PROSE_KEY.search(r) for r in roles), \
        f"{path.name}: an {{eval}} that reads no prose[...] number: {roles}"
    used = {k for r in roles for k in PROSE_KEY.findall(r)}
    code = "\n".join(c.source for _, c in _cells(path, "code"))
    defined = set(re.findall(r"""prose\[\s*["']([^"']+)["']\s*\]\s*=""", code))
    prefixes = re.findall(r'prose\[\s*f"([^"{]*)\{', code)        # prose[f"rho-{key}"] = ...
    looped = re.search(r"prose\[\s*[A-Za-z_]\w*\s*\]\s*=", code)  # prose[name] = value
    missing = [u for u in used if u not in defined
               and not any(u.startswith(p) for p in prefixes if p) and not looped]
    assert not missing, f"{path.name}: numbers of the text never computed: {missing}"
    assert "{glue" not in _markdown(path), f"{path.name}: glue is not rendered in JupyterLab"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_citations_use_the_agreed_keys_and_names_are_spelled_right(path):
    text = _markdown(path)
    keys = {k.strip() for group in re.findall(r"\{cite:[pt]\}`([^`]+)`", text)
            for k in group.split(",")}
    assert keys <= CITATION_KEYS, keys - CITATION_KEYS
    assert "Dewitt" not in json.dumps(nbformat.read(path, as_version=4))
    if "DeWitt" in text:
        assert "{cite:p}`wolf2014`" in text or "{cite:t}`wolf2014`" in text


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_one_glyph_for_phi(path):
    """φ in the prose is \\varphi's glyph; the formulas use \\varphi too (and SymPy's
    output does: derivations.symbols.tex)."""
    assert not re.search(r"\\phi(?![A-Za-z])", _markdown(path)), path.name


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_a_try_it_box_and_exercises_that_say_when_they_need_a_kernel(path):
    text = _markdown(path)
    if path.name.startswith("01"):
        assert "{admonition} Try it in JupyterLab" in text
    else:
        assert "```{admonition} Try it in JupyterLab\n:class: tip" in text, path.name
    exercises = text.split("## Exercises", 1)[-1]
    if "## Exercises" in text and "`" in exercises:
        assert "*[JupyterLab]*" in exercises, path.name


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_an_exercise_title_has_no_parenthesis_of_its_own(path):
    """sphinx-exercise prints a title in parentheses ("Exercise 5.4 (The pair made flat)"),
    so a parenthesis in the title would nest: the kernel mark is in brackets,
    "*[JupyterLab]*". An equation number, "(14)", is the paper's own notation."""
    titles = re.findall(r"```\{exercise\}[ \t]*(.*)", _markdown(path))
    nested = [t for t in titles if "(" in re.sub(r"\(\d+[a-e]?\)", "", t)]
    assert not nested, (path.name, nested)


def test_the_sympy_output_uses_the_glyphs_of_the_prose():
    import sympy as sp

    from derivations.symbols import bx, by_bx, bz_bx, phi, tex

    out = tex(phi + by_bx * bx + bz_bx)
    assert r"\varphi" in out and r"\frac{b_y}{b_x}" in out and "b_x" in out
    assert r"\phi" not in out.replace(r"\varphi", "") and "by" not in out
    assert tex(sp.Symbol("q")) == "q"


#: the longest code line the handouts print whole (A4, 2.2 cm margins, code at \footnotesize
#: in DejaVu Sans Mono: 90 characters fit; two spare for the frame). A longer line is
#: wrapped by LaTeX with a mark (↪), which a reader copies into the code.
PRINTED_CODE_LINE = 88
HIDDEN_IN_PRINT = {"remove-cell", "remove-input", "hide-input", "hide-cell"}


def printed_code_lines(path):
    """(cell number, line) of every code line the handout prints: the code cells not hidden
    in print, and the code blocks of the markdown cells (not the directives' fences)."""
    for i, cell in enumerate(nbformat.read(path, as_version=4).cells):
        if cell.cell_type == "code" and not HIDDEN_IN_PRINT & _tags(cell):
            yield from ((i, line) for line in cell.source.splitlines())
        elif cell.cell_type == "markdown":
            fence = None
            for line in cell.source.splitlines():
                stripped = line.strip()
                if stripped.startswith("```"):
                    if fence is None:
                        fence = "directive" if stripped[3:].startswith("{") else "code"
                    elif stripped == "```":
                        fence = None
                elif fence == "code":
                    yield i, line


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_printed_code_lines_fit_the_page(path):
    long = [(i, len(line), line) for i, line in printed_code_lines(path)
            if len(line) > PRINTED_CODE_LINE]
    assert not long, (f"{path.name}: printed code lines longer than {PRINTED_CODE_LINE} "
                      f"characters (cell, length, line): {long}; wrap them in the source")


def test_the_code_line_rule_sees_code_and_markdown_blocks(tmp_path):
    nb = nbformat.v4.new_notebook()
    long = "x = " + "1 + " * 30 + "1"
    hidden = nbformat.v4.new_code_cell(long)
    hidden.metadata["tags"] = ["remove-input"]
    nb.cells = [nbformat.v4.new_code_cell(long), hidden,
                nbformat.v4.new_markdown_cell(f"```python\n{long}\n```\n\n```{{note}}\n{long}\n```")]
    nbformat.write(nb, tmp_path / "n.ipynb")
    assert [i for i, line in printed_code_lines(tmp_path / "n.ipynb")
            if len(line) > PRINTED_CODE_LINE] == [0, 2]


#: an exercise of sphinx-exercise and its label, ex-NN-k; a solution and the exercise it answers
EXERCISE = re.compile(r"^(```+|:::+)\{exercise\}[^\n]*\n((?::[^\n]*\n)*)", re.M)
SOLUTION = re.compile(r"^(```+|:::+)\{solution\}\s*(\S+)", re.M)
LABEL = re.compile(r":label:\s*(\S+)")


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_every_exercise_has_a_worked_solution(path):
    """Each exercise is labelled ex-NN-k (NN the notebook, k from 1 in order) and has a
    solution after it; each solution answers an exercise of the same notebook."""
    text = _markdown(path)
    labels = []
    for m in EXERCISE.finditer(text):
        label = LABEL.search(m.group(2))
        assert label, f"{path.name}: an exercise without :label: ({m.group(0).strip()!r})"
        labels.append(label.group(1))
    number = path.name[:2]
    assert labels == [f"ex-{number}-{k}" for k in range(1, len(labels) + 1)], (
        f"{path.name}: exercise labels {labels}, not ex-{number}-1, ex-{number}-2, ...")
    solved = {m.group(2): m.start() for m in SOLUTION.finditer(text)}
    assert not set(solved) - set(labels), f"{path.name}: solutions of no exercise: " \
                                          f"{sorted(set(solved) - set(labels))}"
    unsolved = [label for label in labels if label not in solved]
    assert not unsolved, f"{path.name}: exercises without a solution: {unsolved}"
    starts = {LABEL.search(m.group(2)).group(1): m.start() for m in EXERCISE.finditer(text)}
    early = [label for label in labels if solved[label] < starts[label]]
    assert not early, f"{path.name}: solutions before their exercises: {early}"


def test_the_exercise_rule_reads_both_fences():
    text = ("```{exercise} A title\n:label: ex-01-1\n\nQ\n```\n\n```{solution} ex-01-1\nA\n```\n"
            ":::{exercise}\n:label: ex-01-2\nQ\n:::\n::::{solution} ex-01-2\nA\n::::\n")
    assert [LABEL.search(m.group(2)).group(1) for m in EXERCISE.finditer(text)] == \
        ["ex-01-1", "ex-01-2"]
    assert [m.group(2) for m in SOLUTION.finditer(text)] == ["ex-01-1", "ex-01-2"]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_one_glyph_for_kappa_and_rho(path):
    """κ and ρ as \\kappa and \\rho (the book prints every κ and ρ, text or formula, in
    the glyph of the formulas); never \\varkappa, \\varrho or the characters ϰ, ϱ."""
    source = json.dumps(nbformat.read(path, as_version=4))
    found = [g for g in ("\\\\varkappa", "\\\\varrho", "ϰ", "ϱ", "\\u03f0", "\\u03f1")
             if g in source]
    assert not found, f"{path.name}: {found}"
