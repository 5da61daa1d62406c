#!/usr/bin/env python3
"""Build the PDF handouts: execute every notebook, export each to PDF, and one combined PDF.

``make handouts`` runs this. From the repository root::

    .venv/bin/python tools/build_handouts.py              # everything, into build/
    .venv/bin/python tools/build_handouts.py --only 01    # a subset (repeat or 01,03)
    .venv/bin/python tools/build_handouts.py --out /tmp/b --jobs 1

What it does, in order:

1. Takes ``notebooks/[0-9][0-9]-*.ipynb`` in file-name order (``--notebooks DIR`` for
   another folder).
2. Executes each in a fresh ``python3`` kernel of this interpreter (the venv), with the
   kernel's working directory ``notebooks/`` (as in ``make lab``, so relative paths behave
   the same in class and in the build), the repository root first on ``PYTHONPATH`` (the
   repository's own ``jerie`` and ``derivations``), and an empty IPython profile (no
   personal startup files). Cells tagged ``skip-execution`` are not run; cells tagged
   ``raises-exception`` may fail. The executed copies go to ``OUT/notebooks/``.
3. Exports each executed notebook to ``OUT/handouts/NN-name.pdf`` with nbconvert's PDF
   exporter (xelatex) and the project template ``tools/handout_template/``: CMU Serif and
   DejaVu Sans Mono (Greek in text, code and tables), a title block citing Jerie's paper
   with the notebook's first ``#`` heading as the title (keep it plain text; Unicode Greek
   is fine), running heads and page numbers,
   no code prompts, figures as vector graphics (``classroom.display.setup_notebook``), tables
   as LaTeX tables (``classroom.display.show_table``). Tags for the PDF only:
   ``remove-cell`` (the whole cell), ``remove-input`` / ``hide-input`` (the code),
   ``remove-output`` / ``hide-output`` (the outputs).
4. Merges the executed notebooks into one (a heading and a new page per notebook, one
   contents list, continuous page numbers) and exports ``OUT/handouts/jerie-handouts.pdf``.
   A build with ``--only`` makes the combined handout only when ``--combined`` is given.
5. Writes ``OUT/handouts/build-report.json`` (per notebook: status, timings, pages, glyphs
   missing from the fonts, overfull lines) and prints the timings.

A failing cell stops the build: the notebook, the cell and its error are printed, the
partly executed notebook is kept in ``OUT/notebooks/`` and the exit status is 1
(``--keep-going`` executes the rest first, as the tests do). A LaTeX failure likewise;
its .tex and .log are kept in ``OUT/handouts/latex-failed/``.

Needs (Debian): texlive-xetex texlive-fonts-recommended texlive-plain-generic pandoc
fonts-cmu fonts-dejavu-core (``tools/system-packages.sh`` installs them).
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import copy
import datetime as _dt
import json
import multiprocessing
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
TOOLS = REPO / "tools"
TEMPLATE_NAME = "handout_template"
NOTEBOOK_GLOB = "[0-9][0-9]-*.ipynb"
COMBINED_PDF = "jerie-handouts.pdf"
COMBINED_TITLE = "Analytical Aerial Triangulation by Dependent Pairs: the classroom handouts"
REPORT = "build-report.json"

#: Debian package for each tool, font or TeX file the build needs (for the one-line hint).
NEEDS_TOOLS = {"xelatex": "texlive-xetex", "pandoc": "pandoc", "kpsewhich": "texlive-base"}
NEEDS_TEX_FILES = {
    "eurosym.sty": "texlive-fonts-recommended",
    "ulem.sty": "texlive-plain-generic",
    "tcolorbox.sty": "texlive-latex-extra",
    "adjustbox.sty": "texlive-latex-extra",
    "newunicodechar.sty": "texlive-latex-extra",
    "fontspec.sty": "texlive-latex-recommended",
    "unicode-math.sty": "texlive-latex-recommended",
    "latinmodern-math.otf": "fonts-lmodern",
}
NEEDS_FONTS = {
    "CMU Serif": "fonts-cmu",
    "CMU Sans Serif": "fonts-cmu",
    "DejaVu Sans Mono": "fonts-dejavu-core",
    "DejaVu Serif": "fonts-dejavu-core",
    "DejaVu Sans": "fonts-dejavu-core",
}

ANSI_RE = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")
H1_RE = re.compile(r"^[ ]{0,3}#[ \t]+(.+?)(?:[ \t]+#+)?[ \t]*$", re.M)
RERUN_RE = re.compile(r"Rerun to get|Rerun LaTeX|Label\(s\) may have changed|Table widths have changed")
MISSING_RE = re.compile(r"Missing character: There is no (.+?) \((U\+[0-9A-F]+)\) in font ([^!\n]*)")
OVERFULL_RE = re.compile(r"Overfull \\hbox \(([0-9.]+)pt too wide\)[^\n]*lines? (\d+)")
PAGES_RE = re.compile(r"Output written on .*?\((\d+) pages?")


# ---------------------------------------------------------------------------------------
# Small helpers
# ---------------------------------------------------------------------------------------

def strip_ansi(text: str) -> str:
    return ANSI_RE.sub("", text)


def notebook_number(path: Path) -> str:
    return path.name[:2]


def find_notebooks(nb_dir: Path, only: list[str] | None) -> list[Path]:
    """The numbered notebooks in order; ``only`` selects by number (``01``) or name."""
    found = sorted(nb_dir.glob(NOTEBOOK_GLOB))
    if not only:
        return found
    wanted = [w.strip() for item in only for w in item.split(",") if w.strip()]
    chosen = []
    for w in wanted:
        w2 = w.zfill(2) if w.isdigit() else w
        hits = [p for p in found if p.name[:2] == w2 or p.stem == w or p.name == w]
        if not hits:
            names = ", ".join(p.name for p in found) or "none"
            raise SystemExit(f"build_handouts: no notebook {w!r} in {nb_dir} (have: {names})")
        chosen += [p for p in hits if p not in chosen]
    return sorted(chosen)


def markdown_plain(text: str) -> str:
    """A markdown title as plain text (for PDF metadata and for comparing with pdftotext)."""
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)
    return re.sub(r"[*_`]", "", text).strip()


def notebook_title(nb) -> tuple[str, int | None]:
    """The notebook's title and the index of the markdown cell holding its ``#`` heading.

    ``nb.metadata.title`` wins when set; otherwise the first level-1 heading of the
    notebook; otherwise None (the caller falls back to the file name).
    """
    for i, cell in enumerate(nb.cells):
        if cell.cell_type == "markdown":
            m = H1_RE.search(cell.source)
            if m:
                title = nb.metadata.get("title") or m.group(1).strip()
                return title, i
    return nb.metadata.get("title"), None


def strip_title_heading(nb, cell_index: int | None) -> None:
    """Remove the title heading from the body (the title block already shows it)."""
    if cell_index is None:
        return
    cell = nb.cells[cell_index]
    cell.source = H1_RE.sub("", cell.source, count=1).strip("\n")
    if not cell.source.strip() and not cell.get("attachments"):
        del nb.cells[cell_index]


def to_latex(markdown: str) -> str:
    from nbconvert.filters.pandoc import convert_pandoc

    return convert_pandoc(markdown, "markdown", "latex").strip()


def built_stamp() -> str:
    """'Built ...' line of the title block: the date and, if any, the git commit."""
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    day = (
        _dt.datetime.fromtimestamp(int(epoch), _dt.timezone.utc).date()
        if epoch
        else _dt.date.today()
    )
    stamp = day.isoformat()
    try:
        rev = subprocess.run(
            ["git", "-C", str(REPO), "describe", "--always", "--dirty", "--abbrev=10"],
            capture_output=True, text=True, timeout=10,
        )
        if rev.returncode == 0 and rev.stdout.strip():
            stamp += f", commit {rev.stdout.strip()}"
    except (OSError, subprocess.SubprocessError):
        pass
    return stamp


def rel(path: Path) -> str:
    try:
        return str(path.resolve().relative_to(REPO))
    except ValueError:
        return str(path)


# ---------------------------------------------------------------------------------------
# Preflight: the system tools the PDF export needs
# ---------------------------------------------------------------------------------------

def missing_system_packages() -> list[str]:
    """Debian packages whose tools, TeX files or fonts are missing (empty: all there)."""
    missing: list[str] = []

    def add(pkg: str) -> None:
        if pkg not in missing:
            missing.append(pkg)

    for tool, pkg in NEEDS_TOOLS.items():
        if shutil.which(tool) is None:
            add(pkg)
    if shutil.which("kpsewhich"):
        for f, pkg in NEEDS_TEX_FILES.items():
            r = subprocess.run(["kpsewhich", f], capture_output=True, text=True)
            if r.returncode != 0 or not r.stdout.strip():
                add(pkg)
    if shutil.which("fc-list"):
        r = subprocess.run(["fc-list", ":", "family"], capture_output=True, text=True)
        families = {f.strip() for line in r.stdout.splitlines() for f in line.split(",")}
        for font, pkg in NEEDS_FONTS.items():
            if font not in families:
                add(pkg)
    return missing


def preflight_message(missing: list[str]) -> str:
    return (
        "build_handouts: missing system packages for the PDF export; install them with: "
        "sudo apt-get install -y --no-install-recommends " + " ".join(missing)
        + "  (or run `make handouts` as root)"
    )


# ---------------------------------------------------------------------------------------
# Executing a notebook (runs in a worker process)
# ---------------------------------------------------------------------------------------

def kernel_environment(scratch: Path) -> dict[str, str]:
    """Environment for the build and its kernels: this venv's python, the repo on the path.

    A private kernel spec ``python3`` (this interpreter) is put first on JUPYTER_PATH so a
    personal kernel spec of the same name cannot pick another Python; IPYTHONDIR is an
    empty profile so personal startup files do not run.
    """
    spec_dir = scratch / "jupyter" / "kernels" / "python3"
    spec_dir.mkdir(parents=True, exist_ok=True)
    (spec_dir / "kernel.json").write_text(json.dumps({
        "argv": [sys.executable, "-Xfrozen_modules=off", "-m", "ipykernel_launcher",
                 "-f", "{connection_file}"],
        "display_name": "Python 3 (jerie build)",
        "language": "python",
    }))
    ipydir = scratch / "ipython"
    (ipydir / "profile_default" / "startup").mkdir(parents=True, exist_ok=True)
    env = dict(os.environ)
    env["JUPYTER_PATH"] = os.pathsep.join(
        [str(scratch / "jupyter")] + [p for p in env.get("JUPYTER_PATH", "").split(os.pathsep) if p]
    )
    env["IPYTHONDIR"] = str(ipydir)
    env["PYTHONPATH"] = os.pathsep.join(
        [str(REPO)] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p]
    )
    env["JUPYTER_PLATFORM_DIRS"] = "1"
    env["JERIE_BUILD_SCRATCH"] = str(scratch)
    env["PYDEVD_DISABLE_FILE_VALIDATION"] = "1"
    env.pop("MPLBACKEND", None)
    return env


def failed_cell(nb) -> tuple[int | None, str]:
    """(1-based cell number, first source lines) of the first cell with an error output."""
    for i, cell in enumerate(nb.cells, start=1):
        if cell.cell_type != "code":
            continue
        if "raises-exception" in cell.metadata.get("tags", []):
            continue
        if any(o.get("output_type") == "error" for o in cell.get("outputs", [])):
            lines = cell.source.splitlines()
            head = "\n".join(lines[:6]) + ("\n..." if len(lines) > 6 else "")
            return i, head
    return None, ""


def execute_task(src: str, dest: str, cwd: str, timeout: int) -> dict:
    """Execute notebook ``src`` in a fresh kernel; write the executed copy to ``dest``."""
    import nbformat
    from nbclient import NotebookClient
    from nbclient.exceptions import CellExecutionError
    from traitlets.config import Config

    t0 = time.perf_counter()
    src_p, dest_p = Path(src), Path(dest)
    nb = nbformat.read(src_p, as_version=4)
    kernelspec = copy.deepcopy(nb.metadata.get("kernelspec"))
    # IPC (unix sockets) rather than TCP on localhost. The socket path prefix must be
    # absolute: the kernel runs in notebooks/, we do not.
    ipc_dir = Path(os.environ.get("JERIE_BUILD_SCRATCH") or tempfile.mkdtemp()) / "ipc"
    ipc_dir.mkdir(parents=True, exist_ok=True)
    config = Config()
    config.KernelManager.transport = "ipc"
    config.KernelManager.ip = str(ipc_dir / f"k{os.getpid()}-{src_p.stem[:2]}")
    client = NotebookClient(
        nb,
        config=config,
        timeout=timeout,
        kernel_name="python3",
        allow_errors=False,
        record_timing=False,
        shutdown_kernel="immediate",
        resources={"metadata": {"path": cwd}},
    )
    result = {"name": src_p.name, "ok": True, "error": None, "cell": None}
    try:
        client.execute(env=dict(os.environ))
    except CellExecutionError as exc:
        number, _ = failed_cell(nb)
        message = strip_ansi(str(exc)).strip()
        message = message.replace("An error occurred while executing the following cell:",
                                  f"error in cell {number} (counting all cells from 1):"
                                  if number else "error in this cell:", 1)
        result.update(ok=False, cell=number, error=message)
    except Exception as exc:  # timeout, dead kernel, bad notebook
        result.update(ok=False, error=f"{type(exc).__name__}: {strip_ansi(str(exc)).strip()}")
    if kernelspec is not None:
        nb.metadata["kernelspec"] = kernelspec
    dest_p.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, dest_p)
    result["seconds"] = round(time.perf_counter() - t0, 2)
    return result


# ---------------------------------------------------------------------------------------
# Exporting to PDF (runs in a worker process)
# ---------------------------------------------------------------------------------------

class HandoutError(RuntimeError):
    pass


def make_exporter(debug_dir: Path, name: str):
    """nbconvert's PDFExporter with the project template and a smarter LaTeX loop."""
    from nbconvert.exporters import PDFExporter
    from nbconvert.exporters.pdf import LatexFailed
    from traitlets.config import Config

    class HandoutPDFExporter(PDFExporter):
        """Runs xelatex until the log asks for no rerun (at most 4), keeps the log's news."""

        max_runs = 4

        def run_latex(self, filename, raise_on_failure=LatexFailed):
            base = os.path.splitext(filename)[0]
            self.latex_runs = 0
            log = ""

            def state():  # the files a rerun reads: contents, labels, PDF outlines
                return {ext: Path(base + ext).read_bytes()
                        for ext in (".aux", ".toc", ".out") if Path(base + ext).exists()}

            before = state()
            for _ in range(self.max_runs):
                self.latex_runs += 1
                ok = self.run_command(self.latex_command, filename, 1, lambda *a: None, None)
                log_path = Path(base + ".log")
                log = log_path.read_text("utf-8", "replace") if log_path.exists() else ""
                if not ok:
                    debug_dir.mkdir(parents=True, exist_ok=True)
                    for ext in (".tex", ".log"):
                        if Path(base + ext).exists():
                            shutil.copy(base + ext, debug_dir / f"{name}{ext}")
                    errors = [ln for ln in log.splitlines() if ln.startswith("!") or ".tex:" in ln]
                    raise HandoutError(
                        "xelatex failed:\n" + "\n".join(errors[:12])
                        + f"\n(the .tex and .log are in {debug_dir})"
                    )
                after = state()
                if after == before and not RERUN_RE.search(log):
                    break  # nothing changed: page numbers, contents and links are settled
                before = after
            self.latex_log = log
            return True

        def run_bib(self, filename, raise_on_failure=False):
            return False  # no bibliography: skip bibtex and the extra LaTeX run

    c = Config()
    ex = "HandoutPDFExporter"
    c[ex].template_name = TEMPLATE_NAME
    c[ex].extra_template_basedirs = [str(TOOLS)]
    c[ex].exclude_input_prompt = True
    c[ex].exclude_output_prompt = True
    c[ex].raw_mimetypes = ["text/latex"]
    c[ex].latex_command = ["xelatex", "-interaction=nonstopmode", "-halt-on-error",
                           "-file-line-error", "{filename}"]
    c.TagRemovePreprocessor.enabled = True
    c.TagRemovePreprocessor.remove_cell_tags = {"remove-cell"}
    c.TagRemovePreprocessor.remove_input_tags = {"remove-input", "hide-input"}
    c.TagRemovePreprocessor.remove_all_outputs_tags = {"remove-output", "hide-output"}
    c.CoalesceStreamsPreprocessor.enabled = True
    return HandoutPDFExporter(config=c)


def handout_metadata(number: str, title: str, source: str, built: str, combined=False) -> dict:
    return {
        "number": number,
        "title": markdown_plain(title),
        "title_plain": markdown_plain(title),
        "title_latex": to_latex(title),
        "source": source,
        "built": built,
        "combined": combined,
    }


def prepare_single(nb, path: Path, built: str):
    """A copy of executed notebook ``nb`` ready for the template (title out of the body)."""
    nb = copy.deepcopy(nb)
    title, idx = notebook_title(nb)
    title = title or path.stem
    strip_title_heading(nb, idx)
    nb.metadata["jerie_handout"] = handout_metadata(
        notebook_number(path), title, f"notebooks/{path.name}", built
    )
    return nb, title


def merge_notebooks(items: list[tuple[Path, object]], built: str):
    """One notebook from many: per notebook a raw LaTeX heading, then its cells."""
    import nbformat

    merged = nbformat.v4.new_notebook()
    merged.metadata = copy.deepcopy(items[0][1].metadata)
    for path, nb in items:
        nb = copy.deepcopy(nb)
        number = notebook_number(path)
        title, idx = notebook_title(nb)
        title = title or path.stem
        strip_title_heading(nb, idx)
        head = nbformat.v4.new_raw_cell(
            "\\jeriehandout{%s}{%s}" % (number, to_latex(title)),
            metadata={"raw_mimetype": "text/latex"},
        )
        head.id = f"h{number}-head"
        merged.cells.append(head)
        for i, cell in enumerate(nb.cells):
            cell.id = f"h{number}-{i}"
            # attachments are per cell in a notebook, but one namespace in the LaTeX build
            if cell.get("attachments"):
                renamed = {}
                for aname, data in cell.attachments.items():
                    new = f"h{number}-{i}-{aname}"
                    renamed[new] = data
                    cell.source = cell.source.replace(f"attachment:{aname}", f"attachment:{new}")
                cell.attachments = renamed
            merged.cells.append(cell)
    merged.metadata["jerie_handout"] = handout_metadata(
        "", COMBINED_TITLE, "notebooks/", built, combined=True
    )
    return merged


def export_task(executed: list[str], pdf: str, nb_dir: str, built: str, debug_dir: str) -> dict:
    """Export one executed notebook (or, given several, the combined handout) to ``pdf``."""
    import nbformat

    t0 = time.perf_counter()
    paths = [Path(p) for p in executed]
    nbs = [nbformat.read(p, as_version=4) for p in paths]
    if len(paths) == 1 and Path(pdf).name != COMBINED_PDF:
        nb, title = prepare_single(nbs[0], paths[0], built)
    else:
        nb, title = merge_notebooks(list(zip(paths, nbs)), built), COMBINED_TITLE
    name = Path(pdf).stem
    exporter = make_exporter(Path(debug_dir), name)
    resources = {"metadata": {"name": name, "path": nb_dir}}
    result = {"pdf": Path(pdf).name, "title": markdown_plain(title), "ok": True, "error": None}
    try:
        data, _ = exporter.from_notebook_node(nb, resources=resources)
    except HandoutError as exc:
        result.update(ok=False, error=str(exc), seconds=round(time.perf_counter() - t0, 2))
        return result
    except Exception as exc:
        result.update(ok=False, error=f"{type(exc).__name__}: {strip_ansi(str(exc))}",
                      seconds=round(time.perf_counter() - t0, 2))
        return result
    Path(pdf).parent.mkdir(parents=True, exist_ok=True)
    Path(pdf).write_bytes(data)
    log = getattr(exporter, "latex_log", "")
    pages = PAGES_RE.search(log)
    missing = sorted({f"{m.group(1)} ({m.group(2)}) in {m.group(3).split(':')[0].strip()}"
                      for m in MISSING_RE.finditer(log)})
    overfull = [f"{float(m.group(1)):.1f}pt at .tex line {m.group(2)}"
                for m in OVERFULL_RE.finditer(log) if float(m.group(1)) > 1.0]
    result.update(
        seconds=round(time.perf_counter() - t0, 2),
        pages=int(pages.group(1)) if pages else None,
        latex_runs=getattr(exporter, "latex_runs", None),
        missing_glyphs=missing,
        overfull=overfull,
    )
    return result


# ---------------------------------------------------------------------------------------
# The build
# ---------------------------------------------------------------------------------------

def parse_args(argv):
    p = argparse.ArgumentParser(
        prog="build_handouts.py",
        description="Execute the notebooks and build the PDF handouts (make handouts).",
    )
    p.add_argument("--only", action="append", metavar="NN",
                   help="build only these notebooks (number or name; repeat or comma-separate)")
    p.add_argument("--out", default=str(REPO / "build"), metavar="DIR",
                   help="output folder (default: build/); notebooks/ and handouts/ go inside")
    p.add_argument("--jobs", "-j", type=int, default=min(os.cpu_count() or 1, 4),
                   help="worker processes (default: the number of cores, at most 4)")
    p.add_argument("--notebooks", default=str(REPO / "notebooks"), metavar="DIR",
                   help="folder of the NN-name.ipynb notebooks (default: notebooks/)")
    p.add_argument("--timeout", type=int, default=600, help="seconds a cell may run (600)")
    p.add_argument("--combined", action=argparse.BooleanOptionalAction, default=None,
                   help="make the combined handout (default: yes, unless --only is given)")
    p.add_argument("--no-pdf", action="store_true", help="only execute the notebooks")
    p.add_argument("--keep-going", action="store_true",
                   help="after a failure, still execute and export the others (exit status 1)")
    return p.parse_args(argv)


class Runner:
    """Runs tasks in-process (jobs=1) or in a pool of spawned processes."""

    def __init__(self, jobs: int):
        self.jobs = max(1, jobs)
        self.pool = None
        if self.jobs > 1:
            self.pool = cf.ProcessPoolExecutor(
                max_workers=self.jobs, mp_context=multiprocessing.get_context("spawn")
            )

    def submit(self, fn, *args):
        if self.pool is None:
            fut: cf.Future = cf.Future()
            try:
                fut.set_result(fn(*args))
            except BaseException as exc:  # noqa: BLE001 - handed back to the caller
                fut.set_exception(exc)
            return fut
        return self.pool.submit(fn, *args)

    def close(self, cancel=False):
        if self.pool is not None:
            self.pool.shutdown(wait=True, cancel_futures=cancel)


def main(argv=None) -> int:
    args = parse_args(sys.argv[1:] if argv is None else argv)
    t_start = time.perf_counter()
    nb_dir = Path(args.notebooks).resolve()
    out = Path(args.out).resolve()
    exec_dir, pdf_dir = out / "notebooks", out / "handouts"
    debug_dir = pdf_dir / "latex-failed"
    notebooks = find_notebooks(nb_dir, args.only)
    if not notebooks:
        print(f"build_handouts: no notebooks matching {NOTEBOOK_GLOB} in {nb_dir}", file=sys.stderr)
        return 1
    make_pdf = not args.no_pdf
    combined = make_pdf and (args.combined if args.combined is not None else not args.only)

    tool_error = None
    if make_pdf:
        missing = missing_system_packages()
        if missing:
            tool_error = preflight_message(missing)
            print(tool_error, file=sys.stderr)
            if not args.keep_going:
                return 1
            make_pdf = combined = False

    # Nothing stale: outputs of the notebooks being built (all of them on a full build).
    exec_dir.mkdir(parents=True, exist_ok=True)
    pdf_dir.mkdir(parents=True, exist_ok=True)
    shutil.rmtree(debug_dir, ignore_errors=True)
    stale = notebooks if args.only else None
    for d, pattern in ((exec_dir, NOTEBOOK_GLOB), (pdf_dir, "[0-9][0-9]-*.pdf")):
        for f in d.glob(pattern):
            if stale is None or f.stem in {p.stem for p in stale}:
                f.unlink()
    if combined or not args.only:
        (pdf_dir / COMBINED_PDF).unlink(missing_ok=True)

    built = built_stamp()
    scratch = Path(tempfile.mkdtemp(prefix="jerie-handouts-"))
    os.environ.update(kernel_environment(scratch))  # inherited by the workers and kernels
    os.environ.pop("MPLBACKEND", None)  # the kernel's inline backend, not a personal one
    # no more workers than tasks that can run side by side (the notebooks, the combined PDF)
    runner = Runner(min(args.jobs, len(notebooks) + int(combined)))
    n = len(notebooks)
    print(f"build_handouts: {n} notebook{'s' * (n != 1)} from {rel(nb_dir)} -> {rel(out)} "
          f"({runner.jobs} job{'s' * (runner.jobs != 1)})", flush=True)

    records = {p.name: {"name": p.name, "number": notebook_number(p)} for p in notebooks}
    combined_record: dict | None = None
    failures: list[str] = []
    pending_exec = list(notebooks)
    pending_pdf: list[Path] = []
    running: dict[cf.Future, tuple[str, object]] = {}
    done_exec = 0
    combined_state = "wait" if combined else "no"

    def start_next() -> None:
        nonlocal combined_state
        while len(running) < runner.jobs:
            stop = failures and not args.keep_going
            if pending_exec and not stop:
                p = pending_exec.pop(0)
                fut = runner.submit(execute_task, str(p), str(exec_dir / p.name),
                                    str(nb_dir), args.timeout)
                running[fut] = ("exec", p)
            elif combined_state == "ready" and not stop:
                combined_state = "running"
                executed = [str(exec_dir / p.name) for p in notebooks]
                fut = runner.submit(export_task, executed, str(pdf_dir / COMBINED_PDF),
                                    str(nb_dir), built, str(debug_dir))
                running[fut] = ("combined", None)
            elif pending_pdf and not stop:
                p = pending_pdf.pop(0)
                fut = runner.submit(export_task, [str(exec_dir / p.name)],
                                    str(pdf_dir / f"{p.stem}.pdf"), str(nb_dir), built,
                                    str(debug_dir))
                running[fut] = ("pdf", p)
            else:
                return

    try:
        start_next()
        while running:
            finished, _ = cf.wait(list(running), return_when=cf.FIRST_COMPLETED)
            for fut in finished:
                kind, p = running.pop(fut)
                try:
                    res = fut.result()
                except Exception as exc:  # a worker died
                    res = {"ok": False, "error": f"{type(exc).__name__}: {exc}", "seconds": None}
                if kind == "exec":
                    done_exec += 1
                    rec = records[p.name]
                    rec.update(executed=res["ok"], exec_seconds=res.get("seconds"),
                               error=res.get("error"), cell=res.get("cell"))
                    if res["ok"]:
                        print(f"[{done_exec:2d}/{n}] executed {p.name} in {res['seconds']:.1f} s",
                              flush=True)
                        if make_pdf:
                            pending_pdf.append(p)
                    else:
                        failures.append(p.name)
                        print(f"build_handouts: {p.name} failed, {res['error']}\n"
                              f"(the partly executed notebook is {rel(exec_dir / p.name)})",
                              file=sys.stderr, flush=True)
                    if combined_state == "wait" and done_exec == n:
                        combined_state = "ready" if not failures else "no"
                elif kind == "pdf":
                    rec = records[p.name]
                    rec.update(pdf=res.get("pdf") if res["ok"] else None,
                               pdf_seconds=res.get("seconds"), pages=res.get("pages"),
                               title=res.get("title"), missing_glyphs=res.get("missing_glyphs", []),
                               overfull=res.get("overfull", []), latex_runs=res.get("latex_runs"))
                    if res["ok"]:
                        print(f"[pdf] {res['pdf']} ({res['pages']} pages) in {res['seconds']:.1f} s",
                              flush=True)
                        warn(res)
                    else:
                        rec["error"] = res["error"]
                        failures.append(f"{p.stem}.pdf")
                        print(f"build_handouts: {p.stem}.pdf failed, {res['error']}",
                              file=sys.stderr, flush=True)
                else:
                    combined_record = res
                    if res["ok"]:
                        print(f"[pdf] {COMBINED_PDF} ({res['pages']} pages) in "
                              f"{res['seconds']:.1f} s", flush=True)
                        warn(res)
                    else:
                        failures.append(COMBINED_PDF)
                        print(f"build_handouts: {COMBINED_PDF} failed, {res['error']}",
                              file=sys.stderr, flush=True)
            start_next()
    except KeyboardInterrupt:
        runner.close(cancel=True)
        raise
    finally:
        runner.close(cancel=bool(failures) and not args.keep_going)
        shutil.rmtree(scratch, ignore_errors=True)

    total = time.perf_counter() - t_start
    report = {
        "ok": not failures and tool_error is None,
        "tool_error": tool_error,
        "failures": failures,
        "notebooks": [records[p.name] for p in notebooks],
        "combined": combined_record,
        "exec_seconds": round(sum(r.get("exec_seconds") or 0 for r in records.values()), 2),
        "total_seconds": round(total, 2),
        "jobs": runner.jobs,
    }
    (pdf_dir / REPORT).write_text(json.dumps(report, indent=2, ensure_ascii=False) + "\n")

    print("timings (s):  notebook                         execute     pdf")
    for p in notebooks:
        r = records[p.name]
        e, d = r.get("exec_seconds"), r.get("pdf_seconds")
        print(f"              {p.stem[:32]:32s} {e if e is not None else '-':>7} "
              f"{d if d is not None else '-':>7}")
    if combined_record:
        print(f"              {COMBINED_PDF[:-4]:32s} {'':>7} {combined_record.get('seconds', '-'):>7}")
    print(f"              executing, summed: {report['exec_seconds']:.1f} s; "
          f"whole build (wall): {total:.1f} s")
    if failures or tool_error:
        what = ", ".join(failures) or "PDF export"
        print(f"build_handouts: FAILED ({what})", file=sys.stderr)
        return 1
    print(f"build_handouts: done; handouts in {rel(pdf_dir)}")
    return 0


def warn(res: dict) -> None:
    for m in res.get("missing_glyphs") or []:
        print(f"  warning: {res['pdf']}: glyph missing from the fonts: {m}", file=sys.stderr)
    for o in res.get("overfull") or []:
        print(f"  warning: {res['pdf']}: a line runs into the margin by {o}", file=sys.stderr)


if __name__ == "__main__":
    sys.exit(main())
