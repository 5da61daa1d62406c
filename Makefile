# The two commands of the README: `make handouts` (main job) and `make test`.
# Each makes its own .venv from environment.txt and checks the system packages.
SHELL := /bin/bash
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
PACKAGE := $(VENV)/.package
# the test groups `make test-fast` leaves out (markers registered in pyproject.toml)
SLOW_GROUPS := book or browser or libreoffice or slow

.PHONY: venv system npm test test-fast example handouts lab benchmarks clean

# the pinned environment; a change of environment.txt makes it afresh
$(STAMP): environment.txt
	rm -rf $(VENV)
	python3 -m venv $(VENV)
	$(VENV)/bin/pip install -q -r environment.txt
	touch $@

# the project itself, editable (pyproject.toml: its commands and its myst-nb renderer)
$(PACKAGE): $(STAMP) pyproject.toml
	$(VENV)/bin/pip install -q --no-deps --no-build-isolation -e .
	touch $@

venv: $(PACKAGE)

system:
	@tools/system-packages.sh

# npm's packages of package-lock.json (node and npm from the system): MathJax draws the
# site's formulas, axe-core checks the site in the tests
NPM_STAMP := node_modules/.installed
$(NPM_STAMP): package.json package-lock.json
	npm ci --no-audit --no-fund
	touch $@

npm: $(NPM_STAMP)

# the whole suite (CI), after the linter (ruff, pinned; its rules in pyproject.toml): the
# book is built once for the run (tests/conftest.py, book_build)
test: venv system npm
	$(VENV)/bin/ruff check .
	$(PY) -m pytest -n 2 --dist loadgroup

# the linter, and everything but the book, the browsers, LibreOffice and the slow groups,
# with a quarter of the Hypothesis examples (the profile fast of tests/conftest.py)
test-fast: venv
	$(VENV)/bin/ruff check .
	$(PY) -m pytest -n 2 --dist loadgroup -m "not ($(SLOW_GROUPS))" --hypothesis-profile=fast

example: venv
	$(PY) -m jerie sheet

# the course book (book/, Sphinx + myst-nb): build/site/ and build/handouts/*.pdf
handouts: venv system npm
	$(PY) tools/build_book.py

# JupyterLab on notebooks/ with the venv's kernel. Its extensions come prebuilt with the
# pinned packages, no build step, no network: the widget manager of notebooks 12 and 13
# (@jupyter-widgets/jupyterlab-manager, from jupyterlab_widgets) and the MyST renderer of
# the markdown cells (jupyterlab-myst: admonitions, exercises, {eval} numbers, citations).
# The check stops here when one of them is not enabled from the venv.
LAB_EXTENSIONS := @jupyter-widgets/jupyterlab-manager jupyterlab-myst
lab: venv
	@list=$$($(VENV)/bin/jupyter labextension list 2>&1 | sed 's/\x1b\[[0-9;]*m//g'); \
	for ext in $(LAB_EXTENSIONS); do \
	  echo "$$list" | awk -v ext="$$ext" '/^ *\// {dir = $$1} $$1 == ext && / enabled / && / OK/ {print dir}' \
	    | grep -qx "$(CURDIR)/$(VENV)/share/jupyter/labextensions" \
	    || { echo "make lab: $$ext is not enabled from $(VENV) (see jupyter labextension list)"; exit 1; }; \
	done
	$(VENV)/bin/jupyter lab --notebook-dir=notebooks $(if $(filter 0,$(shell id -u)),--allow-root)

benchmarks: venv
	for b in $(filter-out benchmarks/instructions.py,$(wildcard benchmarks/*.py)); do $(PY) $$b || exit 1; done
	if command -v valgrind >/dev/null && command -v setarch >/dev/null; then \
	  $(PY) benchmarks/instructions.py; else echo "benchmarks/instructions.py: not run;" \
	  "valgrind and setarch are needed (Debian: apt-get install valgrind util-linux)"; fi

clean:
	rm -rf build
