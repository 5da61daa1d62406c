# The two commands of the README: `make handouts` (main job) and `make test`.
# Each makes its own .venv from environment.txt and checks the system packages.
SHELL := /bin/bash
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: venv system test example handouts lab benchmarks clean

$(STAMP): environment.txt pyproject.toml
	rm -rf $(VENV)
	python3 -m venv $(VENV)
	$(VENV)/bin/pip install -q -r environment.txt
	$(VENV)/bin/pip install -q --no-deps --no-build-isolation -e .
	touch $@

venv: $(STAMP)

system:
	@tools/system-packages.sh

test: venv system
	$(PY) -m pytest -n 2 --dist loadgroup

example: venv
	$(PY) -m jerie sheet

# the course book (book/, Sphinx + myst-nb): build/site/ and build/handouts/*.pdf
handouts: venv system
	$(PY) tools/build_book.py

lab: venv
	$(VENV)/bin/jupyter lab notebooks

benchmarks: venv
	for b in benchmarks/*.py; do $(PY) $$b || exit 1; done

clean:
	rm -rf build
